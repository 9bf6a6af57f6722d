#include "search_commands.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "choices.hpp"
#include "errors.hpp"
#include "seekd/v1/robots.grpc.pb.h"
#include "seekd/v1/search.grpc.pb.h"
#include "table.hpp"

namespace seekd::client {
namespace {

// "STEP_BY_STEP" -> "step-by-step", as the command line spells it.
std::string Word(std::string s) {
  s = Lower(std::move(s));
  std::replace(s.begin(), s.end(), '_', '-');
  return s;
}

std::string Join(const google::protobuf::RepeatedPtrField<std::string>& items) {
  const std::string out = Joined(items);
  return out.empty() ? "-" : out;
}

// "sim-1", or "sim-1,sim-2" for a search on several robots.
std::string RobotsOf(const v1::Search& s) {
  return s.robots_size() > 1 ? Joined(s.robots()) : s.robot_id();
}

void PrintSearches(const std::vector<v1::Search>& searches) {
  Table t({"ID", "STATE", "ROBOT", "MAP", "TARGETS", "FOUND", "STRATEGY", "COST"});
  for (const auto& s : searches) {
    t.AddRow({s.id(), v1::SearchState_Name(s.state()), RobotsOf(s), s.map_id(), Join(s.targets()),
              Join(s.found()), Word(v1::Strategy_Name(s.strategy())),
              Lower(v1::CostFunction_Name(s.cost_function()))});
  }
  t.Print(std::cout);
}

// Where a detection was: "at TV cabinet", or on one of its levels, "on the lower shelf of TV
// cabinet", "on top of bookcase".
std::string FoundWhere(const v1::Detection& d, const std::string& location) {
  if (d.level().empty()) return "at " + location;
  if (d.level() == "top") return "on top of " + location;
  return "on the " + d.level() + " of " + location;
}

// One event; `team`: the search runs on several robots, and the line names the robot's.
std::string EventLine(const v1::SearchEvent& e, bool team = false) {
  std::string line = "#" + std::to_string(e.sequence()) + " " + Fixed(e.elapsed_s(), 1) + " s " +
                     (team && !e.robot().empty() ? e.robot() + " " : "") +
                     Lower(v1::SearchEvent::Kind_Name(e.kind()));
  if (!e.location_name().empty()) line += " " + e.location_name();
  if (e.kind() == v1::SearchEvent::POSE) {
    line += " at (" + Fixed(e.robot_pose().x(), 2) + ", " + Fixed(e.robot_pose().y(), 2) + ")";
  }
  for (const auto& d : e.detections()) {
    line += " [" + d.object() + (d.category().empty() ? "" : " (" + d.category() + ")") + " " +
            Fixed(d.confidence(), 2) + (d.accepted() ? "" : " rejected") +
            (d.level().empty() ? "" : " " + FoundWhere(d, e.location_name())) + "]";
  }
  if (e.order_size() > 0) line += " order: " + Join(e.order());
  if (e.kind() == v1::SearchEvent::STATE_CHANGED || e.kind() == v1::SearchEvent::FINISHED) {
    line += " " + v1::SearchState_Name(e.state());
  }
  if (!e.message().empty()) line += " (" + e.message() + ")";
  return line;
}

// The line that ends a watch, from the stored search; from the FINISHED event alone when the
// server cannot be asked any more (it has just shut down). 0 for SUCCEEDED or EXHAUSTED, else 4.
int PrintSummary(v1::SearchService::Stub& stub, const std::string& id, const v1::SearchEvent* last,
                 const std::string& server) {
  v1::GetSearchRequest get;
  get.set_id(id);
  v1::Search search;
  grpc::ClientContext get_ctx;
  get_ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  const grpc::Status got = stub.GetSearch(&get_ctx, get, &search);
  const bool finished = last != nullptr && last->kind() == v1::SearchEvent::FINISHED;
  if (!got.ok() && !finished) return Fail(got, server);
  const v1::SearchState state = got.ok() ? search.state() : last->state();
  const auto& found = got.ok() ? search.found() : last->found();
  std::cout << "search " << id << " " << v1::SearchState_Name(state) << ": found " << found.size();
  if (got.ok()) std::cout << " of " << search.targets_size();
  std::cout << " (" << Join(found) << ") in " << Fixed(last ? last->elapsed_s() : 0, 1)
            << " s of robot time, " << (last ? last->locations_done() : 0)
            << " location(s) searched";
  if (finished && last->recovery_s() > 0)
    std::cout << " (" << Fixed(last->recovery_s(), 1) << " s of it in recoveries)";
  const std::string& message = got.ok() ? search.message() : last->message();
  if (!message.empty()) std::cout << "; " << message;
  std::cout << "\n";
  return state == v1::SUCCEEDED || state == v1::EXHAUSTED ? 0 : 4;
}

// The live view on a terminal: a progress bar, and under it a line per robot of a search on
// several; the finds are printed above it as they come.
class LiveView {
 public:
  explicit LiveView(std::vector<std::string> robots) {
    for (const auto& r : robots) robots_.push_back({r, "waiting"});
  }

  void Show(const v1::SearchEvent& e) {
    const std::string doing = e.kind() == v1::SearchEvent::POSE
                                  ? "navigating"
                                  : Lower(v1::SearchEvent::Kind_Name(e.kind()));
    const std::string where = e.location_name().empty() ? "" : doing + " " + e.location_name();
    std::vector<std::string> finds;
    if (e.kind() == v1::SearchEvent::DETECTION) {
      for (const auto& d : e.detections()) {
        if (d.accepted() && announced_.insert(d.object()).second) {
          finds.push_back("  found " + d.object() + " " + FoundWhere(d, e.location_name()) +
                          (e.robot().empty() || robots_.empty() ? "" : " by " + e.robot()) +
                          " after " + Fixed(e.elapsed_s(), 1) + " s");
        }
      }
    }
    for (auto& [robot, doing] : robots_) {
      if (robot != e.robot()) continue;
      if (!where.empty()) doing = where;
      if (e.kind() == v1::SearchEvent::NOTE) doing = e.message();
    }
    const int width = 24;
    const int total = std::max(1, e.locations_total());
    const int filled = width * e.locations_done() / total;
    std::string bar = "[" + std::string(filled, '#') + std::string(width - filled, '.') + "] " +
                      std::to_string(e.locations_done()) + "/" +
                      std::to_string(e.locations_total()) + " locations  " +
                      Fixed(e.elapsed_s(), 1) + " s  found: " + Join(e.found());
    if (robots_.empty() && !where.empty()) bar += " " + where;
    Draw(finds, bar);
  }

  void End() const { std::cout << "\n"; }

 private:
  // Clears what was drawn (the bar, and the robots' lines under it), prints the finds, redraws.
  void Draw(const std::vector<std::string>& finds, const std::string& bar) {
    std::cout << "\r\033[K";
    for (size_t i = 0; i < robots_.size() && drawn_; ++i) std::cout << "\033[1A\r\033[K";
    for (const auto& f : finds) std::cout << f << "\n";
    std::cout << bar;
    for (const auto& [robot, doing] : robots_) std::cout << "\n  " << robot << ": " << doing;
    std::cout << std::flush;
    drawn_ = true;
  }

  std::vector<std::pair<std::string, std::string>> robots_;  // (robot, what it is doing)
  std::set<std::string> announced_;
  bool drawn_ = false;
};

// The robots of a search on several (none for a search on one, or when it cannot be asked).
std::vector<std::string> TeamOf(v1::SearchService::Stub& stub, const std::string& id) {
  v1::GetSearchRequest get;
  get.set_id(id);
  v1::Search search;
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  if (!stub.GetSearch(&ctx, get, &search).ok() || search.robots_size() < 2) return {};
  return {search.robots().begin(), search.robots().end()};
}

// Follows a search's events: a live progress line on a terminal (and a line per robot of a
// search on several), one line per event otherwise; then a summary. Returns 0 when the search
// succeeded or was exhausted.
int Watch(v1::SearchService::Stub& stub, const std::string& id, std::int64_t after, bool verbose,
          const std::string& server) {
  const std::vector<std::string> team = TeamOf(stub, id);
  grpc::ClientContext ctx;
  v1::WatchSearchRequest request;
  request.set_id(id);
  request.set_after_sequence(after);
  auto reader = stub.WatchSearch(&ctx, request);
  const bool tty = isatty(STDOUT_FILENO) && !verbose;
  LiveView live(team);
  v1::SearchEvent e, last;
  bool got_any = false;
  while (reader->Read(&e)) {
    got_any = true;
    last = e;
    if (tty) {
      live.Show(e);
    } else {
      std::cout << EventLine(e, !team.empty()) << "\n";
    }
  }
  const grpc::Status status = reader->Finish();
  if (tty) live.End();
  if (!status.ok()) return Fail(status, server);
  return PrintSummary(stub, id, got_any ? &last : nullptr, server);
}

struct SearchArgs {
  std::string map = "arena", strategy = "step-by-step", cost = "normal", distance = "euclidean", id,
              state;
  std::vector<std::string> objects, robots = {"sim-1"};
  std::vector<double> start;  // x, y[, yaw]; for several robots x, y, yaw each
  bool stop_when_found = false, watch = false, verbose = false;
  std::int64_t after = 0;
};

// The search and robot commands: their flags, and one method per command, bound to its
// subcommand; the parsed flags live here until the chosen command runs.
class SearchCommands : public std::enable_shared_from_this<SearchCommands> {
 public:
  SearchCommands(std::function<std::shared_ptr<grpc::Channel>()> channel, const std::string& server,
                 const double& timeout_s, std::function<int()>& command)
      : channel_(std::move(channel)), server_(server), timeout_s_(timeout_s), command_(command) {}

  void Add(CLI::App& app) {
    CLI::App* search = app.add_subcommand("search", "Searches: start, watch, list, show, cancel");
    search->require_subcommand(1);
    AddStart(*search);
    AddWatch(*search);
    CLI::App* list = search->add_subcommand("list", "List searches, newest first");
    list->add_option("--state", args_.state, "Only this state, e.g. RUNNING");
    Bind(*list, &SearchCommands::List);
    CLI::App* show = search->add_subcommand("show", "Show a search and its events");
    show->add_option("id", args_.id, "Search id")->required();
    Bind(*show, &SearchCommands::Show);
    CLI::App* cancel = search->add_subcommand("cancel", "Cancel a running search");
    cancel->add_option("id", args_.id, "Search id")->required();
    Bind(*cancel, &SearchCommands::Cancel);
    CLI::App* robot = app.add_subcommand("robot", "Robots declared in the server's configuration");
    robot->require_subcommand(1);
    Bind(*robot->add_subcommand("list", "List robots with their state and pose"),
         &SearchCommands::ListRobots);
  }

 private:
  void Bind(CLI::App& subcommand, int (SearchCommands::*run)()) {
    subcommand.callback([self = shared_from_this(), run] {
      self->command_ = [self, run] { return (self.get()->*run)(); };
    });
  }

  void AddStart(CLI::App& search) {
    CLI::App* start = search.add_subcommand("start", "Start a search on a robot");
    start->add_option("--map", args_.map, "Map id or name")->capture_default_str();
    start->add_option("--objects", args_.objects, "Target objects, comma-separated")
        ->required()
        ->delimiter(',');
    start
        ->add_option("--robot", args_.robots, "Robot id; several, comma-separated, search together")
        ->delimiter(',')
        ->capture_default_str();
    start
        ->add_option("--strategy", args_.strategy, "step-by-step, precomputed-points or visit-only")
        ->capture_default_str()
        ->check(CLI::IsMember(Words(Strategies())));
    start->add_option("--cost", args_.cost, kCostHelp)
        ->capture_default_str()
        ->check(CLI::IsMember(Words(CostFunctions())));
    start->add_option("--distance", args_.distance, "euclidean or path")
        ->capture_default_str()
        ->check(CLI::IsMember({"euclidean", "path"}));
    start
        ->add_option("--start", args_.start,
                     "Start pose x,y[,yaw] (default: the robot's pose); for several robots "
                     "x,y,yaw once per robot, in --robot's order")
        ->delimiter(',')
        ->expected(2, 3 * 8);
    start->add_flag("--stop-when-found", args_.stop_when_found, "End once every target is found");
    start->add_flag("--watch", args_.watch, "Follow the search live until it ends");
    start->add_flag("-v,--verbose", args_.verbose, "With --watch: one line per event");
    Bind(*start, &SearchCommands::Start);
  }

  void AddWatch(CLI::App& search) {
    CLI::App* watch =
        search.add_subcommand("watch", "Follow a search live (or replay a finished one)");
    watch->add_option("id", args_.id, "Search id")->required();
    watch->add_option("--after", args_.after, "Only events after this sequence number");
    watch->add_flag("-v,--verbose", args_.verbose, "One line per event");
    Bind(*watch, &SearchCommands::WatchOne);
  }

  std::unique_ptr<grpc::ClientContext> Context() const { return CallContext(timeout_s_); }

  v1::StartSearchRequest StartRequest() const {
    v1::StartSearchRequest request;
    request.set_map(args_.map);
    for (const auto& o : args_.objects) request.add_targets(o);
    if (args_.robots.size() == 1) request.set_robot(args_.robots[0]);
    if (args_.robots.size() > 1)
      *request.mutable_robots() = {args_.robots.begin(), args_.robots.end()};
    request.set_strategy(Strategies().at(args_.strategy));
    request.set_cost_function(CostFunctions().at(args_.cost));
    request.set_distance(args_.distance == "path" ? v1::PATH : v1::EUCLIDEAN);
    const size_t per = args_.robots.size() > 1 ? 3 : args_.start.size();
    for (size_t i = 0; per >= 2 && i + per <= args_.start.size(); i += per) {
      v1::Pose2D* pose = args_.robots.size() > 1 ? request.add_starts() : request.mutable_start();
      pose->set_x(args_.start[i]);
      pose->set_y(args_.start[i + 1]);
      if (per > 2) pose->set_yaw(args_.start[i + 2]);
    }
    request.set_stop_when_found(args_.stop_when_found);
    return request;
  }

  int Start() {
    const size_t robots = args_.robots.size();
    if (robots > 1 && !args_.start.empty() && args_.start.size() != 3 * robots) {
      std::cerr << "seekctl: with " << robots << " robots, --start takes x,y,yaw once per robot\n";
      return 2;
    }
    if (robots == 1 && args_.start.size() > 3) {
      std::cerr << "seekctl: --start takes x,y[,yaw] for one robot\n";
      return 2;
    }
    auto stub = v1::SearchService::NewStub(channel_());
    v1::Search s;
    if (auto status = stub->StartSearch(Context().get(), StartRequest(), &s); !status.ok())
      return Fail(status, server_);
    std::cout << "started " << s.id() << " on " << RobotsOf(s) << ": " << Join(s.targets()) << "\n";
    if (!args_.watch) return 0;
    return Watch(*stub, s.id(), 0, args_.verbose, server_);
  }

  int WatchOne() {
    auto stub = v1::SearchService::NewStub(channel_());
    return Watch(*stub, args_.id, args_.after, args_.verbose, server_);
  }

  int List() {
    v1::ListSearchesRequest request;
    if (!args_.state.empty()) {
      v1::SearchState state;
      std::string upper = args_.state;
      for (auto& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      if (!v1::SearchState_Parse(upper, &state)) {
        std::cerr << "seekctl: unknown state '" << args_.state << "'\n";
        return 2;
      }
      request.set_state(state);
    }
    auto stub = v1::SearchService::NewStub(channel_());
    std::vector<v1::Search> all;
    do {
      v1::ListSearchesResponse response;
      if (auto s = stub->ListSearches(Context().get(), request, &response); !s.ok())
        return Fail(s, server_);
      all.insert(all.end(), response.searches().begin(), response.searches().end());
      request.set_page_token(response.next_page_token());
    } while (!request.page_token().empty());
    PrintSearches(all);
    return 0;
  }

  int Show() {
    auto stub = v1::SearchService::NewStub(channel_());
    v1::GetSearchRequest get;
    get.set_id(args_.id);
    v1::Search s;
    if (auto status = stub->GetSearch(Context().get(), get, &s); !status.ok())
      return Fail(status, server_);
    PrintSearches({s});
    if (!s.message().empty()) std::cout << s.message() << "\n";
    std::cout << "\n";
    return Watch(*stub, s.id(), 0, true, server_);
  }

  int Cancel() {
    v1::CancelSearchRequest request;
    request.set_id(args_.id);
    v1::Search s;
    auto stub = v1::SearchService::NewStub(channel_());
    if (auto status = stub->CancelSearch(Context().get(), request, &s); !status.ok())
      return Fail(status, server_);
    std::cout << "cancel requested for " << s.id() << " (" << v1::SearchState_Name(s.state())
              << ")\n";
    return 0;
  }

  int ListRobots() {
    v1::ListRobotsResponse response;
    auto stub = v1::RobotService::NewStub(channel_());
    if (auto s = stub->ListRobots(Context().get(), {}, &response); !s.ok()) return Fail(s, server_);
    Table t({"ID", "ADAPTER", "STATE", "SEARCH", "POSE (m, m, rad)"});
    for (const auto& r : response.robots()) {
      t.AddRow({r.id(), r.adapter(), v1::RobotState_Name(r.state()),
                r.current_search().empty() ? "-" : r.current_search(),
                r.has_pose() ? "(" + Fixed(r.pose().x(), 2) + ", " + Fixed(r.pose().y(), 2) + ", " +
                                   Fixed(r.pose().yaw(), 2) + ")"
                             : "-"});
    }
    t.Print(std::cout);
    for (const auto& r : response.robots()) {
      if (!r.message().empty()) std::cout << r.id() << ": " << r.message() << "\n";
    }
    return 0;
  }

  SearchArgs args_;
  std::function<std::shared_ptr<grpc::Channel>()> channel_;
  const std::string& server_;
  const double& timeout_s_;
  std::function<int()>& command_;
};

}  // namespace

void RegisterSearchCommands(CLI::App& app, std::function<std::shared_ptr<grpc::Channel>()> channel,
                            const std::string& server, const double& timeout_s,
                            std::function<int()>& command) {
  std::make_shared<SearchCommands>(std::move(channel), server, timeout_s, command)->Add(app);
}

}  // namespace seekd::client
