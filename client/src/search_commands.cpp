#include "search_commands.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <set>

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

void PrintSearches(const std::vector<v1::Search>& searches) {
  Table t({"ID", "STATE", "ROBOT", "MAP", "TARGETS", "FOUND", "STRATEGY", "COST"});
  for (const auto& s : searches) {
    t.AddRow({s.id(), v1::SearchState_Name(s.state()), s.robot_id(), s.map_id(), Join(s.targets()),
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

std::string EventLine(const v1::SearchEvent& e) {
  std::string line = "#" + std::to_string(e.sequence()) + " " + Fixed(e.elapsed_s(), 1) + " s " +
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

// Follows a search's events: a live progress line on a terminal, one line per event otherwise;
// then a summary. Returns 0 when the search succeeded or was exhausted.
int Watch(v1::SearchService::Stub& stub, const std::string& id, std::int64_t after, bool verbose,
          const std::string& server) {
  grpc::ClientContext ctx;
  v1::WatchSearchRequest request;
  request.set_id(id);
  request.set_after_sequence(after);
  auto reader = stub.WatchSearch(&ctx, request);
  const bool tty = isatty(STDOUT_FILENO) && !verbose;
  v1::SearchEvent e, last;
  std::set<std::string> announced;
  bool got_any = false;
  while (reader->Read(&e)) {
    got_any = true;
    last = e;
    if (tty) {
      const int width = 24;
      const int total = std::max(1, e.locations_total());
      const int filled = width * e.locations_done() / total;
      std::string where =
          e.location_name().empty()
              ? ""
              : " " + Lower(v1::SearchEvent::Kind_Name(e.kind())) + " " + e.location_name();
      std::cout << "\r\033[K[" << std::string(filled, '#') << std::string(width - filled, '.')
                << "] " << e.locations_done() << "/" << e.locations_total() << " locations  "
                << Fixed(e.elapsed_s(), 1) << " s  found: " << Join(e.found()) << where
                << std::flush;
      if (e.kind() == v1::SearchEvent::DETECTION) {
        for (const auto& d : e.detections()) {
          if (d.accepted() && announced.insert(d.object()).second) {
            std::cout << "\r\033[K  found " << d.object() << " " << FoundWhere(d, e.location_name())
                      << " after " << Fixed(e.elapsed_s(), 1) << " s\n";
          }
        }
      }
    } else {
      std::cout << EventLine(e) << "\n";
    }
  }
  const grpc::Status status = reader->Finish();
  if (tty) std::cout << "\n";
  if (!status.ok()) return Fail(status, server);
  return PrintSummary(stub, id, got_any ? &last : nullptr, server);
}

struct SearchArgs {
  std::string map = "arena", robot = "sim-1", strategy = "step-by-step", cost = "normal",
              distance = "euclidean", id, state;
  std::vector<std::string> objects;
  std::vector<double> start;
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
    start->add_option("--robot", args_.robot, "Robot id")->capture_default_str();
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
    start->add_option("--start", args_.start, "Start pose x,y[,yaw] (default: the robot's pose)")
        ->delimiter(',')
        ->expected(2, 3);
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
    request.set_robot(args_.robot);
    request.set_strategy(Strategies().at(args_.strategy));
    request.set_cost_function(CostFunctions().at(args_.cost));
    request.set_distance(args_.distance == "path" ? v1::PATH : v1::EUCLIDEAN);
    if (args_.start.size() >= 2) {
      request.mutable_start()->set_x(args_.start[0]);
      request.mutable_start()->set_y(args_.start[1]);
      if (args_.start.size() > 2) request.mutable_start()->set_yaw(args_.start[2]);
    }
    request.set_stop_when_found(args_.stop_when_found);
    return request;
  }

  int Start() {
    auto stub = v1::SearchService::NewStub(channel_());
    v1::Search s;
    if (auto status = stub->StartSearch(Context().get(), StartRequest(), &s); !status.ok())
      return Fail(status, server_);
    std::cout << "started " << s.id() << " on " << s.robot_id() << ": " << Join(s.targets())
              << "\n";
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
