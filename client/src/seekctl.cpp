#include "seekctl.hpp"

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "choices.hpp"
#include "errors.hpp"
#include "health_command.hpp"
#include "image_commands.hpp"
#include "plan_drawing.hpp"
#include "search_commands.hpp"
#include "seekd/v1/locations.grpc.pb.h"
#include "seekd/v1/maps.grpc.pb.h"
#include "seekd/v1/objects.grpc.pb.h"
#include "seekd/v1/search.grpc.pb.h"
#include "table.hpp"
#include "where_command.hpp"

namespace seekd::client {
namespace {

namespace fs = std::filesystem;

std::string CategoryWord(v1::PriorCategory c) {
  switch (c) {
    case v1::GUARANTEED:
      return "guaranteed";
    case v1::LIKELY:
      return "likely";
    case v1::UNLIKELY:
      return "unlikely";
    case v1::IMPOSSIBLE:
      return "impossible";
    default:
      return "-";
  }
}

std::string PriorsText(const v1::Location& l) {
  std::map<std::string, v1::PriorCategory> sorted(l.priors().begin(), l.priors().end());
  std::string out;
  for (const auto& [object, category] : sorted) {
    if (!out.empty()) out += ", ";
    out += object + "=" + CategoryWord(category);
  }
  return out.empty() ? "-" : out;
}

std::string BoundsText(const v1::Location& l) {
  if (l.polygon_size() == 0) return "-";
  double x0 = l.polygon(0).x(), x1 = x0, y0 = l.polygon(0).y(), y1 = y0;
  for (const auto& p : l.polygon()) {
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y());
    y1 = std::max(y1, p.y());
  }
  return "[" + Fixed(x0, 2) + ", " + Fixed(y0, 2) + "]-[" + Fixed(x1, 2) + ", " + Fixed(y1, 2) +
         "]";
}

void PrintMaps(const std::vector<v1::Map>& maps) {
  Table t({"ID", "NAME", "SIZE (cells)", "RESOLUTION (m)", "SIZE (m)", "FREE", "OCCUPIED",
           "UNKNOWN", "LOCATIONS"});
  for (const auto& m : maps) {
    t.AddRow({m.id(), m.name(), std::to_string(m.width()) + " x " + std::to_string(m.height()),
              Fixed(m.resolution(), 3),
              Fixed(m.width() * m.resolution(), 2) + " x " + Fixed(m.height() * m.resolution(), 2),
              std::to_string(m.free_cells()), std::to_string(m.occupied_cells()),
              std::to_string(m.unknown_cells()), std::to_string(m.location_count())});
  }
  t.Print(std::cout);
}

// The height, or each level's from the lowest ("0.10 / 0.50 / 1.20").
std::string HeightText(const v1::Location& l) {
  if (l.levels_size() == 0) return Fixed(l.height_m(), 2);
  std::string out;
  for (const auto& level : l.levels()) {
    if (!out.empty()) out += " / ";
    out += Fixed(level.height_m(), 2);
  }
  return out;
}

void PrintLocations(const std::vector<v1::Location>& locations) {
  Table t({"ID", "NAME", "VERTICES", "BOUNDS (m)", "HEIGHT (m)", "PRIORS"});
  for (const auto& l : locations) {
    t.AddRow({l.id(), l.name(), std::to_string(l.polygon_size()), BoundsText(l), HeightText(l),
              PriorsText(l)});
  }
  t.Print(std::cout);
}

}  // namespace

std::shared_ptr<grpc::Channel> Seekctl::Channel() {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(80 << 20);
  args.SetMaxSendMessageSize(80 << 20);
  if (!access_.tls_server_name.empty()) args.SetSslTargetNameOverride(access_.tls_server_name);
  std::string error;
  auto credentials = ChannelCredentials(access_, server_, error);
  if (!credentials) {
    std::cerr << "seekctl: " << error << "\n";
    std::exit(2);
  }
  return grpc::CreateCustomChannel(server_, credentials, args);
}

grpc::Status Seekctl::ListAllLocations(const std::string& map, std::vector<v1::Location>* out) {
  auto stub = v1::LocationService::NewStub(Channel());
  v1::ListLocationsRequest request;
  request.set_map(map);
  request.set_page_size(1000);
  do {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() +
                     std::chrono::milliseconds(static_cast<long>(timeout_s_ * 1000)));
    v1::ListLocationsResponse page;
    if (auto status = stub->ListLocations(&ctx, request, &page); !status.ok()) return status;
    out->insert(out->end(), page.locations().begin(), page.locations().end());
    request.set_page_token(page.next_page_token());
  } while (!request.page_token().empty());
  return grpc::Status::OK;
}

int Seekctl::Run() {
  if (!command_) {
    std::cerr << "seekctl: name a command; see seekctl --help\n";
    return 2;
  }
  return command_();
}

void Seekctl::Register(CLI::App& app) {
  app.add_option("--server", server_, "seekd address, host:port")->capture_default_str();
  app.add_option("--timeout", timeout_s_, "Deadline per call, seconds")->capture_default_str();
  AddAccessFlags(app, access_);
  app.require_subcommand(1);

  CLI::App& map = AddMapCommands(app);
  AddLocationCommands(app);
  CLI::App& object = AddObjectCommands(app);
  AddPlanCommand(app);
  const auto channel = [this] { return Channel(); };
  RegisterSearchCommands(app, channel, server_, timeout_s_, command_);
  RegisterImageCommands(map, object, *app.get_subcommand("search"), channel, server_, timeout_s_,
                        command_);
  RegisterHealthCommand(app, channel, server_, timeout_s_, command_);
  RegisterWhereCommand(app, channel, server_, timeout_s_, command_);
  RegisterTokenCommands(app, channel, server_, timeout_s_, command_);
  AddPriorCommands(app);
}

// The subcommand, when chosen, sets the command that Run() runs after parsing.
void Seekctl::Bind(CLI::App& subcommand, int (Seekctl::*command)()) {
  subcommand.callback(
      [this, command] { command_ = [this, command] { return (this->*command)(); }; });
}

std::unique_ptr<grpc::ClientContext> Seekctl::Context() const { return CallContext(timeout_s_); }

CLI::App& Seekctl::AddMapCommands(CLI::App& app) {
  CLI::App* map = app.add_subcommand("map", "Maps (homes as occupancy grids)");
  map->require_subcommand(1);

  CLI::App* map_import = map->add_subcommand("import", "Import a ROS map_server YAML + image");
  map_import->add_option("name", name_, "Name for the map")->required();
  map_import->add_option("yaml", file_, "The map_server YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  map_import->add_option("--image", image_,
                         "The PGM/PNG image (default: the YAML's 'image', "
                         "relative to the YAML file)");
  Bind(*map_import, &Seekctl::ImportMap);

  CLI::App* map_list = map->add_subcommand("list", "List maps");
  Bind(*map_list, &Seekctl::ListMaps);

  CLI::App* map_show = map->add_subcommand("show", "Show a map, its locations and their priors");
  map_show->add_option("map", map_, "Map id or name")->required();
  Bind(*map_show, &Seekctl::ShowMap);

  CLI::App* map_delete = map->add_subcommand("delete", "Delete a map");
  map_delete->add_option("map", map_, "Map id or name")->required();
  map_delete->add_flag("--force", force_, "Also delete the map's locations");
  Bind(*map_delete, &Seekctl::DeleteMap);
  return *map;
}

void Seekctl::AddLocationCommands(CLI::App& app) {
  CLI::App* location = app.add_subcommand("location", "Locations (furniture polygons)");
  location->require_subcommand(1);

  CLI::App* loc_import = location->add_subcommand("import", "Import a GeoJSON FeatureCollection");
  loc_import->add_option("map", map_, "Map id or name")->required();
  loc_import->add_option("file", file_, "GeoJSON file")->required()->check(CLI::ExistingFile);
  loc_import->add_flag("--replace", replace_, "Replace the map's existing locations");
  Bind(*loc_import, &Seekctl::ImportLocations);

  CLI::App* loc_export = location->add_subcommand("export", "Export a map's locations as GeoJSON");
  loc_export->add_option("map", map_, "Map id or name")->required();
  loc_export->add_option("-o,--output", output_, "File to write (default: standard output)");
  Bind(*loc_export, &Seekctl::ExportLocations);

  CLI::App* loc_list = location->add_subcommand("list", "List a map's locations");
  loc_list->add_option("map", map_, "Map id or name")->required();
  Bind(*loc_list, &Seekctl::ListLocations);

  CLI::App* loc_show = location->add_subcommand("show", "Show one location with its vertices");
  loc_show->add_option("id", id_, "Location id, e.g. loc-3")->required();
  Bind(*loc_show, &Seekctl::ShowLocation);

  CLI::App* loc_delete = location->add_subcommand("delete", "Delete a location and its priors");
  loc_delete->add_option("id", id_, "Location id")->required();
  Bind(*loc_delete, &Seekctl::DeleteLocation);
}

CLI::App& Seekctl::AddObjectCommands(CLI::App& app) {
  CLI::App* object = app.add_subcommand("object", "Objects that can be searched for");
  object->require_subcommand(1);
  CLI::App* obj_list = object->add_subcommand("list", "List objects");
  Bind(*obj_list, &Seekctl::ListObjects);
  CLI::App* obj_create = object->add_subcommand("create", "Create an object");
  obj_create->add_option("name", name_, "Object name (lower case)")->required();
  obj_create->add_option("--categories", categories_, kCategoriesHelp)->delimiter(',');
  Bind(*obj_create, &Seekctl::CreateObject);
  CLI::App* obj_categories = object->add_subcommand(
      "categories", "Set what the category detector finds an object as (none: clear them)");
  obj_categories->add_option("object", object_, "Object name or id")->required();
  obj_categories->add_option("categories", categories_, kCategoriesHelp)->delimiter(',');
  Bind(*obj_categories, &Seekctl::SetObjectCategories);
  return *object;
}

void Seekctl::AddPlanCommand(CLI::App& app) {
  CLI::App* plan =
      app.add_subcommand("plan", "Plan where and in which order to look (moves no robot)");
  plan->add_option("--map", map_, "Map id or name")->required();
  plan->add_option("--objects", objects_, "Target objects, comma-separated")
      ->required()
      ->delimiter(',');
  plan->add_option("--start", start_,
                   "Start pose x,y[,yaw] in metres and radians; for several robots (expected_time) "
                   "x,y,yaw once per robot")
      ->delimiter(',')
      ->expected(2, 3 * 8);
  plan->add_option("--robot", plan_robots_,
                   "expected_time: plan for these robots, comma-separated, each at its own pace, "
                   "from --start (once per robot) or else where each stands")
      ->delimiter(',');
  plan->add_option("--cost", cost_, kCostHelp)
      ->capture_default_str()
      ->check(CLI::IsMember(Words(CostFunctions())));
  plan->add_option("--strategy", strategy_,
                   "expected_time: the strategy whose search times the plan assumes")
      ->capture_default_str()
      ->check(CLI::IsMember(Words(Strategies())));
  plan->add_option("--budget", budget_s_,
                   "expected_time: plan to find the most within this many seconds (default: "
                   "minimise the expected time)");
  plan->add_option("--distance", distance_, "euclidean (the paper) or path (on the costmap)")
      ->capture_default_str()
      ->check(CLI::IsMember({"euclidean", "path"}));
  plan->add_option("--nearest-by", nearest_by_,
                   "How a location's viewpoint is chosen: euclidean or path")
      ->capture_default_str()
      ->check(CLI::IsMember({"euclidean", "path"}));
  plan->add_option("--radius", radius_, "Robot radius, m (default 0.25)");
  plan->add_option("--band", band_, "Viewpoint distance band min,max in m (default 0.35,0.9)")
      ->delimiter(',')
      ->expected(2);
  plan->add_option("--speed", speed_, "Speed for time estimates, m/s (default 0.3)");
  plan->add_option("--weight", weight_, "Weight of prob for the weighted cost (default 0.6)");
  plan->add_option("--seed", seed_, "Viewpoint sampling seed (default 1)");
  plan->add_option("--png", output_, "Also draw the plan to this PNG file");
  Bind(*plan, &Seekctl::Plan);
}

void Seekctl::AddPriorCommands(CLI::App& app) {
  CLI::App* prior = app.add_subcommand("prior", "Object priors per location");
  prior->require_subcommand(1);
  CLI::App* prior_set = prior->add_subcommand("set", "Set (or with 'none', clear) one prior");
  prior_set->add_option("location", location_, "Location id")->required();
  prior_set->add_option("object", object_, "Object name or id")->required();
  prior_set->add_option("category", category_, "guaranteed, likely, unlikely, impossible or none")
      ->required()
      ->check(CLI::IsMember({"guaranteed", "likely", "unlikely", "impossible", "none"}));
  Bind(*prior_set, &Seekctl::SetPrior);
  CLI::App* prior_list = prior->add_subcommand("list", "List priors, by location and/or object");
  prior_list->add_option("--location", location_, "Location id");
  prior_list->add_option("--object", object_, "Object name or id");
  Bind(*prior_list, &Seekctl::ListPriors);
}

int Seekctl::ImportMap() {
  v1::ImportMapRequest request;
  request.set_name(name_);
  if (!ReadFile(file_, request.mutable_yaml())) return 2;
  std::string image = image_;
  if (image.empty()) {
    try {
      image = YAML::Load(request.yaml())["image"].as<std::string>("");
    } catch (const YAML::Exception&) {
    }
    if (image.empty()) {
      std::cerr << "seekctl: the YAML names no image; pass --image\n";
      return 2;
    }
    if (fs::path(image).is_relative()) image = (fs::path(file_).parent_path() / image).string();
  }
  if (!ReadFile(image, request.mutable_image_data())) return 2;
  v1::Map response;
  auto status = v1::MapService::NewStub(Channel())->ImportMap(Context().get(), request, &response);
  if (!status.ok()) return Fail(status, server_);
  PrintMaps({response});
  return 0;
}

int Seekctl::ListMaps() {
  auto stub = v1::MapService::NewStub(Channel());
  std::vector<v1::Map> all;
  v1::ListMapsRequest request;
  do {
    v1::ListMapsResponse response;
    auto status = stub->ListMaps(Context().get(), request, &response);
    if (!status.ok()) return Fail(status, server_);
    all.insert(all.end(), response.maps().begin(), response.maps().end());
    request.set_page_token(response.next_page_token());
  } while (!request.page_token().empty());
  PrintMaps(all);
  return 0;
}

int Seekctl::ShowMap() {
  v1::GetMapRequest request;
  request.set_map(map_);
  v1::Map m;
  auto status = v1::MapService::NewStub(Channel())->GetMap(Context().get(), request, &m);
  if (!status.ok()) return Fail(status, server_);
  std::cout << "map " << m.id() << " '" << m.name() << "': " << m.width() << " x " << m.height()
            << " cells at " << m.resolution() << " m (" << Fixed(m.width() * m.resolution(), 2)
            << " x " << Fixed(m.height() * m.resolution(), 2) << " m), origin (" << m.origin().x()
            << ", " << m.origin().y() << ", " << m.origin().yaw() << "), mode " << m.mode()
            << "\n  cells: " << m.free_cells() << " free, " << m.occupied_cells() << " occupied, "
            << m.unknown_cells() << " unknown\n\n";
  std::vector<v1::Location> all;
  status = ListAllLocations(m.id(), &all);
  if (!status.ok()) return Fail(status, server_);
  std::cout << all.size() << " location(s):\n";
  PrintLocations(all);
  return 0;
}

int Seekctl::DeleteMap() {
  v1::DeleteMapRequest request;
  request.set_map(map_);
  request.set_force(force_);
  v1::DeleteMapResponse response;
  auto status = v1::MapService::NewStub(Channel())->DeleteMap(Context().get(), request, &response);
  if (!status.ok()) return Fail(status, server_);
  std::cout << "deleted map '" << map_ << "' and " << response.deleted_locations()
            << " location(s)\n";
  return 0;
}

int Seekctl::ImportLocations() {
  v1::ImportLocationsRequest request;
  request.set_map(map_);
  request.set_replace_existing(replace_);
  if (!ReadFile(file_, request.mutable_geojson())) return 2;
  v1::ImportLocationsResponse response;
  auto status =
      v1::LocationService::NewStub(Channel())->ImportLocations(Context().get(), request, &response);
  if (!status.ok()) return Fail(status, server_);
  PrintLocations({response.locations().begin(), response.locations().end()});
  if (response.created_objects_size() > 0) {
    std::cout << "created objects:";
    for (const auto& o : response.created_objects()) std::cout << " " << o;
    std::cout << "\n";
  }
  return 0;
}

int Seekctl::ExportLocations() {
  v1::ExportLocationsRequest request;
  request.set_map(map_);
  v1::ExportLocationsResponse response;
  auto status =
      v1::LocationService::NewStub(Channel())->ExportLocations(Context().get(), request, &response);
  if (!status.ok()) return Fail(status, server_);
  if (output_.empty()) {
    std::cout << response.geojson();
  } else {
    std::ofstream out(output_, std::ios::binary);
    out << response.geojson();
    if (!out) {
      std::cerr << "seekctl: cannot write '" << output_ << "'\n";
      return 2;
    }
  }
  return 0;
}

int Seekctl::ListLocations() {
  std::vector<v1::Location> all;
  if (auto status = ListAllLocations(map_, &all); !status.ok()) return Fail(status, server_);
  PrintLocations(all);
  return 0;
}

int Seekctl::ShowLocation() {
  v1::GetLocationRequest request;
  request.set_id(id_);
  v1::Location l;
  auto status = v1::LocationService::NewStub(Channel())->GetLocation(Context().get(), request, &l);
  if (!status.ok()) return Fail(status, server_);
  PrintLocations({l});
  std::cout << "\nvertices (m):\n";
  Table t({"#", "X", "Y"});
  for (int i = 0; i < l.polygon_size(); ++i) {
    t.AddRow({std::to_string(i), Fixed(l.polygon(i).x(), 3), Fixed(l.polygon(i).y(), 3)});
  }
  t.Print(std::cout);
  return 0;
}

int Seekctl::DeleteLocation() {
  v1::DeleteLocationRequest request;
  request.set_id(id_);
  v1::DeleteLocationResponse response;
  auto status =
      v1::LocationService::NewStub(Channel())->DeleteLocation(Context().get(), request, &response);
  if (!status.ok()) return Fail(status, server_);
  std::cout << "deleted location " << id_ << "\n";
  return 0;
}

int Seekctl::ListObjects() {
  auto stub = v1::ObjectService::NewStub(Channel());
  Table t({"ID", "NAME", "CATEGORIES"});
  v1::ListObjectsRequest request;
  do {
    v1::ListObjectsResponse response;
    auto status = stub->ListObjects(Context().get(), request, &response);
    if (!status.ok()) return Fail(status, server_);
    for (const auto& o : response.objects()) {
      t.AddRow({o.id(), o.name(), Joined(o.categories())});
    }
    request.set_page_token(response.next_page_token());
  } while (!request.page_token().empty());
  t.Print(std::cout);
  return 0;
}

int Seekctl::CreateObject() {
  v1::CreateObjectRequest request;
  request.set_name(name_);
  for (const auto& c : categories_) request.add_categories(c);
  v1::Object o;
  auto status = v1::ObjectService::NewStub(Channel())->CreateObject(Context().get(), request, &o);
  if (!status.ok()) return Fail(status, server_);
  std::cout << "created object " << o.id() << " '" << o.name() << "'"
            << (o.categories().empty() ? "" : ", found as " + Joined(o.categories())) << "\n";
  return 0;
}

int Seekctl::SetObjectCategories() {
  v1::SetObjectCategoriesRequest request;
  request.set_object(object_);
  for (const auto& c : categories_) request.add_categories(c);
  v1::Object o;
  auto status =
      v1::ObjectService::NewStub(Channel())->SetObjectCategories(Context().get(), request, &o);
  if (!status.ok()) return Fail(status, server_);
  std::cout << "object '" << o.name() << "' "
            << (o.categories().empty() ? "has no category"
                                       : "is found as " + Joined(o.categories()))
            << "\n";
  return 0;
}

int Seekctl::Plan() {
  if (start_.empty() && plan_robots_.empty()) {
    std::cerr << "seekctl: plan needs --start x,y[,yaw], or --robot\n";
    return 2;
  }
  if (start_.size() > 3 && start_.size() % 3 != 0) {
    std::cerr << "seekctl: --start takes x,y[,yaw] for one robot, or x,y,yaw once per robot\n";
    return 2;
  }
  if ((start_.size() > 3 || !plan_robots_.empty()) && !output_.empty()) {
    std::cerr << "seekctl: --png draws a plan for one robot\n";
    return 2;
  }
  const v1::PlanSearchRequest request = PlanRequest();
  v1::SearchPlan plan;
  auto status = v1::SearchService::NewStub(Channel())->PlanSearch(Context().get(), request, &plan);
  if (!status.ok()) return Fail(status, server_);
  PrintPlan(plan);
  return output_.empty() ? 0 : DrawPlanPng(request, plan);
}

v1::PlanSearchRequest Seekctl::PlanRequest() const {
  v1::PlanSearchRequest request;
  request.set_map(map_);
  for (const auto& o : objects_) request.add_targets(o);
  for (const auto& robot : plan_robots_) request.add_robots(robot);
  const bool several = start_.size() > 3 || !plan_robots_.empty();
  const size_t per = start_.size() > 3 ? 3 : start_.size();
  for (size_t i = 0; per > 0 && i + per <= start_.size(); i += per) {
    v1::Pose2D* pose = several ? request.add_starts() : request.mutable_start();
    pose->set_x(start_[i]);
    pose->set_y(start_[i + 1]);
    if (per > 2) pose->set_yaw(start_[i + 2]);
  }
  request.set_cost_function(CostFunctions().at(cost_));
  request.set_strategy(Strategies().at(strategy_));
  request.set_distance(distance_ == "path" ? v1::PATH : v1::EUCLIDEAN);
  auto* p = request.mutable_parameters();
  p->set_time_budget_s(budget_s_);
  p->set_nearest_by(nearest_by_ == "path" ? v1::PATH : v1::EUCLIDEAN);
  p->set_robot_radius_m(radius_);
  if (band_.size() == 2) {
    p->set_thresh_min_m(band_[0]);
    p->set_thresh_max_m(band_[1]);
  }
  p->set_speed_mps(speed_);
  p->set_weight(weight_);
  p->set_seed(seed_);
  return request;
}

namespace {

// A plan's steps as a table.
void PrintSteps(const google::protobuf::RepeatedPtrField<v1::PlanStep>& steps) {
  if (steps.empty()) return;
  Table t({"STEP", "LOCATION", "VIEWPOINT (m)", "DISTANCE (m)", "TIME (s)", "VALUE", "COST"});
  for (int i = 0; i < steps.size(); ++i) {
    const auto& s = steps[i];
    t.AddRow({std::to_string(i + 1), s.location_name(),
              "(" + Fixed(s.viewpoint().x(), 2) + ", " + Fixed(s.viewpoint().y(), 2) + ")",
              Fixed(s.distance_m(), 2), Fixed(s.travel_time_s(), 1), Fixed(s.location_value(), 2),
              Fixed(s.cost(), 2)});
  }
  t.Print(std::cout);
}

}  // namespace

void Seekctl::PrintPlan(const v1::SearchPlan& plan) const {
  std::string targets;
  for (const auto& t : plan.targets()) targets += (targets.empty() ? "" : ", ") + t;
  const std::string distance = Lower(v1::DistanceKind_Name(plan.distance()));
  int steps = plan.steps_size();
  for (const auto& share : plan.shares()) steps += share.steps_size();
  std::cout << "plan on " << map_ << " for " << targets << " (cost " << cost_ << ", distance "
            << distance << ")"
            << (plan.shares_size() > 1 ? " for " + std::to_string(plan.shares_size()) + " robots"
                                       : "")
            << ": " << steps << " steps, " << Fixed(plan.total_distance_m(), 2) << " m, "
            << Fixed(plan.total_time_s(), 1) << " s "
            << (plan_robots_.empty() ? "at " + Fixed(plan.parameters().speed_mps(), 2) + " m/s"
                                     : "at each robot's own pace")
            << "\n";
  PrintSteps(plan.steps());
  for (int r = 0; r < plan.shares_size(); ++r) {
    const auto& share = plan.shares(r);
    const std::string robot = static_cast<size_t>(r) < plan_robots_.size()
                                  ? plan_robots_[static_cast<size_t>(r)]
                                  : "robot " + std::to_string(r + 1);
    std::cout << robot << ": " << share.steps_size() << " steps, " << Fixed(share.total_time_s(), 1)
              << " s, expected " << Fixed(share.expected_time_s(), 1) << " s\n";
    PrintSteps(share.steps());
  }
  for (const auto& o : plan.omitted()) {
    std::cout << "omitted: " << o.location_name() << " (" << o.reason() << ")\n";
  }
  if (plan.cost_function() == v1::EXPECTED_TIME) {
    // VALUE is the probability summed over the targets, COST the expected end of that search.
    for (const auto& e : plan.expected()) {
      std::cout << "expected time to find " << e.object() << ": " << Fixed(e.expected_time_s(), 1)
                << " s (on a planned location with p " << Fixed(e.probability(), 2) << ")\n";
    }
    std::cout << "expected total: " << Fixed(plan.expected_time_s(), 1) << " s"
              << (plan.optimal() ? " (optimal)" : " (heuristic)");
    if (plan.parameters().time_budget_s() > 0) {
      std::cout << "; probability found within " << Fixed(plan.parameters().time_budget_s(), 0)
                << " s: " << Fixed(plan.within_budget(), 2);
    }
    std::cout << "\n";
  }
}

int Seekctl::DrawPlanPng(const v1::PlanSearchRequest& request, const v1::SearchPlan& plan) {
  v1::GetMapRequest get;
  get.set_map(plan.map_id());
  v1::Map m;
  grpc::Status status = v1::MapService::NewStub(Channel())->GetMap(Context().get(), get, &m);
  if (!status.ok()) return Fail(status, server_);
  v1::GetMapImageRequest get_image;
  get_image.set_map(plan.map_id());
  v1::MapImage image;
  status = v1::MapService::NewStub(Channel())->GetMapImage(Context().get(), get_image, &image);
  if (!status.ok()) return Fail(status, server_);
  std::vector<v1::Location> locations;
  status = ListAllLocations(plan.map_id(), &locations);
  if (!status.ok()) return Fail(status, server_);
  const std::string error = DrawPlan(m, image, locations, plan, request.start(), output_);
  if (!error.empty()) {
    std::cerr << "seekctl: " << error << "\n";
    return 2;
  }
  std::cout << "wrote " << output_ << "\n";
  return 0;
}

int Seekctl::SetPrior() {
  v1::SetPriorRequest request;
  request.set_location_id(location_);
  request.set_object(object_);
  const std::map<std::string, v1::PriorCategory> words = {{"guaranteed", v1::GUARANTEED},
                                                          {"likely", v1::LIKELY},
                                                          {"unlikely", v1::UNLIKELY},
                                                          {"impossible", v1::IMPOSSIBLE},
                                                          {"none", v1::PRIOR_CATEGORY_UNSPECIFIED}};
  request.set_category(words.at(category_));
  v1::Prior p;
  auto status = v1::ObjectService::NewStub(Channel())->SetPrior(Context().get(), request, &p);
  if (!status.ok()) return Fail(status, server_);
  std::cout << p.location_name() << " (" << p.location_id() << "): " << p.object() << " = "
            << CategoryWord(p.category()) << "\n";
  return 0;
}

int Seekctl::ListPriors() {
  v1::GetPriorsRequest request;
  request.set_location_id(location_);
  request.set_object(object_);
  v1::GetPriorsResponse response;
  auto status =
      v1::ObjectService::NewStub(Channel())->GetPriors(Context().get(), request, &response);
  if (!status.ok()) return Fail(status, server_);
  Table t({"MAP", "LOCATION", "NAME", "OBJECT", "CATEGORY"});
  for (const auto& p : response.priors()) {
    t.AddRow(
        {p.map_id(), p.location_id(), p.location_name(), p.object(), CategoryWord(p.category())});
  }
  t.Print(std::cout);
  return 0;
}

}  // namespace seekd::client
