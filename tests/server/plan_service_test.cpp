// PlanSearch over gRPC on the reference arena: the three configurations of
// data/arena-scenarios.json, each cost function and distance kind, checked against the
// plan's invariants; then the requests it must refuse.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "seekd/maps/costmap.hpp"
#include "seekd/maps/path_distance.hpp"
#include "seekd/maps/polygon.hpp"
#include "seekd/planner/cost.hpp"
#include "seekd/v1/search.grpc.pb.h"
#include "server_fixture.hpp"

namespace seekd::testing {
namespace {

struct PlanServiceTest : ServerTest {
  void SetUp() override {
    ServerTest::SetUp();
    search = v1::SearchService::NewStub(channel);
    ImportArena();
    auto yaml = maps::ParseMapYaml(ReadFile(ReferenceData("arena.yaml")));
    grid = maps::DecodeMapImage(*yaml, ReadFile(ReferenceData("arena.pgm"))).value();
    scenarios = nlohmann::json::parse(ReadFile(ReferenceData("arena-scenarios.json")));
  }

  // Resets the arena's priors from the annotation file, then applies a configuration's overrides.
  std::vector<v1::Location> ApplyConfiguration(const nlohmann::json& config) {
    v1::ImportLocationsRequest reset;
    reset.set_map("arena");
    reset.set_geojson(ReadFile(ReferenceData("arena.geojson")));
    reset.set_replace_existing(true);
    v1::ImportLocationsResponse imported;
    EXPECT_TRUE(locations->ImportLocations(Ctx().get(), reset, &imported).ok());
    for (const auto& [location_name, priors] : config["priors_override"].items()) {
      for (const auto& [object, category] : priors.items()) {
        v1::SetPriorRequest set;
        for (const auto& l : imported.locations()) {
          if (l.name() == location_name) set.set_location_id(l.id());
        }
        set.set_object(object);
        std::string word = category.get<std::string>();
        for (auto& ch : word) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
        v1::PriorCategory c = v1::PRIOR_CATEGORY_UNSPECIFIED;
        EXPECT_TRUE(v1::PriorCategory_Parse(word, &c)) << word;
        set.set_category(c);
        v1::Prior prior;
        EXPECT_TRUE(objects->SetPrior(Ctx().get(), set, &prior).ok());
      }
    }
    v1::ListLocationsRequest list;
    list.set_map("arena");
    v1::ListLocationsResponse response;
    EXPECT_TRUE(locations->ListLocations(Ctx().get(), list, &response).ok());
    return {response.locations().begin(), response.locations().end()};
  }

  v1::PlanSearchRequest Request(const nlohmann::json& config) {
    v1::PlanSearchRequest r;
    r.set_map("arena");
    for (const auto& t : config["targets"]) r.add_targets(t.get<std::string>());
    r.mutable_start()->set_x(scenarios["start_pose"]["x"].get<double>());
    r.mutable_start()->set_y(scenarios["start_pose"]["y"].get<double>());
    r.mutable_start()->set_yaw(scenarios["start_pose"]["yaw"].get<double>());
    r.mutable_parameters()->set_speed_mps(scenarios["speed_mps"].get<double>());
    return r;
  }

  std::unique_ptr<v1::SearchService::Stub> search;
  maps::OccupancyGrid grid;
  nlohmann::json scenarios;
};

maps::Polygon PolygonOf(const v1::Location& l) {
  maps::Polygon p;
  for (const auto& v : l.polygon()) p.emplace_back(v.x(), v.y());
  return p;
}

double ValueOf(const v1::Location& l, const v1::SearchPlan& plan, planner::CostFunction f) {
  double sum = 0;
  for (const auto& t : plan.targets()) {
    const auto it = l.priors().find(t);
    const int c = it == l.priors().end() ? 1 : 4 - static_cast<int>(it->second);  // enum -> value
    sum += planner::ObjectValue(f, static_cast<PriorCategory>(c));
  }
  return sum;
}

// Checks what every plan must satisfy.
void CheckInvariants(const v1::SearchPlan& plan, const std::vector<v1::Location>& locations,
                     const maps::OccupancyGrid& grid, const v1::PlanSearchRequest& request) {
  const auto& params = plan.parameters();
  // The parameters come back with the defaults filled in.
  const double share = request.parameters().level_seen_share();
  EXPECT_DOUBLE_EQ(params.level_seen_share(), share != 0 ? share : 0.9);
  maps::CostmapOptions costmap_options;
  costmap_options.robot_radius_m = params.robot_radius_m();
  const maps::Costmap costmap(grid, costmap_options);
  const Eigen::Vector2d start(request.start().x(), request.start().y());
  const std::int32_t component = costmap.Components()[costmap.Index(*costmap.CellAt(start))];
  const auto f = static_cast<planner::CostFunction>(static_cast<int>(plan.cost_function()) - 1);

  std::map<std::string, const v1::Location*> by_id;
  for (const auto& l : locations) by_id[l.id()] = &l;
  std::map<std::string, std::vector<Eigen::Vector2d>> candidates;
  for (const auto& c : plan.candidates()) {
    for (const auto& v : c.viewpoints()) candidates[c.location_id()].emplace_back(v.x(), v.y());
  }

  // Every location is either visited once or omitted with a reason.
  std::set<std::string> seen;
  for (const auto& s : plan.steps()) EXPECT_TRUE(seen.insert(s.location_id()).second);
  for (const auto& o : plan.omitted()) {
    EXPECT_TRUE(seen.insert(o.location_id()).second);
    EXPECT_FALSE(o.reason().empty());
  }
  EXPECT_EQ(seen.size(), locations.size());

  Eigen::Vector2d current = start;
  double total = 0;
  std::set<std::string> remaining;
  for (const auto& s : plan.steps()) remaining.insert(s.location_id());
  for (const auto& s : plan.steps()) {
    const v1::Location& l = *by_id.at(s.location_id());
    const maps::Polygon polygon = PolygonOf(l);
    const Eigen::Vector2d v(s.viewpoint().x(), s.viewpoint().y());
    // The viewpoint lies in free inflated space, reachable from the start, inside the band.
    const auto cell = costmap.CellAt(v);
    ASSERT_TRUE(cell.has_value());
    EXPECT_TRUE(costmap.IsFree(*cell)) << l.name();
    EXPECT_EQ(costmap.Components()[costmap.Index(*cell)], component) << l.name();
    const double band = maps::PointPolygonDistance(polygon, v);
    EXPECT_GE(band, params.thresh_min_m()) << l.name();
    EXPECT_LE(band, params.thresh_max_m()) << l.name();
    EXPECT_NEAR(s.location_value(), ValueOf(l, plan, f), 1e-12) << l.name();

    // The step's length agrees with the distance it claims to use.
    if (plan.distance() == v1::PATH) {
      const maps::DistanceMatrix matrix(costmap, {current, v});
      ASSERT_TRUE(matrix.at(0, 1).has_value());
      EXPECT_NEAR(s.distance_m(), *matrix.at(0, 1), 1e-4) << l.name();
      ASSERT_GE(s.route_size(), 2);
      for (int i = 1; i < s.route_size(); ++i) {
        const double hop =
            std::hypot(s.route(i).x() - s.route(i - 1).x(), s.route(i).y() - s.route(i - 1).y());
        EXPECT_LE(hop, 1.5 * 2 * grid.info().resolution);  // neighbouring cells
      }
    } else {
      EXPECT_NEAR(s.distance_m(), (v - current).norm(), 1e-9) << l.name();
      // The paper's greedy rule: this step has the highest cost among those left, each measured
      // from its nearest candidate.
      double best = -1e18;
      for (const auto& id : remaining) {
        double nearest = 1e18;
        for (const auto& c : candidates[id]) nearest = std::min(nearest, (c - current).norm());
        best = std::max(
            best, planner::Cost(f, ValueOf(*by_id.at(id), plan, f), nearest, params.weight()));
      }
      EXPECT_NEAR(s.cost(), best, 1e-9) << l.name();
      EXPECT_NEAR(s.cost(), planner::Cost(f, s.location_value(), s.distance_m(), params.weight()),
                  1e-9);
    }
    EXPECT_NEAR(s.travel_time_s(), s.distance_m() / params.speed_mps(), 1e-9);
    total += s.distance_m();
    current = v;
    remaining.erase(s.location_id());
  }
  EXPECT_NEAR(plan.total_distance_m(), total, 1e-9);
  EXPECT_NEAR(plan.total_time_s(), total / params.speed_mps(), 1e-6);
}

TEST_F(PlanServiceTest, EveryConfigurationCostAndDistanceGivesAValidPlan) {
  for (const auto& config : scenarios["configurations"]) {
    const auto locations_now = ApplyConfiguration(config);
    for (auto cost : {v1::NORMAL, v1::WEIGHTED, v1::QUADRATIC}) {
      for (auto distance : {v1::EUCLIDEAN, v1::PATH}) {
        SCOPED_TRACE(config["name"].get<std::string>() + " " + v1::CostFunction_Name(cost) + " " +
                     v1::DistanceKind_Name(distance));
        v1::PlanSearchRequest request = Request(config);
        request.set_cost_function(cost);
        request.set_distance(distance);
        v1::SearchPlan plan;
        const grpc::Status status = search->PlanSearch(Ctx().get(), request, &plan);
        ASSERT_TRUE(status.ok()) << status.error_message();
        ASSERT_FALSE(plan.steps().empty());
        CheckInvariants(plan, locations_now, grid, request);
      }
    }
  }
}

TEST_F(PlanServiceTest, ImpossibleLocationsAreLeftOutAndSaidSo) {
  // config-1 looks for glasses and keys; the bed has glasses unlikely, keys impossible. Looking
  // for keys alone leaves the bed out.
  const auto locations_now = ApplyConfiguration(scenarios["configurations"][0]);
  v1::PlanSearchRequest request = Request(scenarios["configurations"][0]);
  request.clear_targets();
  request.add_targets("keys");
  v1::SearchPlan plan;
  ASSERT_TRUE(search->PlanSearch(Ctx().get(), request, &plan).ok());
  EXPECT_EQ(plan.steps_size(), 4);
  ASSERT_EQ(plan.omitted_size(), 1);
  EXPECT_EQ(plan.omitted(0).location_name(), "bed");
  EXPECT_EQ(plan.omitted(0).reason(), "every target is impossible there");
  CheckInvariants(plan, locations_now, grid, request);
}

// Priors per level count for the location: the bed, where the keys are impossible, given a low
// level (the drawer under it) where they are likely, is planned for; its top keeps the bed's.
TEST_F(PlanServiceTest, ALevelsOwnPriorsCountForItsLocation) {
  const auto locations_now = ApplyConfiguration(scenarios["configurations"][0]);
  v1::UpdateLocationRequest update;
  for (const auto& l : locations_now) {
    if (l.name() == "bed") *update.mutable_location() = l;
  }
  ASSERT_FALSE(update.location().id().empty());
  auto* drawer = update.mutable_location()->add_levels();
  drawer->set_height_m(0.2);
  (*drawer->mutable_priors())["keys"] = v1::LIKELY;
  update.mutable_location()->add_levels()->set_height_m(0.5);
  update.mutable_update_mask()->add_paths("levels");
  v1::Location updated;
  ASSERT_TRUE(locations->UpdateLocation(Ctx().get(), update, &updated).ok());

  v1::PlanSearchRequest request = Request(scenarios["configurations"][0]);
  request.clear_targets();
  request.add_targets("keys");
  v1::SearchPlan plan;
  ASSERT_TRUE(search->PlanSearch(Ctx().get(), request, &plan).ok());
  EXPECT_EQ(plan.steps_size(), 5);
  EXPECT_EQ(plan.omitted_size(), 0);
}

TEST_F(PlanServiceTest, SameSeedSamePlanOtherSeedOtherViewpoints) {
  v1::PlanSearchRequest request = Request(scenarios["configurations"][0]);
  v1::SearchPlan a, b, c;
  ASSERT_TRUE(search->PlanSearch(Ctx().get(), request, &a).ok());
  ASSERT_TRUE(search->PlanSearch(Ctx().get(), request, &b).ok());
  EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString());
  request.mutable_parameters()->set_seed(99);
  ASSERT_TRUE(search->PlanSearch(Ctx().get(), request, &c).ok());
  EXPECT_NE(a.candidates(0).SerializeAsString(), c.candidates(0).SerializeAsString());
}

// A 3 x 3 m map with a closed 1 x 1 m box around (0.75, 0.75) and a table outside it.
std::string BoxedInMap(ServerTest& t) {
  const int n = 60;
  std::string pgm = "P5\n60 60\n255\n";
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      const int row = n - 1 - r;  // map row, from the bottom
      const bool border = c == 0 || row == 0 || c == n - 1 || row == n - 1;
      const bool box = (c >= 5 && c <= 25 && (row == 5 || row == 25)) ||
                       (row >= 5 && row <= 25 && (c == 5 || c == 25));
      const bool table = c >= 40 && c < 48 && row >= 40 && row < 48;
      pgm.push_back(static_cast<char>(border || box || table ? 0 : 254));
    }
  }
  v1::ImportMapRequest request;
  request.set_name("boxed");
  request.set_yaml(
      "resolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  request.set_image_data(pgm);
  v1::Map map;
  EXPECT_TRUE(t.maps->ImportMap(ServerTest::Ctx().get(), request, &map).ok());
  v1::CreateLocationRequest create;
  auto* l = create.mutable_location();
  l->set_map_id("boxed");
  l->set_name("table");
  for (auto [x, y] : {std::pair{2.0, 2.0}, {2.4, 2.0}, {2.4, 2.4}, {2.0, 2.4}}) {
    auto* p = l->add_polygon();
    p->set_x(x);
    p->set_y(y);
  }
  (*l->mutable_priors())["keys"] = v1::LIKELY;
  v1::Location created;
  EXPECT_TRUE(t.locations->CreateLocation(ServerTest::Ctx().get(), create, &created).ok());
  return map.id();
}

TEST_F(PlanServiceTest, RefusesBadRequestsWithClearStatuses) {
  const std::string boxed = BoxedInMap(*this);
  struct Case {
    std::string what;
    grpc::StatusCode code;
    std::function<void(v1::PlanSearchRequest&)> edit;
    std::string message_part;
  };
  const std::vector<Case> cases = {
      {"unknown object", grpc::StatusCode::INVALID_ARGUMENT,
       [](auto& r) { r.add_targets("umbrella"); }, "umbrella"},
      {"no targets", grpc::StatusCode::INVALID_ARGUMENT, [](auto& r) { r.clear_targets(); },
       "target"},
      {"repeated target", grpc::StatusCode::INVALID_ARGUMENT,
       [](auto& r) { r.add_targets("glasses"); }, "twice"},
      {"start outside the map", grpc::StatusCode::INVALID_ARGUMENT,
       [](auto& r) { r.mutable_start()->set_x(12.0); }, "outside"},
      {"start not finite", grpc::StatusCode::INVALID_ARGUMENT,
       [](auto& r) { r.mutable_start()->set_y(std::nan("")); }, "finite"},
      {"start inside a wall", grpc::StatusCode::FAILED_PRECONDITION,
       [](auto& r) {
         r.mutable_start()->set_x(0.02);
         r.mutable_start()->set_y(0.02);
       },
       "obstacle"},
      {"start inside furniture", grpc::StatusCode::FAILED_PRECONDITION,
       [](auto& r) {
         r.mutable_start()->set_x(8.0);
         r.mutable_start()->set_y(1.2);
       },
       "obstacle"},
      {"start that reaches no location", grpc::StatusCode::FAILED_PRECONDITION,
       [&](auto& r) {
         r.set_map(boxed);
         r.clear_targets();
         r.add_targets("keys");
         r.mutable_start()->set_x(0.75);
         r.mutable_start()->set_y(0.75);
       },
       "reached"},
      {"unknown map", grpc::StatusCode::NOT_FOUND, [](auto& r) { r.set_map("attic"); }, "attic"},
      {"band upside down", grpc::StatusCode::INVALID_ARGUMENT,
       [](auto& r) {
         r.mutable_parameters()->set_thresh_min_m(1.0);
         r.mutable_parameters()->set_thresh_max_m(0.5);
       },
       "thresh_min_m"},
      {"negative radius", grpc::StatusCode::INVALID_ARGUMENT,
       [](auto& r) { r.mutable_parameters()->set_robot_radius_m(-1); }, "robot_radius_m"},
      {"level share above one", grpc::StatusCode::INVALID_ARGUMENT,
       [](auto& r) { r.mutable_parameters()->set_level_seen_share(1.5); }, "level_seen_share"},
      {"negative level share", grpc::StatusCode::INVALID_ARGUMENT,
       [](auto& r) { r.mutable_parameters()->set_level_seen_share(-0.2); }, "(0, 1]"},
      {"unknown cost function", grpc::StatusCode::INVALID_ARGUMENT,
       [](auto& r) { r.set_cost_function(static_cast<v1::CostFunction>(42)); }, "cost_function"},
  };
  for (const auto& c : cases) {
    v1::PlanSearchRequest request = Request(scenarios["configurations"][0]);
    c.edit(request);
    v1::SearchPlan plan;
    const grpc::Status status = search->PlanSearch(Ctx().get(), request, &plan);
    EXPECT_EQ(status.error_code(), c.code) << c.what << ": " << status.error_message();
    EXPECT_NE(status.error_message().find(c.message_part), std::string::npos)
        << c.what << ": " << status.error_message();
  }
}

}  // namespace
}  // namespace seekd::testing
