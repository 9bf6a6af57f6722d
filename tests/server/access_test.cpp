// Who may call what. A real server on loopback with the token check on (no anonymous
// role), tokens of each role made offline before it starts, and every RPC called with each.
#include <grpcpp/generic/generic_stub.h>
#include <gtest/gtest.h>

#include <future>
#include <thread>

#include "mock_robot.hpp"
#include "seekd/core/address.hpp"
#include "seekd/server/auth.hpp"
#include "seekd/storage/repositories.hpp"
#include "seekd/storage/token_repository.hpp"
#include "seekd/v1/access.pb.h"
#include "seekd/v1/locations.grpc.pb.h"
#include "seekd/v1/maps.grpc.pb.h"
#include "seekd/v1/objects.grpc.pb.h"
#include "seekd/v1/operations.pb.h"
#include "seekd/v1/robots.grpc.pb.h"
#include "seekd/v1/search.grpc.pb.h"
#include "seekd/v1/tokens.grpc.pb.h"
#include "server_fixture.hpp"

namespace seekd::testing {
namespace {

using server::Role;

// Every service seekd defines, from the generated descriptors.
std::vector<const google::protobuf::ServiceDescriptor*> SeekdServices() {
  const google::protobuf::FileDescriptor* files[] = {
      v1::ImportMapRequest::descriptor()->file(),
      v1::ImportLocationsRequest::descriptor()->file(),
      v1::CreateObjectRequest::descriptor()->file(),
      v1::StartSearchRequest::descriptor()->file(),
      v1::ListRobotsRequest::descriptor()->file(),
      v1::CreateTokenRequest::descriptor()->file(),
      v1::GetMetricsRequest::descriptor()->file()};
  std::vector<const google::protobuf::ServiceDescriptor*> out;
  for (const auto* f : files) {
    for (int i = 0; i < f->service_count(); ++i) out.push_back(f->service(i));
  }
  return out;
}

std::vector<std::string> SeekdMethods() {
  std::vector<std::string> out;
  for (const auto* s : SeekdServices()) {
    for (int i = 0; i < s->method_count(); ++i)
      out.push_back("/" + s->full_name() + "/" + s->method(i)->name());
  }
  return out;
}

TEST(AccessTableTest, EveryMethodOfEveryServiceHasAnEntry) {
  const auto& table = server::AccessTable();
  const auto methods = SeekdMethods();
  EXPECT_GE(methods.size(), 28u);
  for (const auto& m : methods)
    EXPECT_TRUE(table.count(m)) << m << " has no entry in AccessTable()";
  // And no entry names a method that does not exist.
  for (const auto& [name, access] : table) {
    const bool known = std::find(methods.begin(), methods.end(), name) != methods.end() ||
                       name.rfind("/grpc.health.v1.Health/", 0) == 0 ||
                       name == "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo";
    EXPECT_TRUE(known) << name;
    // Only health is open; what changes state needs more than a viewer.
    if (name.rfind("/grpc.health.v1.Health/", 0) != 0) {
      EXPECT_TRUE(access.least) << name;
    }
    if (access.mutating) {
      EXPECT_GT(*access.least, Role::kViewer) << name;
    }
  }
}

// The table comes from the protos: each rpc names its least role as a method option, and a
// few entries read back as the protos state them.
TEST(AccessTableTest, EveryRpcNamesItsLeastRoleInTheProto) {
  for (const auto* s : SeekdServices()) {
    for (int i = 0; i < s->method_count(); ++i) {
      const auto& options = s->method(i)->options();
      EXPECT_TRUE(options.HasExtension(v1::access)) << s->method(i)->full_name();
      EXPECT_NE(options.GetExtension(v1::access).least_role(), v1::ROLE_UNSPECIFIED)
          << s->method(i)->full_name();
    }
  }
  const auto& table = server::AccessTable();
  const auto entry = [&](const std::string& m) { return table.at(m); };
  EXPECT_EQ(entry("/seekd.v1.MapService/ImportMap").least, Role::kAdmin);
  EXPECT_TRUE(entry("/seekd.v1.MapService/ImportMap").mutating);
  EXPECT_EQ(entry("/seekd.v1.SearchService/PlanSearch").least, Role::kOperator);
  EXPECT_FALSE(entry("/seekd.v1.SearchService/PlanSearch").mutating);
  EXPECT_EQ(entry("/seekd.v1.SearchService/WatchSearch").least, Role::kViewer);
  EXPECT_EQ(entry("/seekd.v1.TokenService/ListTokens").least, Role::kAdmin);
  EXPECT_FALSE(entry("/seekd.v1.TokenService/ListTokens").mutating);
}

TEST(AccessTableTest, LoopbackAddresses) {
  EXPECT_TRUE(IsLoopbackAddress("127.0.0.1:50051"));
  EXPECT_TRUE(IsLoopbackAddress("127.3.4.5:1"));
  EXPECT_TRUE(IsLoopbackAddress("localhost:50051"));
  EXPECT_TRUE(IsLoopbackAddress("[::1]:50051"));
  EXPECT_TRUE(IsLoopbackAddress("unix:/run/seekd.sock"));
  EXPECT_FALSE(IsLoopbackAddress("0.0.0.0:50051"));
  EXPECT_FALSE(IsLoopbackAddress("[::]:50051"));
  EXPECT_FALSE(IsLoopbackAddress("192.168.1.20:50051"));
  EXPECT_FALSE(IsLoopbackAddress("robot.local:50051"));
}

struct AccessTest : ServerTest {
  void SetUp() override {
    robot = std::make_shared<hw::MockRobot>(Pose2D{8.5, 6.5, 0});
    ServerTest::SetUp();
    secure = grpc::CreateChannel("127.0.0.1:" + std::to_string(server->port()),
                                 grpc::experimental::LocalCredentials(LOCAL_TCP));
  }

  // Tokens are made in the database before the server starts, as `seekd token create` does.
  void ConfigureOptions(server::ServerOptions& options) override {
    options.anonymous = std::nullopt;
    options.auth_failures_per_minute = failures_per_minute;
    options.add_robots = [this](server::RobotRegistry& registry) {
      return registry.AddReady("mock-1", "mock", robot, std::make_shared<hw::MockDetector>(),
                               std::make_shared<SteadyClock>(), 5.0, 0.0);
    };
    token = CreateRoleTokens(options);
    auto db = storage::Database::Open(options.db_path, storage::SeekdMigrations());
    ASSERT_TRUE(db.ok()) << db.status().ToString();
    auto gone = server::CreateToken(**db, "gone", Role::kAdmin);
    ASSERT_TRUE(gone.ok());
    revoked = gone->bearer;
    ASSERT_TRUE(storage::TokenRepository(**db).Revoke("gone").ok());
  }

  // A context with `bearer` (none when empty) and a short deadline.
  static std::unique_ptr<grpc::ClientContext> As(const std::string& bearer, int seconds = 2) {
    auto ctx = std::make_unique<grpc::ClientContext>();
    ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
    if (!bearer.empty()) ctx->set_credentials(grpc::AccessTokenCredentials(bearer));
    return ctx;
  }

  // Calls `method` with an empty request; returns the status code.
  grpc::StatusCode Call(const std::string& method, grpc::ClientContext& ctx) {
    grpc::GenericStub stub(secure);
    grpc::ByteBuffer request, response;
    grpc::Slice empty("");
    request = grpc::ByteBuffer(&empty, 1);
    std::promise<grpc::Status> done;
    stub.UnaryCall(&ctx, method, grpc::StubOptions(), &request, &response,
                   [&](grpc::Status s) { done.set_value(std::move(s)); });
    return done.get_future().get().error_code();
  }

  // Rows of every table a call could change.
  std::string Snapshot() {
    std::string out;
    for (const char* t : {"maps", "locations", "objects", "priors", "searches", "tokens"}) {
      auto db = storage::Database::Open(dir.path() / "seekd.db", storage::SeekdMigrations());
      if (!db.ok()) return db.status().ToString();
      auto read = (*db)->Read();
      auto st = (*db)->Prepare(std::string("SELECT count(*) FROM ") + t);
      if (!st.ok() || !st->Step().ok()) return "cannot read " + std::string(t);
      out += std::string(t) + "=" + std::to_string(st->ColumnInt(0)) + " ";
    }
    return out;
  }

  void ImportArenaAsAdmin() {
    v1::Map map;
    auto status = v1::MapService::NewStub(secure)->ImportMap(As(token[Role::kAdmin]).get(),
                                                             ArenaImport(), &map);
    ASSERT_TRUE(status.ok()) << status.error_message();
    v1::ImportLocationsRequest request;
    request.set_map("arena");
    request.set_geojson(ReadFile(ReferenceData("arena.geojson")));
    v1::ImportLocationsResponse response;
    status = v1::LocationService::NewStub(secure)->ImportLocations(As(token[Role::kAdmin]).get(),
                                                                   request, &response);
    ASSERT_TRUE(status.ok()) << status.error_message();
  }

  // Starts a search for the glasses as the operator; its first navigation stalls for 30 s.
  grpc::Status StartStalledSearch(v1::Search& started) {
    robot->Script("navigate", {{Status::Ok(), 30.0}});
    v1::StartSearchRequest start;
    start.set_map("arena");
    start.add_targets("glasses");
    start.set_robot("mock-1");
    return v1::SearchService::NewStub(secure)->StartSearch(As(token[Role::kOperator]).get(), start,
                                                           &started);
  }

  std::shared_ptr<hw::MockRobot> robot;
  std::shared_ptr<grpc::Channel> secure;
  std::map<Role, std::string> token;
  std::string revoked;
  int failures_per_minute = 100000;  // the matrix makes hundreds of refused calls
};

struct AccessLimitedTest : AccessTest {
  AccessLimitedTest() { failures_per_minute = 3; }
};

TEST_F(AccessLimitedTest, RepeatedFailedAuthenticationIsLimitedButValidTokensPass) {
  const std::string method = "/seekd.v1.MapService/ListMaps";
  const std::string guess = "seekd_1_" + std::string(64, 'b');
  for (int i = 0; i < 3; ++i) {
    auto ctx = As(guess);
    EXPECT_EQ(Call(method, *ctx), grpc::StatusCode::UNAUTHENTICATED) << i;
  }
  auto limited = As(guess);
  EXPECT_EQ(Call(method, *limited), grpc::StatusCode::RESOURCE_EXHAUSTED);
  auto valid = As(token[Role::kViewer]);
  EXPECT_EQ(Call(method, *valid), grpc::StatusCode::OK);
}

TEST_F(AccessTest, EveryMethodRefusesCallersWithoutAValidTokenAndChangesNothing) {
  ImportArenaAsAdmin();
  const std::string before = Snapshot();
  const std::string unknown = "seekd_99_" + std::string(64, 'a');
  for (const auto& [method, access] : server::AccessTable()) {
    if (!access.least) continue;
    {
      auto ctx = As("");
      EXPECT_EQ(Call(method, *ctx), grpc::StatusCode::UNAUTHENTICATED) << method << " no token";
    }
    for (const std::string& bad : {std::string("not-a-token"), unknown, revoked}) {
      auto ctx = As(bad);
      EXPECT_EQ(Call(method, *ctx), grpc::StatusCode::UNAUTHENTICATED) << method << " " << bad;
    }
    {
      auto ctx = As("");
      ctx->AddMetadata("authorization", "Basic " + token[Role::kAdmin]);
      EXPECT_EQ(Call(method, *ctx), grpc::StatusCode::UNAUTHENTICATED) << method << " Basic";
    }
    for (Role r : {Role::kViewer, Role::kOperator}) {
      if (r >= *access.least) continue;
      auto ctx = As(token[r]);
      EXPECT_EQ(Call(method, *ctx), grpc::StatusCode::PERMISSION_DENIED)
          << method << " as " << server::ToString(r);
    }
  }
  EXPECT_EQ(Snapshot(), before);
}

TEST_F(AccessTest, EachRoleReachesTheMethodsItMayCall) {
  for (const auto& [method, access] : server::AccessTable()) {
    if (method == "/grpc.health.v1.Health/Watch") continue;  // streams until the deadline
    for (Role r : {Role::kViewer, Role::kOperator, Role::kAdmin}) {
      if (access.least && r < *access.least) continue;
      auto ctx = As(token[r]);
      const grpc::StatusCode code = Call(method, *ctx);
      // The handler ran: an empty request may well be refused, but not for want of access.
      EXPECT_NE(code, grpc::StatusCode::UNAUTHENTICATED) << method << " " << server::ToString(r);
      EXPECT_NE(code, grpc::StatusCode::PERMISSION_DENIED) << method << " " << server::ToString(r);
    }
  }
  auto ctx = As("");
  EXPECT_EQ(Call("/grpc.health.v1.Health/Check", *ctx), grpc::StatusCode::OK);  // health is open
}

TEST_F(AccessTest, SearchesRecordWhoStartedAndCancelledThem) {
  ImportArenaAsAdmin();
  auto search = v1::SearchService::NewStub(secure);
  v1::Search started;
  ASSERT_TRUE(StartStalledSearch(started).ok());
  EXPECT_EQ(started.started_by(), "operator-1");
  v1::CancelSearchRequest cancel;
  cancel.set_id(started.id());
  v1::Search cancelled;
  ASSERT_TRUE(search->CancelSearch(As(token[Role::kAdmin]).get(), cancel, &cancelled).ok());
  v1::GetSearchRequest get;
  get.set_id(started.id());
  v1::Search now;
  ASSERT_TRUE(search->GetSearch(As(token[Role::kViewer]).get(), get, &now).ok());
  EXPECT_EQ(now.started_by(), "operator-1");
  EXPECT_EQ(now.cancelled_by(), "admin-1");
}

TEST_F(AccessTest, RevokingATokenEndsItsWatchersAndNoOneElses) {
  ImportArenaAsAdmin();
  auto search = v1::SearchService::NewStub(secure);
  auto tokens = v1::TokenService::NewStub(secure);
  v1::CreateTokenRequest create;
  create.set_name("phone");
  create.set_role(v1::VIEWER);
  v1::CreateTokenResponse phone;
  ASSERT_TRUE(tokens->CreateToken(As(token[Role::kAdmin]).get(), create, &phone).ok());
  v1::Search started;
  ASSERT_TRUE(StartStalledSearch(started).ok());

  v1::WatchSearchRequest watch;
  watch.set_id(started.id());
  auto phone_ctx = As(phone.secret(), 20);
  auto other_ctx = As(token[Role::kViewer], 20);
  auto phone_stream = search->WatchSearch(phone_ctx.get(), watch);
  auto other_stream = search->WatchSearch(other_ctx.get(), watch);
  v1::SearchEvent e;
  ASSERT_TRUE(phone_stream->Read(&e));  // both are watching
  ASSERT_TRUE(other_stream->Read(&e));

  v1::RevokeTokenRequest revoke;
  revoke.set_token("phone");
  v1::Token gone;
  ASSERT_TRUE(tokens->RevokeToken(As(token[Role::kAdmin]).get(), revoke, &gone).ok());
  EXPECT_TRUE(gone.has_revoke_time());
  while (phone_stream->Read(&e)) {
  }
  const grpc::Status ended = phone_stream->Finish();
  EXPECT_EQ(ended.error_code(), grpc::StatusCode::UNAUTHENTICATED) << ended.error_message();
  EXPECT_NE(ended.error_message().find("revoked"), std::string::npos);
  // The other watcher is still served: it sees the cancel to the end.
  v1::CancelSearchRequest cancel;
  cancel.set_id(started.id());
  v1::Search cancelled;
  ASSERT_TRUE(search->CancelSearch(As(token[Role::kAdmin]).get(), cancel, &cancelled).ok());
  v1::SearchEvent last;
  while (other_stream->Read(&e)) last = e;
  EXPECT_TRUE(other_stream->Finish().ok());
  EXPECT_EQ(last.kind(), v1::SearchEvent::FINISHED);
  // The revoked token is refused from then on; its secret was never stored.
  v1::ListTokensResponse all;
  ASSERT_TRUE(tokens->ListTokens(As(token[Role::kAdmin]).get(), {}, &all).ok());
  EXPECT_EQ(all.tokens_size(), 5);
  EXPECT_EQ(std::string(all.DebugString()).find(phone.secret().substr(9)), std::string::npos);
}

TEST_F(AccessTest, TokenServiceRefusesBadNamesAndRoles) {
  auto tokens = v1::TokenService::NewStub(secure);
  v1::CreateTokenRequest create;
  create.set_name("has space");
  create.set_role(v1::VIEWER);
  v1::CreateTokenResponse response;
  EXPECT_EQ(tokens->CreateToken(As(token[Role::kAdmin]).get(), create, &response).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  create.set_name("anonymous");  // what the audit trail calls a caller without a token
  EXPECT_EQ(tokens->CreateToken(As(token[Role::kAdmin]).get(), create, &response).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  create.set_name("ok");
  create.set_role(v1::ROLE_UNSPECIFIED);
  EXPECT_EQ(tokens->CreateToken(As(token[Role::kAdmin]).get(), create, &response).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  create.set_name("admin-1");
  create.set_role(v1::ADMIN);
  EXPECT_EQ(tokens->CreateToken(As(token[Role::kAdmin]).get(), create, &response).error_code(),
            grpc::StatusCode::ALREADY_EXISTS);
  v1::RevokeTokenRequest revoke;
  revoke.set_token("nobody");
  v1::Token gone;
  EXPECT_EQ(tokens->RevokeToken(As(token[Role::kAdmin]).get(), revoke, &gone).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

TEST(AccessExposureTest, ANonLoopbackAddressNeedsTlsOrAnExplicitFlag) {
  TempDir dir;
  server::ServerOptions options;
  options.listen = "0.0.0.0:0";
  options.db_path = dir.path() / "seekd.db";
  auto refused = server::Server::Start(options);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(refused.status().message().find("not a loopback address"), std::string::npos);
  options.anonymous = Role::kAdmin;
  options.tls_cert = "x.pem";  // TLS (the files are not read: anonymous is refused first)
  options.tls_key = "x.key";
  refused = server::Server::Start(options);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("loopback address only"), std::string::npos);
  options = {};
  options.listen = "0.0.0.0:0";
  options.db_path = dir.path() / "seekd.db";
  options.insecure_allow_anonymous = true;
  auto allowed = server::Server::Start(options);
  ASSERT_TRUE(allowed.ok()) << allowed.status().ToString();
  (*allowed)->Shutdown();
}

}  // namespace
}  // namespace seekd::testing

namespace seekd::testing {
namespace {

// TLS with certificates from scripts/seekd-cert.sh (OpenSSL's command line).
struct AccessTlsTest : ::testing::Test {
  void SetUp() override {
    if (!MakeCertificates(certs.path()))
      GTEST_SKIP() << "openssl is not installed (scripts/deps/test.txt installs it)";
  }

  void Start(bool mutual) {
    server::ServerOptions options;
    options.listen = "127.0.0.1:0";
    options.db_path = db.path() / "seekd.db";
    options.tls_cert = certs.path() / "server.pem";
    options.tls_key = certs.path() / "server.key";
    if (mutual) options.tls_client_ca = certs.path() / "ca.pem";
    options.anonymous = server::Role::kViewer;
    auto started = server::Server::Start(options);
    ASSERT_TRUE(started.ok()) << started.status().ToString();
    server = std::move(started).value();
  }

  // ListMaps over a channel with these credentials; the status code.
  grpc::StatusCode ListMaps(const std::shared_ptr<grpc::ChannelCredentials>& credentials) {
    // By address: a name would go through c-ares, which leaks a few bytes (LeakSanitizer); the
    // server certificate names 127.0.0.1 too.
    auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(server->port()), credentials);
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    v1::ListMapsResponse response;
    return v1::MapService::NewStub(channel)->ListMaps(&ctx, {}, &response).error_code();
  }

  grpc::SslCredentialsOptions Trusting(bool with_client_cert) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = ReadFile(certs.path() / "ca.pem");
    if (with_client_cert) {
      ssl.pem_cert_chain = ReadFile(certs.path() / "client.pem");
      ssl.pem_private_key = ReadFile(certs.path() / "client.key");
    }
    return ssl;
  }

  TempDir certs, db;
  std::unique_ptr<server::Server> server;
};

TEST_F(AccessTlsTest, AClientThatTrustsTheCaConnectsAndOthersFailCleanly) {
  Start(/*mutual=*/false);
  EXPECT_EQ(ListMaps(grpc::SslCredentials(Trusting(false))), grpc::StatusCode::OK);
  // The system's roots do not include the home CA.
  EXPECT_EQ(ListMaps(grpc::SslCredentials({})), grpc::StatusCode::UNAVAILABLE);
  // Plain text to the TLS port: refused at once, not after the deadline.
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(ListMaps(grpc::InsecureChannelCredentials()), grpc::StatusCode::UNAVAILABLE);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
}

TEST_F(AccessTlsTest, MutualTlsNeedsAClientCertificateTheCaSigned) {
  Start(/*mutual=*/true);
  EXPECT_EQ(ListMaps(grpc::SslCredentials(Trusting(true))), grpc::StatusCode::OK);
  EXPECT_EQ(ListMaps(grpc::SslCredentials(Trusting(false))), grpc::StatusCode::UNAVAILABLE);
}

TEST_F(AccessTlsTest, UnreadableOrNonPemFilesAreRefusedAtStart) {
  server::ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.db_path = db.path() / "seekd.db";
  options.tls_cert = certs.path() / "missing.pem";
  options.tls_key = certs.path() / "server.key";
  auto refused = server::Server::Start(options);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(refused.status().message().find("missing.pem"), std::string::npos);
  options.tls_cert = certs.path() / "ca.srl";  // not PEM
  refused = server::Server::Start(options);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("not PEM"), std::string::npos);
}

}  // namespace
}  // namespace seekd::testing
