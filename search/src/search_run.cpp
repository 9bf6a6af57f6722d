#include "seekd/search/search_run.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <set>
#include <vector>

#include "crew.hpp"
#include "navigator.hpp"
#include "on_the_map.hpp"
#include "recorder.hpp"
#include "run_state.hpp"
#include "seekd/core/log.hpp"
#include "seekd/maps/polygon.hpp"
#include "seekd/planner/path_oracle.hpp"
#include "seekd/search/strategies.hpp"

namespace seekd::search {
namespace {

// What the detector said; the search adds whether it counts.
EventDetection ToEvent(const hw::Detection& d) {
  EventDetection out;
  out.object = d.object;
  out.confidence = d.confidence;
  out.position = d.position;
  out.category = d.category;
  if (d.box) out.box = EventBox{d.box->x, d.box->y, d.box->width, d.box->height};
  return out;
}

}  // namespace

// The loop: the plan, a visit to each location in its order, the replans, the retries of what
// was not reached, and the outcome.
class SearchRun::Loop {
 public:
  // `crew`: the others' of a search on several robots (this one is its `member`); null for a
  // search on one.
  Loop(RunContext ctx, std::string id, StartRequest request, SearchRobot robot,
       std::stop_token stop, const std::atomic<bool>& interrupted, Crew* crew = nullptr,
       size_t member = 0);
  void Execute();

 private:
  // A location the robot has not managed to search yet.
  struct Unreached {
    std::string name;
    std::string reason;
    int attempts = 0;
    std::vector<Eigen::Vector2d> viewpoints;  // tried and failed
  };
  // After a location: go on with the plan; done (every target found, or the robot stuck: the
  // outcome follows); ended (stopped, or replanning failed: the final state is stored).
  enum class Next { kGoOn, kDone, kEnded };
  struct FoundAt {
    std::string location;             // the location's name
    std::vector<std::string> missed;  // the locations searched in full before the find
  };

  Memory Outcomes() const;
  std::vector<EventUnsearched> Unsearched() const;
  SearchEvent FinishedEvent(SearchState state, const std::string& message) const;
  void Finish(SearchState state, std::string message);
  void FinishInCrew(SearchState state, const std::string& message);
  bool Begin();
  Result<PlanOutcome> PlanFrom(const Eigen::Vector2d& start);
  void SyncWithCrew();
  void HandOver();
  void Tally(const storage::LocationRecord& location, const planner::PlanStep& step,
             const Pose2D& goal, const Status& reached, std::string ended, bool partly);
  void GiveUpTheRest();
  bool AwaitWork(bool& ended);
  void FinishWithOutcome();
  std::string UnsearchedSummary() const;
  SearchState StoppedState() const;
  void OrderEvent(EventKind kind);
  void UpdateOmitted();
  bool MakeFirstPlan();
  void TakeRobotsPace(PlanRequest& plan) const;
  void TakeTurn(const storage::LocationRecord& location, const Pose2D& goal);
  Next VisitNext();
  std::string SearchAt(const storage::LocationRecord& location, Next& next, bool& partly);
  std::string LevelsSeenWords() const;
  maps::LevelCoverage* CoverageOf(const storage::LocationRecord& location);
  std::string CountLevels(const std::string& ended, bool& partly) const;
  std::string LevelOf(const hw::Detection& d, const StrategyEvent& look) const;
  std::string LookWords(const StrategyEvent& look) const;
  void HearStrategy(const storage::LocationRecord& location, const StrategyEvent& se);
  bool AddDetections(const storage::LocationRecord& location, const StrategyEvent& se,
                     SearchEvent& e, Memory& memory);
  void KeepPhoto(const hw::Detection& d, EventDetection& out);
  std::string Outside(const storage::LocationRecord& location, const Eigen::Vector2d& p) const;
  void UpdateBelief(const storage::LocationRecord& location);
  bool Replan(std::optional<Eigen::Vector2d> fallback_start);
  bool RetryUnreached(bool& ended);

  RunContext ctx_;
  Crew* crew_;
  size_t member_;
  RunState run_;
  const std::atomic<bool>& interrupted_;
  std::stop_callback<std::function<void()>> forward_;     // the thread's stop halts the run
  std::stop_callback<std::function<void()>> stop_robot_;  // a halt stops the robot
  Recorder recorder_;
  std::map<std::string, FoundAt> found_at_;  // by target
  std::vector<std::string> searched_;        // names of the locations searched in full
  std::optional<World> world_;               // loaded at the first plan
  SearchProgress progress_;  // what the replans leave out and the belief they plan on
  PlanOutcome plan_;
  std::mt19937_64 rng_;
  // The expected-time planner's belief (progress_.belief) is updated by Bayes' rule.
  bool bayes_ = false;
  std::set<std::string> weak_;       // targets seen below min_confidence at this location
  std::set<std::string> revisited_;  // location ids searched a second time
  bool reached_ = false;             // the current location's viewpoint was reached
  // What has been seen of the current location's levels (furniture with levels, a robot whose
  // camera is known).
  std::map<std::string, maps::LevelCoverage> seen_levels_;  // by location id
  maps::LevelCoverage* coverage_ = nullptr;                 // the current location's
  std::optional<Eigen::Vector2d> last_viewpoint_;  // of the last location visited
  std::map<std::string, Unreached> unreached_;     // by location id
  // Locations the planner leaves out although a target may be there: id -> (name, why).
  std::map<std::string, std::pair<std::string, std::string>> omitted_;
  Navigator navigator_;  // last: its pose reporter is stopped before the rest goes
};

SearchRun::SearchRun(RunContext ctx, std::string id, StartRequest request, SearchRobot robot,
                     std::stop_token stop, const std::atomic<bool>& interrupted)
    : SearchRun(ctx, std::move(id), std::move(request), std::vector<SearchRobot>{std::move(robot)},
                std::move(stop), interrupted) {}

namespace {

// Member m's part of a search on several robots: its robot, and where it is placed.
StartRequest MemberRequest(const StartRequest& request, size_t m) {
  StartRequest out = request;
  out.robot = request.robots[m];
  out.team = true;
  out.has_start = !request.starts.empty();
  if (out.has_start) {
    out.plan.start = request.starts[m].xy();
    out.start_yaw = request.starts[m].yaw;
  }
  return out;
}

}  // namespace

SearchRun::SearchRun(RunContext ctx, std::string id, StartRequest request,
                     std::vector<SearchRobot> robots, std::stop_token stop,
                     const std::atomic<bool>& interrupted)
    : id_(id) {
  if (robots.size() > 1) {
    crew_ = std::make_unique<Crew>(request.robots, request.stop_when_found,
                                   request.plan.targets.size());
  }
  for (size_t m = 0; m < robots.size(); ++m) {
    loops_.push_back(std::make_unique<Loop>(ctx, id, crew_ ? MemberRequest(request, m) : request,
                                            std::move(robots[m]), stop, interrupted, crew_.get(),
                                            m));
  }
}

SearchRun::~SearchRun() = default;

// One robot runs on the caller's thread; several each on its own, the caller waiting for all.
void SearchRun::Execute() {
  if (loops_.size() == 1) return loops_[0]->Execute();
  std::vector<std::jthread> threads;
  for (auto& loop : loops_) {
    threads.emplace_back([this, &loop] {
      const log::ScopedSearch context(id_);
      loop->Execute();
    });
  }
}

SearchRun::Loop::Loop(RunContext ctx, std::string id, StartRequest request, SearchRobot robot,
                      std::stop_token stop, const std::atomic<bool>& interrupted, Crew* crew,
                      size_t member)
    : ctx_(ctx),
      crew_(crew),
      member_(member),
      run_{std::move(id), std::move(request), std::move(robot)},
      interrupted_(interrupted),
      forward_(stop, [this] { run_.halt.request_stop(); }),
      stop_robot_(run_.halt.get_token(),
                  [this] {
                    SPDLOG_INFO("search {}: stop requested; telling robot {} to stop", run_.id,
                                run_.robot.id);
                    if (Status s = run_.robot.robot->Stop(); !s.ok()) {
                      SPDLOG_ERROR("search {}: robot {} did not take the stop: {}", run_.id,
                                   run_.robot.id, s.message());
                    }
                  }),
      recorder_(run_, ctx.events),
      rng_(run_.request.plan.seed * 2654435761u + 17 + member),
      navigator_(run_, recorder_) {}

// Each location not searched, with why.
std::vector<EventUnsearched> SearchRun::Loop::Unsearched() const {
  std::vector<EventUnsearched> out;
  for (const auto& [lid, u] : unreached_) out.push_back({lid, u.name, u.reason, u.attempts});
  for (const auto& [lid, o] : omitted_) {
    out.push_back({lid, o.first, "left out of the plan: " + o.second, 0});
  }
  return out;
}

// The FINISHED event: the outcome, and each location not searched with why.
SearchEvent SearchRun::Loop::FinishedEvent(SearchState state, const std::string& message) const {
  SearchEvent finished = recorder_.Event(EventKind::kFinished);
  finished.state = state;
  finished.message = message;
  finished.recovery_s = navigator_.recovery_s();
  finished.unsearched = Unsearched();
  return finished;
}

// What the search found, or did not, of each target, for the memory of objects: nothing for a
// target that it neither found nor looked for anywhere.
Memory SearchRun::Loop::Outcomes() const {
  Memory memory;
  if (plan_.map.id.empty()) return memory;  // it never planned
  if (crew_) {
    return crew_->Outcomes(run_.id, run_.request.plan.targets, plan_.map.id, ctx_.calendar.NowS());
  }
  for (const auto& target : run_.request.plan.targets) {
    SearchOutcome o;
    o.search_id = run_.id;
    o.object = target;
    o.map_id = plan_.map.id;
    o.ended_at_s = ctx_.calendar.NowS();
    if (auto it = found_at_.find(target); it != found_at_.end()) {
      o.found_at = it->second.location;
      o.searched = it->second.missed;
    } else {
      o.searched = searched_;
    }
    if (o.found_at || !o.searched.empty()) memory.outcomes.push_back(std::move(o));
  }
  return memory;
}

void SearchRun::Loop::Finish(SearchState state, std::string message) {
  // Free the robot before announcing the end: a client that starts the next search as soon as
  // it sees FINISHED must find the robot idle. This thread does not touch it again.
  ctx_.home.ReleaseRobot(run_.robot.id);
  if (!recorder_.failure().ok()) {
    state = SearchState::kFailed;
    message = "stopped: events could not be stored (" + recorder_.failure().message() + ")";
  }
  if (crew_) return FinishInCrew(state, message);
  const StateChange change{state, {run_.found.begin(), run_.found.end()}, message, Outcomes()};
  if (recorder_.StoreFinal(FinishedEvent(state, message), change, interrupted_)) {
    SPDLOG_INFO("search {}: {} ({}), found {} of {}", run_.id, ToString(state), message,
                run_.found.size(), run_.request.plan.targets.size());
  } else {
    SPDLOG_WARN(
        "search {}: final state {} not stored before the shutdown; the next start records it "
        "as INTERRUPTED",
        run_.id, ToString(state));
  }
}

// This robot's part ends; the last robot's end is the search's, from every robot's part.
void SearchRun::Loop::FinishInCrew(SearchState state, const std::string& message) {
  const bool failed = !recorder_.failure().ok();
  const double elapsed_s = run_.robot.clock->NowS() - run_.t0;
  const auto end = crew_->Ended(member_, {state, message, Unsearched(), navigator_.recovery_s(),
                                          elapsed_s, navigator_.stuck(), failed});
  if (!end) {
    SearchEvent note = recorder_.Event(EventKind::kNote);
    note.message = "this robot is done (" + std::string(ToString(state)) + ": " + message + ")";
    recorder_.Tell(std::move(note));
    (void)recorder_.Recorded();
    return;
  }
  SearchEvent finished = recorder_.Event(EventKind::kFinished);
  finished.state = end->state;
  finished.message = end->message;
  finished.recovery_s = end->recovery_s;
  finished.elapsed_s = end->elapsed_s;
  finished.unsearched = end->unsearched;
  const std::set<std::string> found = crew_->found();
  finished.found.assign(found.begin(), found.end());
  const StateChange change{end->state, finished.found, end->message, Outcomes()};
  if (recorder_.StoreFinal(finished, change, interrupted_)) {
    SPDLOG_INFO("search {}: {} ({}), found {} of {} with {} robots", run_.id, ToString(end->state),
                end->message, found.size(), run_.request.plan.targets.size(), crew_->size());
  }
}

// SUCCEEDED when every target is found; otherwise EXHAUSTED only when every location that
// could hold a target was searched, INCOMPLETE (naming the others) when some were not.
void SearchRun::Loop::FinishWithOutcome() {
  const size_t targets = run_.request.plan.targets.size();
  if (run_.found.size() == targets) {
    Finish(SearchState::kSucceeded, "found every target");
  } else if (unreached_.empty() && omitted_.empty()) {
    Finish(SearchState::kExhausted, "searched every location; found " +
                                        std::to_string(run_.found.size()) + " of " +
                                        std::to_string(targets));
  } else {
    Finish(SearchState::kIncomplete, (navigator_.stuck().empty() ? "" : navigator_.stuck() + "; ") +
                                         "found " + std::to_string(run_.found.size()) + " of " +
                                         std::to_string(targets) + "; " + UnsearchedSummary());
  }
}

std::string SearchRun::Loop::UnsearchedSummary() const {
  std::vector<std::pair<std::string, std::string>> locations;
  for (const auto& [lid, u] : unreached_) locations.emplace_back(u.name, u.reason);
  for (const auto& [lid, o] : omitted_) locations.push_back(o);
  return NotSearchedWords(locations);
}

SearchState SearchRun::Loop::StoppedState() const {
  return interrupted_ ? SearchState::kInterrupted : SearchState::kCancelled;
}

void SearchRun::Loop::OrderEvent(EventKind kind) {
  SearchEvent e = recorder_.Event(kind);
  for (const auto& s : plan_.plan.steps) e.order.push_back(plan_.locations[s.location].spec.name);
  for (const auto& o : plan_.plan.omitted) {
    const std::string& name = plan_.locations[o.location].spec.name;
    if (!e.message.empty()) e.message += "; ";
    e.message += "left out " + name + ": " + std::string(planner::ToString(o.reason));
  }
  recorder_.Tell(std::move(e));
}

// A location no target can be at is rightly left out of the plan; one the robot cannot get to
// is not searched, and the outcome says so.
void SearchRun::Loop::UpdateOmitted() {
  omitted_.clear();
  for (const auto& o : plan_.plan.omitted) {
    const storage::LocationRecord& location = plan_.locations[o.location];
    if (o.reason != planner::OmitReason::kAllImpossible && !unreached_.count(location.id)) {
      omitted_[location.id] = {location.spec.name, std::string(planner::ToString(o.reason))};
    }
  }
}

void SearchRun::Loop::Execute() {
  run_.t0 = run_.robot.clock->NowS();
  bayes_ = run_.request.plan.cost == planner::CostFunction::kExpectedTime;
  if (crew_) crew_->Enlist(member_, run_.halt);
  if (member_ == 0) recorder_.SetState(SearchState::kPlanning, "");
  if (!MakeFirstPlan()) return;
  OrderEvent(EventKind::kPlanMade);
  if (!Begin()) return;
  while (true) {
    if (plan_.plan.steps.empty()) {
      bool ended = false;
      if (!RetryUnreached(ended) && !AwaitWork(ended)) break;
      if (ended) return;
      continue;
    }
    if (run_.halt.stop_requested()) {
      Finish(StoppedState(),
             "stopped before " + plan_.locations[plan_.plan.steps[0].location].spec.name);
      return;
    }
    const Next next = VisitNext();
    if (next == Next::kEnded) return;
    if (next == Next::kDone) break;
  }
  FinishWithOutcome();
}

// RUNNING once every robot has its first plan.
bool SearchRun::Loop::Begin() {
  if (!crew_) {
    recorder_.SetState(SearchState::kRunning, "");
    return true;
  }
  const bool gathered = crew_->Gather(run_.halt.get_token());
  if (gathered && crew_->Leads(member_)) recorder_.SetState(SearchState::kRunning, "");
  if (!gathered || !crew_->Gather(run_.halt.get_token())) {
    Finish(StoppedState(), "stopped before it began");
    return false;
  }
  return true;
}

// A plan of its own, or this robot's part of the crew's.
Result<PlanOutcome> SearchRun::Loop::PlanFrom(const Eigen::Vector2d& start) {
  if (!crew_) return PlanOn(*world_, ctx_.costmaps, run_.request.plan, start, progress_);
  auto plan = crew_->Plan(member_, *world_, ctx_.costmaps, run_.request.plan, start, progress_);
  SyncWithCrew();
  return plan;
}

// The search's counts and finds, as the crew has them.
void SearchRun::Loop::SyncWithCrew() {
  const auto [done, total] = crew_->Counts();
  run_.done = done;
  run_.total = total;
  run_.found = crew_->found();
}

// With nothing left to plan, a robot of a crew waits for the others' news (a location freed, a
// share of theirs); false when there is none to come; `ended` when it stopped meanwhile or
// replanning failed.
bool SearchRun::Loop::AwaitWork(bool& ended) {
  if (!crew_ || !navigator_.stuck().empty()) return false;
  if (!crew_->AwaitWork(member_, run_.halt.get_token())) {
    if (!run_.halt.stop_requested()) return false;
    Finish(StoppedState(), "stopped while waiting for the others");
    ended = true;
    return true;
  }
  ended = !Replan(last_viewpoint_);
  return true;
}

// The robot's own speeds and detector model, where it has them, in place of the request's.
void SearchRun::Loop::TakeRobotsPace(PlanRequest& plan) const {
  const SearchRobot& robot = run_.robot;
  plan = WithPace(plan, robot.pace.Over(plan));
  if (robot.pace.known()) {
    SPDLOG_INFO(
        "search {}: robot {} plans at its own pace: {:.2f} m/s, {:.2f} rad/s, detection {:.2f}, "
        "false alarms {:.2f}",
        run_.id, robot.id, plan.speed_mps, plan.angular_rps, plan.detector.detection,
        plan.detector.false_alarm);
  }
}

bool SearchRun::Loop::MakeFirstPlan() {
  if (run_.request.has_start) {
    hw::Placeable* placeable = run_.robot.robot->placeable();
    Status placed = placeable != nullptr
                        ? recorder_.Recorded()
                        : Status(StatusCode::kUnimplemented,
                                 "this robot cannot be placed; it starts where it is");
    if (placed.ok()) {
      placed = placeable->PlaceAt(
          {run_.request.plan.start.x(), run_.request.plan.start.y(), run_.request.start_yaw},
          run_.DeadlineFor(0));
    }
    if (!placed.ok()) {
      SPDLOG_INFO("search {}: robot {} not placed at the start ({}); planning from its pose",
                  run_.id, run_.robot.id, placed.message());
    }
  }
  navigator_.RefreshPose();
  TakeRobotsPace(run_.request.plan);
  if (crew_) {  // every robot stands before the first split
    crew_->Stand(member_, run_.pose.xy(), RobotPace::Of(run_.request.plan));
    if (!crew_->Gather(run_.halt.get_token())) {
      Finish(StoppedState(), "stopped before planning");
      return false;
    }
  }
  // The search plans from where the robot stands (where it was placed, or where it was); the
  // request, so completed, is the run's for the rest of it, and replans start from the pose.
  run_.request.plan.start = run_.pose.xy();
  run_.request.plan.strategy = run_.request.strategy;
  run_.request.plan.strategy_options = run_.request.strategy_options;
  run_.request.plan.camera = run_.robot.camera;
  run_.request.plan.now_s = ctx_.calendar.NowS();       // the memory of searches as of now
  auto world = ctx_.home.LoadWorld(run_.request.plan);  // validated at the start
  if (!world.ok()) {
    Finish(SearchState::kFailed, world.status().message());
    return false;
  }
  world_ = std::move(world).value();
  auto plan = PlanFrom(run_.request.plan.start);
  if (!plan.ok()) {
    Finish(SearchState::kFailed, plan.status().message());
    return false;
  }
  plan_ = std::move(plan).value();
  run_.costmap = plan_.costmap;
  progress_.belief = plan_.probabilities;
  if (!crew_) run_.total = static_cast<int>(plan_.plan.steps.size());
  UpdateOmitted();
  return true;
}

// On several robots, the drive to `goal` takes its turn through the narrow passages its route
// crosses: while another robot's drive holds one, it waits (and says so), then holds them until
// it ends. It waits at most two minutes of robot time on top of the call timeout.
void SearchRun::Loop::TakeTurn(const storage::LocationRecord& location, const Pose2D& goal) {
  if (!crew_ || !run_.costmap) return;
  const maps::Passages& passages =
      crew_->PassagesOf(run_.costmap, run_.request.plan.costmap.robot_radius_m);
  if (passages.count() == 0) return;
  planner::PathOracle path(*run_.costmap);
  const std::set<std::int32_t> crossed = passages.Along(path.Route(run_.pose.xy(), goal.xy()));
  if (crossed.empty()) return;
  if (const auto others = crew_->Holding(member_, crossed); !others.empty()) {
    SearchEvent note = recorder_.At(EventKind::kNote, location);
    note.message = fmt::format("{} waits for {} to clear a narrow passage on the way to {}",
                               run_.robot.id, fmt::join(others, " and "), location.spec.name);
    SPDLOG_INFO("search {}: {}", run_.id, note.message);
    recorder_.Tell(std::move(note));
  }
  const double wait_s = run_.robot.call_timeout_s + 120 * run_.robot.wall_per_robot_s;
  if (!crew_->Hold(member_, crossed, std::chrono::duration<double>(wait_s),
                   run_.halt.get_token()) &&
      !run_.halt.stop_requested()) {
    SPDLOG_WARN("search {}: robot {} goes on to {} after {:.0f} s waiting for a narrow passage",
                run_.id, run_.robot.id, location.spec.name, wait_s);
  }
}

// Goes to the plan's first location and searches it, then replans the rest.
SearchRun::Loop::Next SearchRun::Loop::VisitNext() {
  const planner::PlanStep step = plan_.plan.steps.front();
  const storage::LocationRecord location = plan_.locations[step.location];
  progress_.exclude_location_ids.insert(location.id);
  const Eigen::Vector2d centre = maps::Centroid(location.spec.polygon);
  Pose2D goal{step.viewpoint.x(), step.viewpoint.y(),
              std::atan2(centre.y() - step.viewpoint.y(), centre.x() - step.viewpoint.x())};
  TakeTurn(location, goal);
  const Status reached =
      navigator_.Navigate(location, goal, step.distance_m, plan_.candidates[step.location]);
  if (run_.halt.stop_requested()) {
    Finish(StoppedState(), "stopped on the way to " + location.spec.name);
    return Next::kEnded;
  }
  reached_ = reached.ok();
  weak_.clear();
  std::string ended;
  Next next = Next::kGoOn;
  bool partly = false;
  if (reached_) recorder_.Tell(recorder_.At(EventKind::kArrived, location));
  if (crew_) crew_->Passed(member_);  // a stop above: its end frees its passages
  if (reached_) {
    ended = SearchAt(location, next, partly);
    if (next == Next::kEnded) return next;
  }
  Tally(location, step, goal, reached, ended, partly);
  if (run_.request.stop_when_found && run_.found.size() == run_.request.plan.targets.size()) {
    return Next::kDone;
  }
  if (!navigator_.stuck().empty()) {
    GiveUpTheRest();
    return Next::kDone;
  }
  if (bayes_ && reached_ && !partly && progress_.belief.count(location.id)) UpdateBelief(location);
  last_viewpoint_ = reached_ ? goal.xy() : step.viewpoint;
  return Replan(*last_viewpoint_) ? Next::kGoOn : Next::kEnded;
}

// A location searched through is done; one reached but searched only in part keeps its count of
// attempts, so that its retries end. LOCATION_DONE says which.
void SearchRun::Loop::Tally(const storage::LocationRecord& location, const planner::PlanStep& step,
                            const Pose2D& goal, const Status& reached, std::string ended,
                            bool partly) {
  if (reached_ && !partly) {
    unreached_.erase(location.id);
    searched_.push_back(location.spec.name);
  }
  if (!reached_ || partly) {
    Unreached& u = unreached_[location.id];
    u.name = location.spec.name;
    u.reason =
        reached_ ? "searched in part: " + ended : "viewpoint not reached: " + reached.ToString();
    u.attempts += 1;
    u.viewpoints.push_back(step.viewpoint);
    if ((goal.xy() - step.viewpoint).norm() > 1e-9) u.viewpoints.push_back(goal.xy());
    if (!reached_) ended = "viewpoint not reached";
  }
  ++run_.done;
  if (crew_) {
    crew_->Done(member_, location.id, location.spec.name, reached_ && !partly);
    SyncWithCrew();
  }
  SearchEvent location_done = recorder_.At(EventKind::kLocationDone, location);
  location_done.message = ended;
  recorder_.Tell(std::move(location_done));
}

// The robot is stuck: the search ends here (a crew's robot, its part: the others take over), and
// what the plan still held is named in its outcome.
void SearchRun::Loop::GiveUpTheRest() {
  for (const auto& s : plan_.plan.steps) {
    const storage::LocationRecord& l = plan_.locations[s.location];
    if (!unreached_.count(l.id))
      unreached_[l.id] = {l.spec.name, "not tried: the robot was stuck", 0, {}};
  }
  if (crew_) HandOver();
}

// A robot of a crew that is stuck tells which of its locations the others take over.
void SearchRun::Loop::HandOver() {
  std::vector<std::string> names;
  for (const auto& s : plan_.plan.steps) names.push_back(plan_.locations[s.location].spec.name);
  SearchEvent note = recorder_.Event(EventKind::kNote);
  note.message =
      run_.robot.id + " is stuck (" + navigator_.stuck() + "); " +
      (names.empty() ? std::string("it had no location left")
                     : fmt::format("the other robots take over {}", fmt::join(names, ", ")));
  SPDLOG_WARN("search {}: {}", run_.id, note.message);
  recorder_.Tell(std::move(note));
}

std::string SearchRun::Loop::SearchAt(const storage::LocationRecord& location, Next& next,
                                      bool& partly) {
  coverage_ = CoverageOf(location);
  OnTheMap robot(*run_.robot.robot, run_.costmap->info(), [this] { return recorder_.Recorded(); });
  StrategyContext ctx{location.spec.name,
                      location.spec.polygon,
                      run_.request.plan.targets,
                      robot,
                      *run_.robot.detector,
                      *plan_.costmap,
                      rng_,
                      run_.halt.get_token(),
                      [this](double expected_s) { return run_.DeadlineFor(expected_s); },
                      [&](const StrategyEvent& se) { HearStrategy(location, se); },
                      [this] {
                        return run_.request.stop_when_found &&
                               run_.found.size() == run_.request.plan.targets.size();
                      },
                      [&](const Pose2D& goal, const Status& failure) {
                        if (!run_.request.recovery.enabled) return failure;
                        Pose2D to = goal;  // the start point: no other viewpoint stands in for it
                        return navigator_.Recover(location, to, {}, failure);
                      }};
  if (coverage_) {
    ctx.camera = &*run_.request.plan.camera;
    ctx.coverage = coverage_;
    ctx.level_order = maps::LevelsMostLikelyFirst(location.spec, run_.request.plan.targets);
  }
  const StrategyReport report =
      SearchLocation(run_.request.strategy, ctx, run_.request.strategy_options);
  navigator_.RefreshPose();
  // Only our own stop ends the search; a step a driver cancelled (it went away) just failed.
  if (run_.halt.stop_requested()) {
    Finish(StoppedState(), "stopped while searching " + location.spec.name);
    next = Next::kEnded;
    return "";
  }
  if (!report.status.ok()) {
    SPDLOG_WARN("search {}: searching {} failed: {}", run_.id, location.spec.name,
                report.status.ToString());
    partly = true;  // not searched through: retried like a location not reached
    return "step failed: " + report.status.ToString();
  }
  partly = report.partly;
  return CountLevels(report.ended_because, partly);
}

// What has been seen of the location's levels, kept across visits (what an earlier one saw still
// counts); null for a location without levels, or a robot whose camera is not known.
maps::LevelCoverage* SearchRun::Loop::CoverageOf(const storage::LocationRecord& location) {
  if (!run_.request.plan.camera || !run_.request.strategy_options.look_at_levels ||
      location.spec.levels.empty()) {
    return nullptr;
  }
  return &seen_levels_.try_emplace(location.id, maps::LevelsOf(location.spec)).first->second;
}

// A location with levels counts as searched once each level is seen enough: `ended` with each
// level's share, and `partly` when one is short.
std::string SearchRun::Loop::CountLevels(const std::string& ended, bool& partly) const {
  const bool all_found =
      run_.request.stop_when_found && run_.found.size() == run_.request.plan.targets.size();
  if (coverage_ == nullptr || partly || all_found) return ended;
  const double threshold = run_.request.strategy_options.level_seen_share;
  partly = !coverage_->Covered(threshold);
  return ended + "; " + LevelsSeenWords() +
         (partly ? fmt::format(" (a level is seen less than {:.0f} %)", 100 * threshold) : "");
}

// "levels seen: lower shelf (0.10 m) 96 %, top (0.50 m) 100 %", for the location being searched.
std::string SearchRun::Loop::LevelsSeenWords() const {
  std::string out = "levels seen:";
  const auto& levels = coverage_->levels();
  for (size_t i = 0; i < levels.size(); ++i) {
    const std::string name = maps::LevelName(i, levels.size());
    out += fmt::format("{} {} ({:.2f} m) {:.0f} %", i == 0 ? "" : ",", name, levels[i].height_m,
                       100 * coverage_->SeenShare(i));
  }
  return out;
}

void SearchRun::Loop::HearStrategy(const storage::LocationRecord& location,
                                   const StrategyEvent& se) {
  run_.pose = se.pose;
  bool newly_found = false;
  Memory memory;
  SearchEvent e;
  switch (se.kind) {
    case StrategyEvent::Kind::kLooked:
      e = recorder_.Event(se.detections.empty() ? EventKind::kLooked : EventKind::kDetection);
      newly_found = AddDetections(location, se, e, memory);
      break;
    case StrategyEvent::Kind::kPointSkipped:
      e = recorder_.Event(EventKind::kViewpointSkipped);
      break;
    default:
      e = recorder_.Event(EventKind::kNote);
      break;
  }
  e.location_id = location.id;
  e.location_name = location.spec.name;
  std::string message = se.message;
  if (se.pitch_rad) message += (message.empty() ? "" : "; ") + LookWords(se);
  if (!message.empty()) e.message = message;
  if (!newly_found) {
    recorder_.Tell(std::move(e));
    return;
  }
  // The search's found list (and the memory of the sighting) change with the event that says so,
  // and not at all when it cannot be stored.
  std::vector<std::string> newly;
  for (const auto& sighting : memory.sightings) newly.push_back(sighting.object);
  const Status stored = recorder_.Record(
      std::move(e),
      {SearchState::kRunning, {run_.found.begin(), run_.found.end()}, "", std::move(memory)},
      "a detection");
  if (!stored.ok()) {
    for (const auto& object : newly) {
      run_.found.erase(object);
      found_at_.erase(object);
      if (crew_) crew_->Lost(object);
    }
  }
}

// The look's detections into the event; true when a target is found for the first time (its
// sighting goes into `memory`).
bool SearchRun::Loop::AddDetections(const storage::LocationRecord& location,
                                    const StrategyEvent& se, SearchEvent& e, Memory& memory) {
  bool newly_found = false;
  for (const auto& d : se.detections) {
    EventDetection& out = e.detections.emplace_back(ToEvent(d));
    out.level = LevelOf(d, se);
    const std::string outside = Outside(location, d.position);
    out.accepted = d.confidence >= run_.request.min_confidence && outside.empty();
    if (!outside.empty()) {
      out.reason = outside;
      SPDLOG_INFO("search {}: {} seen but not counted: {}", run_.id, d.object, outside);
    } else if (!out.accepted) {
      out.reason = fmt::format("confidence below {:.2f}", run_.request.min_confidence);
      weak_.insert(d.object);
    }
    if (out.accepted) KeepPhoto(d, out);
    if (!out.accepted || !run_.found.insert(d.object).second) continue;
    if (crew_ && !crew_->Found(member_, d.object, location.spec.name)) continue;  // by another
    if (crew_) run_.found = crew_->found();  // what the others found too, in the search's row
    newly_found = true;
    found_at_[d.object] = {location.spec.name, searched_};
    memory.sightings.push_back({d.object, plan_.map.id, location.spec.name, d.position.x(),
                                d.position.y(), ctx_.calendar.NowS(), run_.id, d.confidence,
                                out.photo_id});
    SPDLOG_INFO("search {}: found {} {} (confidence {:.2f}{}{})", run_.id, d.object,
                maps::OnLevel(out.level, location.spec.name), d.confidence,
                d.category.empty() ? "" : ", seen as ", d.category);
  }
  e.found.assign(run_.found.begin(), run_.found.end());
  return newly_found;
}

// The level a detection lies on: the one nearest the height the detector gives, else the highest
// level the look saw at that point; "" for a location without levels or when none saw it.
std::string SearchRun::Loop::LevelOf(const hw::Detection& d, const StrategyEvent& look) const {
  if (!coverage_ || !look.pitch_rad) return "";
  const maps::LevelStack& levels = coverage_->levels();
  if (d.height_m) return maps::LevelName(maps::NearestLevel(levels, *d.height_m), levels.size());
  for (size_t i = levels.size(); i-- > 0;) {
    if (maps::Sees(*run_.request.plan.camera, look.pose, *look.pitch_rad, levels, i, d.position)) {
      return maps::LevelName(i, levels.size());
    }
  }
  return "";
}

// "camera at 34 degrees; seen so far: top 97 %, lower shelf 12 %".
std::string SearchRun::Loop::LookWords(const StrategyEvent& look) const {
  std::string out =
      fmt::format("camera at {:.0f} degrees; seen so far:", *look.pitch_rad * 180 / M_PI);
  const size_t n = look.level_shares.size();
  for (size_t i = n; i-- > 0;) {
    out += fmt::format("{} {} {:.0f} %", i + 1 == n ? "" : ",", maps::LevelName(i, n),
                       100 * look.level_shares[i]);
  }
  return out;
}

// Why a detection placed at `p` does not lie on `location` (empty when it does, within the
// placement tolerance).
std::string SearchRun::Loop::Outside(const storage::LocationRecord& location,
                                     const Eigen::Vector2d& p) const {
  const maps::Polygon& polygon = location.spec.polygon;
  if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return "placed nowhere (not a number)";
  if (polygon.size() < 3 || maps::ContainsEvenOdd(polygon, p)) return "";
  const double gap = maps::PointPolygonDistance(polygon, p);
  if (gap <= run_.request.placement_tolerance_m) return "";
  return fmt::format("placed at ({:.2f}, {:.2f}), {:.2f} m outside {}", p.x(), p.y(), gap,
                     location.spec.name);
}

// An accepted detection's photo is stored before the event that names it.
void SearchRun::Loop::KeepPhoto(const hw::Detection& d, EventDetection& out) {
  if (d.snapshot_jpeg.empty()) return;
  auto photo = ctx_.home.KeepPhoto(run_.id, d.object, d.snapshot_jpeg, ctx_.calendar.NowS());
  if (!photo.ok()) {
    SPDLOG_WARN("search {}: the photo of {} is not kept: {}", run_.id, d.object,
                photo.status().message());
    return;
  }
  out.photo_id = *photo;
  SPDLOG_INFO("search {}: photo {} of {} kept ({} bytes)", run_.id, *photo, d.object,
              d.snapshot_jpeg.size());
}

// Bayes' rule for each target not yet found: a miss lowers this location's probability, a weak
// detection raises it and allows one more search of the location.
void SearchRun::Loop::UpdateBelief(const storage::LocationRecord& location) {
  std::vector<planner::LookOutcome> outcomes;
  for (const auto& target : run_.request.plan.targets) {
    outcomes.push_back(run_.found.count(target) ? planner::LookOutcome::kFound
                       : weak_.count(target)    ? planner::LookOutcome::kWeakDetection
                                                : planner::LookOutcome::kMiss);
  }
  const bool weak =
      std::count(outcomes.begin(), outcomes.end(), planner::LookOutcome::kWeakDetection) > 0;
  const bool search_again = weak && revisited_.insert(location.id).second;
  if (crew_) {
    crew_->Looked(location.id, outcomes, run_.request.plan.detector, search_again);
  } else {
    planner::UpdateAfterLook(progress_.belief, location.id, outcomes, run_.request.plan.detector);
  }
  if (search_again) {
    progress_.exclude_location_ids.erase(location.id);
    SPDLOG_INFO("search {}: weak detection at {}; it may be searched again", run_.id,
                location.spec.name);
  }
}

// Replans the rest from where the robot is, with the same cost function.
bool SearchRun::Loop::Replan(std::optional<Eigen::Vector2d> fallback_start) {
  auto next = PlanFrom(run_.pose.xy());
  if (!next.ok() && fallback_start) {
    // The robot may stand where the costmap says it cannot (e.g. mis-localised): plan from the
    // last viewpoint instead.
    next = PlanFrom(*fallback_start);
  }
  if (!next.ok()) {
    Finish(SearchState::kFailed, "replanning failed: " + next.status().message());
    return false;
  }
  plan_ = std::move(next).value();
  run_.costmap = plan_.costmap;
  if (!crew_) run_.total = run_.done + static_cast<int>(plan_.plan.steps.size());
  UpdateOmitted();
  if (!plan_.plan.steps.empty()) OrderEvent(EventKind::kReplanned);
  return true;
}

// Once the plan is done: the locations not reached get another attempt (after a back-off, from
// another viewpoint when one exists) while they have attempts left. False when there is
// nothing to retry; `ended` when the search ended meanwhile (stopped, or replanning failed).
bool SearchRun::Loop::RetryUnreached(bool& ended) {
  if (!navigator_.stuck().empty() ||
      (run_.request.stop_when_found && run_.found.size() == run_.request.plan.targets.size())) {
    return false;
  }
  std::vector<std::string> retry;
  for (const auto& [lid, u] : unreached_) {
    if (u.attempts < run_.request.recovery.location_attempts) retry.push_back(lid);
  }
  if (retry.empty()) return false;
  SearchEvent note = recorder_.Event(EventKind::kRecovery);
  note.message = "retrying " + std::to_string(retry.size()) + " location(s) not reached, after " +
                 std::to_string(run_.request.recovery.retry_backoff_s).substr(0, 4) + " s";
  recorder_.Tell(std::move(note));
  const double wait_s = run_.request.recovery.retry_backoff_s * run_.robot.wall_per_robot_s;
  std::condition_variable_any cv;
  std::mutex m;
  std::unique_lock lock(m);
  cv.wait_for(lock, run_.halt.get_token(), std::chrono::duration<double>(wait_s),
              [] { return false; });
  if (run_.halt.stop_requested()) {
    Finish(StoppedState(), "stopped before retrying the locations not reached");
    ended = true;
    return true;
  }
  for (const auto& lid : retry) {
    progress_.exclude_location_ids.erase(lid);
    progress_.avoid_viewpoints[lid] = unreached_[lid].viewpoints;
  }
  run_.done -= static_cast<int>(retry.size());  // they count as done once searched
  ended = !Replan(last_viewpoint_);
  // A location the plan leaves out now (unreachable from here) stays unreached.
  for (const auto& lid : retry) {
    const bool planned =
        std::any_of(plan_.plan.steps.begin(), plan_.plan.steps.end(),
                    [&](const auto& s) { return plan_.locations[s.location].id == lid; });
    if (!planned) {
      unreached_[lid].attempts = run_.request.recovery.location_attempts;
      progress_.exclude_location_ids.insert(lid);
      ++run_.done;
    }
  }
  return true;
}

}  // namespace seekd::search
