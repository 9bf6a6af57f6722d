// seekd's metrics: the text format on its own, then GET /metrics on a real seekd after a
// scripted search, the counters checked for their exact values and the token checked as for any
// viewer call.

#include "seekd/server/metrics.hpp"

#include <cmath>
#include <sstream>

#include "arena_robot.hpp"
#include "seekd/server/auth.hpp"
#include "seekd/v1/search.grpc.pb.h"
#include "server_fixture.hpp"
// Last: it brings in <resolv.h>, whose _res macro breaks Eigen's headers included after it.
#include <httplib.h>

namespace seekd {
namespace {

using server::Metrics;
using server::Role;

// The value of the sample whose name and labels are exactly `series`; NaN when there is none.
double Sample(const std::string& text, const std::string& series) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(series + " ", 0) == 0) return std::stod(line.substr(series.size() + 1));
  }
  return std::nan("");
}

TEST(MetricsTest, WritesCountersAndHistogramsInPrometheusTextFormat) {
  Metrics m;
  m.Count("seekd_searches_started_total", {{"cost_function", "normal"}});
  m.Count("seekd_searches_started_total", {{"cost_function", "normal"}}, 2);
  m.RpcAnswered("/seekd.v1.SearchService/StartSearch", 5, 0.002);
  m.RpcAnswered("/seekd.v1.SearchService/StartSearch", 5, 0.2);
  const std::string text = m.Text();
  EXPECT_NE(text.find("# TYPE seekd_searches_started_total counter\n"
                      "seekd_searches_started_total{cost_function=\"normal\"} 3\n"),
            std::string::npos)
      << text;
  EXPECT_EQ(Sample(text,
                   "seekd_rpcs_total{method=\"/seekd.v1.SearchService/StartSearch\","
                   "code=\"NOT_FOUND\"}"),
            2);
  // Cumulative buckets: 0.002 s falls in le="0.005", 0.2 s in le="0.5".
  const std::string rpc =
      "seekd_rpc_duration_seconds_bucket{method=\"/seekd.v1.SearchService/"
      "StartSearch\",le=\"";
  EXPECT_EQ(Sample(text, rpc + "0.001\"}"), 0);
  EXPECT_EQ(Sample(text, rpc + "0.005\"}"), 1);
  EXPECT_EQ(Sample(text, rpc + "0.1\"}"), 1);
  EXPECT_EQ(Sample(text, rpc + "0.5\"}"), 2);
  EXPECT_EQ(Sample(text, rpc + "+Inf\"}"), 2);
  EXPECT_NEAR(Sample(text,
                     "seekd_rpc_duration_seconds_sum{method=\"/seekd.v1.SearchService/"
                     "StartSearch\"}"),
              0.202, 1e-9);
  EXPECT_EQ(Sample(text, "seekd_build_info{version=\"" SEEKD_TEST_VERSION "\"}"), 1);
  // A label value is quoted with its backslashes, quotes and newlines escaped.
  m.Count("seekd_recoveries_total", {{"robot", "a\"b\\c\nd"}});
  EXPECT_NE(m.Text().find("seekd_recoveries_total{robot=\"a\\\"b\\\\c\\nd\"} 1"),
            std::string::npos);
}

struct MetricsServiceTest : testing::ServerTest {
  void ConfigureOptions(server::ServerOptions& options) override {
    token = ServeHttpWithTokens(options);
  }
  void SetUp() override {
    ServerTest::SetUp();
    search = v1::SearchService::NewStub(channel);
  }
  std::unique_ptr<grpc::ClientContext> As(Role role) {
    auto ctx = std::make_unique<grpc::ClientContext>();
    ctx->AddMetadata("authorization", "Bearer " + token.at(role));
    ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    return ctx;
  }
  // GET /metrics with `bearer` (none when empty): the HTTP status and the body.
  std::pair<int, std::string> Scrape(const std::string& bearer) {
    httplib::Client client("127.0.0.1", server->http_port());
    httplib::Headers headers;
    if (!bearer.empty()) headers.emplace("Authorization", "Bearer " + bearer);
    auto res = client.Get("/metrics", headers);
    if (!res) return {0, ""};
    if (res->status == 200) {
      EXPECT_EQ(res->get_header_value("Content-Type"), "text/plain; version=0.0.4; charset=utf-8");
    }
    return {res->status, res->body};
  }
  // A search for the keys with the simulated robot, watched to its end; its record.
  v1::Search SearchForTheKeys() {
    v1::StartSearchRequest request;
    request.set_map("arena");
    request.add_targets("keys");
    request.set_robot("sim-1");
    request.set_stop_when_found(true);
    v1::Search started;
    EXPECT_TRUE(search->StartSearch(As(Role::kOperator).get(), request, &started).ok());
    v1::WatchSearchRequest watch;
    watch.set_id(started.id());
    auto ctx = As(Role::kViewer);
    auto reader = search->WatchSearch(ctx.get(), watch);
    for (v1::SearchEvent e; reader->Read(&e);) {
      if (e.kind() == v1::SearchEvent::LOOKED || e.kind() == v1::SearchEvent::DETECTION) ++looks;
    }
    EXPECT_TRUE(reader->Finish().ok());
    v1::GetSearchRequest get;
    get.set_id(started.id());
    v1::Search ended;
    EXPECT_TRUE(search->GetSearch(As(Role::kViewer).get(), get, &ended).ok());
    return ended;
  }

  std::map<Role, std::string> token;
  std::unique_ptr<v1::SearchService::Stub> search;
  int looks = 0;  // the detection attempts the search's events tell of
};

TEST_F(MetricsServiceTest, AViewerReadsWhatAScriptedSearchDid) {
  // Imported as admin: the arena and its priors.
  v1::ImportMapRequest import = ArenaImport();
  v1::Map map;
  ASSERT_TRUE(maps->ImportMap(As(Role::kAdmin).get(), import, &map).ok());
  v1::ImportLocationsRequest locations_request;
  locations_request.set_map("arena");
  locations_request.set_geojson(testing::ReadFile(testing::ReferenceData("arena.geojson")));
  v1::ImportLocationsResponse imported;
  ASSERT_TRUE(
      locations->ImportLocations(As(Role::kAdmin).get(), locations_request, &imported).ok());

  const v1::Search done = SearchForTheKeys();
  EXPECT_EQ(done.state(), v1::SUCCEEDED);
  // A start that is refused: an unknown robot.
  v1::StartSearchRequest bad;
  bad.set_map("arena");
  bad.add_targets("keys");
  bad.set_robot("ghost");
  v1::Search refused;
  EXPECT_EQ(search->StartSearch(As(Role::kOperator).get(), bad, &refused).error_code(),
            grpc::StatusCode::NOT_FOUND);

  const auto [status, text] = Scrape(token.at(Role::kViewer));
  ASSERT_EQ(status, 200) << text;
  EXPECT_EQ(Sample(text, "seekd_searches_started_total{cost_function=\"normal\"}"), 1) << text;
  EXPECT_EQ(
      Sample(text, "seekd_searches_ended_total{state=\"SUCCEEDED\",cost_function=\"normal\"}"), 1);
  EXPECT_EQ(Sample(text, "seekd_search_duration_seconds_count{state=\"SUCCEEDED\"}"), 1);
  EXPECT_EQ(Sample(text, "seekd_time_to_find_seconds_count"), 1);  // one target, found once
  EXPECT_EQ(Sample(text, "seekd_events_stored_total"), static_cast<double>(done.last_sequence()));
  EXPECT_EQ(Sample(text,
                   "seekd_rpcs_total{method=\"/seekd.v1.SearchService/StartSearch\","
                   "code=\"OK\"}"),
            1);
  EXPECT_EQ(Sample(text,
                   "seekd_rpcs_total{method=\"/seekd.v1.SearchService/StartSearch\","
                   "code=\"NOT_FOUND\"}"),
            1);
  EXPECT_EQ(Sample(text,
                   "seekd_rpcs_total{method=\"/seekd.v1.MapService/ImportMap\","
                   "code=\"OK\"}"),
            1);
  EXPECT_EQ(Sample(text, "seekd_robot_busy{robot=\"sim-1\"}"), 0);
  EXPECT_GT(looks, 0);
  EXPECT_EQ(Sample(text, "seekd_detector_seconds_count{robot=\"sim-1\"}"), looks);
  EXPECT_GT(Sample(text, "seekd_database_bytes{file=\"database\"}"), 0);
  EXPECT_EQ(Sample(text, "seekd_build_info{version=\"" SEEKD_TEST_VERSION "\"}"), 1);
}

TEST_F(MetricsServiceTest, TheMetricsNeedAToken) {
  const auto [missing, missing_body] = Scrape("");
  EXPECT_EQ(missing, 401) << missing_body;
  const auto [forged, forged_body] = Scrape("tok-1.not-a-secret");
  EXPECT_EQ(forged, 401) << forged_body;
  const auto [viewer, text] = Scrape(token.at(Role::kViewer));
  EXPECT_EQ(viewer, 200);
  EXPECT_EQ(Sample(text, "seekd_watchers"), 0);
}

}  // namespace
}  // namespace seekd
