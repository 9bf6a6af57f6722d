// What the access check costs: the token lookup on its own, and a small call
// (ListMaps) through a real server on loopback without a token (anonymous role), with a token,
// and over TLS with a token.
#include <benchmark/benchmark.h>
#include <grpcpp/grpcpp.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "seekd/server/auth.hpp"
#include "seekd/server/server.hpp"
#include "seekd/storage/repositories.hpp"
#include "seekd/v1/maps.grpc.pb.h"

namespace seekd {
namespace {

std::filesystem::path TempPath(const std::string& name) {
  std::random_device rd;
  auto dir = std::filesystem::temp_directory_path() / ("seekd-bench-" + std::to_string(rd()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

std::string Read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void BM_AuthenticateToken(benchmark::State& state) {
  const auto path = TempPath("tokens.db");
  auto db = storage::Database::Open(path, storage::SeekdMigrations()).value();
  server::TokenRegistry tokens(*db);
  std::string bearer;
  for (int i = 0; i < state.range(0); ++i)
    bearer = tokens.Create("t" + std::to_string(i), server::Role::kViewer).value().bearer;
  for (auto _ : state) benchmark::DoNotOptimize(tokens.Authenticate(bearer));
  std::filesystem::remove_all(path.parent_path());
}
BENCHMARK(BM_AuthenticateToken)->ArgName("tokens")->Arg(1)->Arg(1000);

// 0: no token (anonymous viewer), 1: a token, 2: TLS and a token.
void BM_ListMapsAccess(benchmark::State& state) {
  const auto path = TempPath("seekd.db");
  const auto certs = path.parent_path() / "certs";
  const int mode = static_cast<int>(state.range(0));
  if (mode == 2 && std::system(("bash " + std::string(SEEKD_SOURCE_DIR) +
                                "/scripts/seekd-cert.sh " + certs.string() + " >/dev/null 2>&1")
                                   .c_str()) != 0) {
    state.SkipWithError("scripts/seekd-cert.sh failed (is openssl installed?)");
    return;
  }
  std::string bearer;
  {
    auto db = storage::Database::Open(path, storage::SeekdMigrations()).value();
    bearer = server::CreateToken(*db, "bench", server::Role::kViewer).value().bearer;
  }
  server::ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.db_path = path;
  options.anonymous = server::Role::kViewer;
  if (mode == 2) {
    options.tls_cert = certs / "server.pem";
    options.tls_key = certs / "server.key";
  }
  auto srv = server::Server::Start(options).value();
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (mode == 1) credentials = grpc::experimental::LocalCredentials(LOCAL_TCP);
  if (mode == 2) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = Read(certs / "ca.pem");
    credentials = grpc::SslCredentials(ssl);
  }
  auto stub = v1::MapService::NewStub(
      grpc::CreateChannel("127.0.0.1:" + std::to_string(srv->port()), credentials));
  for (auto _ : state) {
    grpc::ClientContext ctx;
    if (mode > 0) ctx.set_credentials(grpc::AccessTokenCredentials(bearer));
    v1::ListMapsResponse response;
    if (!stub->ListMaps(&ctx, {}, &response).ok()) state.SkipWithError("ListMaps failed");
  }
  srv->Shutdown();
  std::filesystem::remove_all(path.parent_path());
}
BENCHMARK(BM_ListMapsAccess)->ArgName("mode")->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace seekd

BENCHMARK_MAIN();
