// The HTTP side against a real seekd: the JSON API in the Connect protocol's unary
// form with the gRPC port's tokens and roles, and WatchSearch as Server-Sent Events that resume
// from Last-Event-ID with no gap and no duplicate.

#include <google/protobuf/util/json_util.h>

#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "arena_robot.hpp"
#include "seekd/server/auth.hpp"
#include "seekd/storage/repositories.hpp"
#include "seekd/v1/search.pb.h"
#include "server_fixture.hpp"
// Last: it brings in <resolv.h>, whose _res macro breaks Eigen's headers included after it.
#include <httplib.h>

namespace seekd {
namespace {

using nlohmann::json;
using server::Role;

// One SSE message: its id and its data as JSON.
struct Sse {
  long long id = 0;
  json data;
  std::string event;
};

std::vector<Sse> ParseSse(const std::string& text) {
  std::vector<Sse> out;
  std::istringstream lines(text);
  Sse current;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("id: ", 0) == 0) current.id = std::stoll(line.substr(4));
    if (line.rfind("event: ", 0) == 0) current.event = line.substr(7);
    if (line.rfind("data: ", 0) == 0) current.data = json::parse(line.substr(6));
    if (line.empty() && !current.data.is_null()) out.push_back(std::exchange(current, {}));
  }
  return out;
}

struct HttpGatewayTest : testing::ServerTest {
  void ConfigureOptions(server::ServerOptions& options) override {
    token = ServeHttpWithTokens(options);
  }

  httplib::Client Client() {
    httplib::Client client("127.0.0.1", server->http_port());
    client.set_read_timeout(60, 0);
    return client;
  }

  static httplib::Headers As(const std::string& bearer) {
    if (bearer.empty()) return {};
    return {{"Authorization", "Bearer " + bearer}};
  }

  // POST /seekd.v1.<method> with `body`; the HTTP status and the reply as JSON.
  std::pair<int, json> Post(const std::string& method, const std::string& body,
                            const std::string& bearer) {
    auto client = Client();
    auto res = client.Post("/seekd.v1." + method, As(bearer), body, "application/json");
    if (!res) return {0, json()};
    return {res->status, json::parse(res->body, nullptr, false)};
  }

  static std::string Json(const google::protobuf::Message& m) {
    std::string out;
    EXPECT_TRUE(google::protobuf::util::MessageToJsonString(m, &out).ok());
    return out;
  }

  void ImportArenaOverHttp(const std::string& bearer) {
    auto [status, map] = Post("MapService/ImportMap", Json(ArenaImport()), bearer);
    ASSERT_EQ(status, 200) << map.dump();
    v1::ImportLocationsRequest locations;
    locations.set_map("arena");
    locations.set_geojson(testing::ReadFile(testing::ReferenceData("arena.geojson")));
    auto [status2, imported] = Post("LocationService/ImportLocations", Json(locations), bearer);
    ASSERT_EQ(status2, 200) << imported.dump();
  }

  // The whole event stream of `search`, from after `last_event_id` (none when empty).
  std::vector<Sse> Watch(const std::string& search, const std::string& bearer,
                         const std::string& last_event_id = "", int* status = nullptr) {
    auto client = Client();
    httplib::Headers headers = As(bearer);
    if (!last_event_id.empty()) headers.emplace("Last-Event-ID", last_event_id);
    std::string body;
    auto res = client.Get("/seekd.v1.SearchService/WatchSearch?id=" + search, headers,
                          [&](const char* data, size_t n) {
                            body.append(data, n);
                            return true;
                          });
    if (status) *status = res ? res->status : 0;
    return ParseSse(body);
  }

  std::map<Role, std::string> token;
};

TEST_F(HttpGatewayTest, UnaryCallsAreJsonWithTheGrpcPortsTokensAndRoles) {
  auto [none, refused] = Post("MapService/ListMaps", "{}", "");
  EXPECT_EQ(none, 401);
  EXPECT_EQ(refused["code"], "unauthenticated");
  auto [bad_token, unknown] = Post("MapService/ListMaps", "{}", "seekd_1_" + std::string(64, '0'));
  EXPECT_EQ(bad_token, 401);

  auto [viewer_import, denied] =
      Post("MapService/ImportMap", Json(ArenaImport()), token[Role::kViewer]);
  EXPECT_EQ(viewer_import, 403);
  EXPECT_EQ(denied["code"], "permission_denied");
  EXPECT_NE(denied["message"].get<std::string>().find("needs admin"), std::string::npos)
      << denied.dump();

  auto [imported, map] = Post("MapService/ImportMap", Json(ArenaImport()), token[Role::kAdmin]);
  ASSERT_EQ(imported, 200) << map.dump();
  EXPECT_EQ(map["name"], "arena");
  EXPECT_EQ(map["width"], 200);  // uint32 in JSON is a number; defaults are printed too

  auto [bad, why] =
      Post("MapService/ImportMap", R"({"name": "x", "colour": 3})", token[Role::kAdmin]);
  EXPECT_EQ(bad, 400);
  EXPECT_EQ(why["code"], "invalid_argument");
  auto [again, duplicate] = Post("MapService/ImportMap", Json(ArenaImport()), token[Role::kAdmin]);
  EXPECT_EQ(again, 409) << duplicate.dump();  // already_exists
  auto [listed, maps] = Post("MapService/ListMaps", "{}", token[Role::kViewer]);
  ASSERT_EQ(listed, 200);
  EXPECT_EQ(maps["maps"].size(), 1u) << "a refused call stored something";

  auto [missing, not_found] =
      Post("SearchService/GetSearch", R"({"id": "search-9"})", token[Role::kViewer]);
  EXPECT_EQ(missing, 404);
  EXPECT_EQ(not_found["code"], "not_found");
  auto [nothing, unimplemented] = Post("NoService/Nothing", "{}", token[Role::kAdmin]);
  EXPECT_EQ(nothing, 501);
  auto client = Client();
  auto text =
      client.Post("/seekd.v1.MapService/ListMaps", As(token[Role::kAdmin]), "{}", "text/plain");
  ASSERT_TRUE(text);
  EXPECT_EQ(text->status, 415);
  // DNS rebinding: a page from another name that resolves to 127.0.0.1 is refused.
  httplib::Headers rebound = As(token[Role::kAdmin]);
  rebound.emplace("Host", "seekd.attacker.example");
  auto other = client.Post("/seekd.v1.MapService/ListMaps", rebound, "{}", "application/json");
  ASSERT_TRUE(other);
  EXPECT_EQ(other->status, 403);
  EXPECT_NE(other->body.find("loopback names only"), std::string::npos) << other->body;
}

TEST_F(HttpGatewayTest, AWatchStreamsEveryEventOnceAndResumesFromLastEventId) {
  ImportArenaOverHttp(token[Role::kAdmin]);
  v1::StartSearchRequest start;
  start.set_map("arena");
  start.add_targets("glasses");
  start.set_robot("sim-1");
  start.set_stop_when_found(true);
  auto [viewer_start, denied] =
      Post("SearchService/StartSearch", Json(start), token[Role::kViewer]);
  EXPECT_EQ(viewer_start, 403) << "a viewer may watch but not start";
  auto [started, search] = Post("SearchService/StartSearch", Json(start), token[Role::kOperator]);
  ASSERT_EQ(started, 200) << search.dump();
  const std::string id = search["id"];

  int status = 0;
  const std::vector<Sse> all = Watch(id, token[Role::kViewer], "", &status);
  EXPECT_EQ(status, 200);
  ASSERT_GT(all.size(), 3u);
  for (size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].id, static_cast<long long>(i + 1)) << "a gap or a duplicate";
    EXPECT_EQ(all[i].data["sequence"], std::to_string(i + 1));  // int64 is a JSON string
  }
  EXPECT_EQ(all.back().data["kind"], "FINISHED");
  EXPECT_EQ(all.back().data["state"], "SUCCEEDED");

  const long long cut = static_cast<long long>(all.size()) / 2;
  const std::vector<Sse> rest = Watch(id, token[Role::kViewer], std::to_string(cut));
  ASSERT_EQ(rest.size(), all.size() - static_cast<size_t>(cut));
  EXPECT_EQ(rest.front().id, cut + 1);
  EXPECT_EQ(rest.back().data, all.back().data);

  Watch("search-99", token[Role::kViewer], "", &status);
  EXPECT_EQ(status, 404);
  Watch(id, "", "", &status);
  EXPECT_EQ(status, 401);
  Watch(id, token[Role::kViewer], "yesterday", &status);
  EXPECT_EQ(status, 400);
}

// A stream whose search is idle gets heartbeat comments, so that a proxy keeps it open and a
// browser that has gone is noticed before the next event.
struct HttpGatewayHeartbeatTest : HttpGatewayTest {
  void ConfigureOptions(server::ServerOptions& options) override {
    HttpGatewayTest::ConfigureOptions(options);
    options.robots[0].sim.time_scale = 1;  // real time: seconds between events
    options.http_heartbeat = std::chrono::milliseconds(100);
  }
};

TEST_F(HttpGatewayHeartbeatTest, AnIdleStreamGetsKeepAliveComments) {
  ImportArenaOverHttp(token[Role::kAdmin]);
  v1::StartSearchRequest start;
  start.set_map("arena");
  start.add_targets("glasses");
  start.set_robot("sim-1");
  auto [started, search] = Post("SearchService/StartSearch", Json(start), token[Role::kOperator]);
  ASSERT_EQ(started, 200) << search.dump();
  auto client = Client();
  std::string body;
  int comments = 0;
  client.Get("/seekd.v1.SearchService/WatchSearch?id=" + search["id"].get<std::string>(),
             As(token[Role::kViewer]), [&](const char* data, size_t n) {
               body.append(data, n);
               for (size_t at = 0; (at = body.find(": keep-alive\n\n", at)) != std::string::npos;
                    at += 1) {
                 ++comments;
               }
               if (comments >= 3) return false;  // the browser goes
               comments = 0;
               return true;
             });
  EXPECT_GE(comments, 3) << body;
  EXPECT_FALSE(ParseSse(body).empty()) << "the events before the comments";
  json cancel = {{"id", search["id"]}};
  auto [cancelled, reply] =
      Post("SearchService/CancelSearch", cancel.dump(), token[Role::kOperator]);
  EXPECT_EQ(cancelled, 200) << reply.dump();
}

// HTTPS with the gRPC port's certificate files (scripts/seekd-cert.sh), mutual TLS included.
struct HttpGatewayTlsTest : ::testing::Test {
  void SetUp() override {
    if (!testing::MakeCertificates(certs.path()))
      GTEST_SKIP() << "openssl is not installed (scripts/deps/test.txt installs it)";
  }

  void Start(bool mutual) {
    server::ServerOptions options;
    options.listen = "127.0.0.1:0";
    options.http_listen = "127.0.0.1:0";
    options.db_path = db.path() / "seekd.db";
    options.tls_cert = certs.path() / "server.pem";
    options.tls_key = certs.path() / "server.key";
    if (mutual) options.tls_client_ca = certs.path() / "ca.pem";
    options.anonymous = Role::kViewer;
    auto started = server::Server::Start(options);
    ASSERT_TRUE(started.ok()) << started.status().ToString();
    server = std::move(started).value();
  }

  // ListMaps over HTTPS trusting the home CA (and with the client certificate); the status, 0
  // when the connection failed.
  int ListMaps(bool client_certificate) {
    auto client = client_certificate ? httplib::SSLClient("127.0.0.1", server->http_port(),
                                                          (certs.path() / "client.pem").string(),
                                                          (certs.path() / "client.key").string())
                                     : httplib::SSLClient("127.0.0.1", server->http_port());
    client.set_ca_cert_path((certs.path() / "ca.pem").string());
    client.enable_server_certificate_verification(true);
    client.set_connection_timeout(5, 0);
    auto res = client.Post("/seekd.v1.MapService/ListMaps", "{}", "application/json");
    return res ? res->status : 0;
  }

  testing::TempDir certs, db;
  std::unique_ptr<server::Server> server;
};

TEST_F(HttpGatewayTlsTest, TheHttpPortServesTlsWithTheSameCertificate) {
  Start(/*mutual=*/false);
  EXPECT_EQ(ListMaps(false), 200);
  httplib::Client plain("127.0.0.1", server->http_port());
  plain.set_read_timeout(5, 0);
  auto res = plain.Post("/seekd.v1.MapService/ListMaps", "{}", "application/json");
  EXPECT_TRUE(!res || res->status >= 400) << "plain HTTP to the HTTPS port was answered";
}

TEST_F(HttpGatewayTlsTest, MutualTlsNeedsAClientCertificateTheCaSigned) {
  Start(/*mutual=*/true);
  EXPECT_EQ(ListMaps(true), 200);
  EXPECT_EQ(ListMaps(false), 0);
}

}  // namespace
}  // namespace seekd
