#include "crew.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace seekd::search {

std::string NotSearchedWords(const std::vector<std::pair<std::string, std::string>>& locations) {
  const size_t n = locations.size();
  std::string out = std::to_string(n) + (n == 1 ? " location" : " locations") + " not searched: ";
  for (size_t i = 0; i < n; ++i) {
    out += (i == 0 ? "" : ", ") + locations[i].first + " (" + locations[i].second + ")";
  }
  return out;
}

Crew::Crew(std::vector<std::string> robots, bool stop_when_found, size_t targets)
    : robots_(std::move(robots)),
      stop_when_found_(stop_when_found),
      targets_(targets),
      members_(robots_.size()) {}

void Crew::Enlist(size_t m, std::stop_source halt) {
  std::scoped_lock lock(mutex_);
  members_[m].halt = std::move(halt);
}

void Crew::News() {
  ++news_;
  changed_.notify_all();
}

bool Crew::Leads(size_t m) const {
  std::scoped_lock lock(mutex_);
  for (size_t k = 0; k < m; ++k) {
    if (members_[k].in) return false;
  }
  return true;
}

bool Crew::Gather(std::stop_token stop) {
  std::unique_lock lock(mutex_);
  const std::uint64_t generation = gathered_;
  ++gathering_;
  const auto in = [&] {
    return static_cast<size_t>(
        std::count_if(members_.begin(), members_.end(), [](const Member& k) { return k.in; }));
  };
  changed_.wait(lock, stop, [&] { return gathered_ != generation || gathering_ >= in(); });
  if (gathered_ == generation && gathering_ >= in()) {
    gathering_ = 0;
    ++gathered_;
    changed_.notify_all();
  }
  if (gathered_ == generation) --gathering_;  // stopped while waiting
  return gathered_ != generation;
}

void Crew::Stand(size_t m, const Eigen::Vector2d& at, const RobotPace& pace) {
  std::scoped_lock lock(mutex_);
  members_[m].at = at;
  members_[m].pace = pace;
}

// What member m may plan: its own exclusions, what anyone has searched, the others' locations
// and shares, and no viewpoint within 0.5 m of the one another robot is going to.
SearchProgress Crew::ProgressFor(size_t m, const World& world,
                                 const std::set<std::string>& others_share) const {
  SearchProgress p;
  p.exclude_location_ids = members_[m].own.exclude_location_ids;
  p.avoid_viewpoints = members_[m].own.avoid_viewpoints;
  p.belief = belief_;
  p.exclude_location_ids.insert(searched_ids_.begin(), searched_ids_.end());
  p.exclude_location_ids.insert(others_share.begin(), others_share.end());
  for (size_t k = 0; k < members_.size(); ++k) {
    if (k == m || members_[k].claimed.empty()) continue;
    p.exclude_location_ids.insert(members_[k].claimed);
    for (const auto& location : world.locations)
      p.avoid_viewpoints[location.id].push_back(*members_[k].viewpoint);
  }
  return p;
}

// The locations the split gives the other members still searching, m planning from `start`.
std::set<std::string> Crew::OthersShare(size_t m, World& world, CostmapCache& cache,
                                        const PlanRequest& request, const Eigen::Vector2d& start) {
  std::vector<TeamMember> team;
  std::vector<size_t> who;
  for (size_t k = 0; k < members_.size(); ++k) {
    if (!members_[k].in || (k != m && !members_[k].at)) continue;
    team.push_back({k == m ? start : *members_[k].at, ProgressFor(k, world, {}), members_[k].pace});
    who.push_back(k);
  }
  std::set<std::string> others;
  if (team.size() < 2) return others;
  const auto shares =
      SplitBetween(world, cache, request, team, has_belief_ ? belief_ : planner::BeliefTable{});
  for (size_t i = 0; i < who.size(); ++i) {
    if (who[i] == m) continue;
    others.insert(shares[i].begin(), shares[i].end());
    // An idle member given work hears of it.
    if (members_[who[i]].idle && !shares[i].empty()) News();
  }
  return others;
}

Result<PlanOutcome> Crew::Plan(size_t m, World& world, CostmapCache& cache,
                               const PlanRequest& request, const Eigen::Vector2d& start,
                               SearchProgress& own) {
  std::scoped_lock lock(mutex_);
  Member& me = members_[m];
  me.own.exclude_location_ids = own.exclude_location_ids;
  me.own.avoid_viewpoints = own.avoid_viewpoints;
  me.at = start;
  me.claimed.clear();
  me.viewpoint.reset();
  me.seen = news_;
  const bool split = request.cost == planner::CostFunction::kExpectedTime;
  const std::set<std::string> others =
      split ? OthersShare(m, world, cache, request, start) : std::set<std::string>{};
  auto plan = PlanOn(world, cache, request, start, ProgressFor(m, world, others));
  if (!plan.ok()) return plan;
  if (split && !has_belief_) {
    belief_ = plan->probabilities;
    has_belief_ = true;
  }
  own.belief = belief_;
  me.planned.clear();
  for (const auto& s : plan->plan.steps) me.planned.insert(plan->locations[s.location].id);
  if (!plan->plan.steps.empty()) {
    const planner::PlanStep& first = plan->plan.steps.front();
    me.claimed = plan->locations[first.location].id;
    me.viewpoint = first.viewpoint;
    me.at = first.viewpoint;
  }
  return plan;
}

void Crew::Done(size_t m, const std::string& location_id, const std::string& name, bool searched) {
  std::scoped_lock lock(mutex_);
  if (searched && searched_ids_.insert(location_id).second) searched_.push_back(name);
  members_[m].claimed.clear();
  members_[m].viewpoint.reset();
  for (auto& k : members_) k.planned.erase(location_id);
  News();
}

void Crew::Looked(const std::string& location_id, const std::vector<planner::LookOutcome>& outcomes,
                  const planner::DetectorModel& model, bool search_again) {
  std::scoped_lock lock(mutex_);
  if (!belief_.count(location_id)) return;
  planner::UpdateAfterLook(belief_, location_id, outcomes, model);
  if (search_again) searched_ids_.erase(location_id);
  News();
}

bool Crew::Found(size_t m, const std::string& object, const std::string& location) {
  std::vector<std::stop_source> halt;
  {
    std::scoped_lock lock(mutex_);
    if (!found_.try_emplace(object, FoundAt{location, searched_}).second) return false;
    if (stop_when_found_ && found_.size() == targets_ && !finished_) {
      finished_ = true;
      for (size_t k = 0; k < members_.size(); ++k) {
        if (k != m && members_[k].in) halt.push_back(members_[k].halt);
      }
      News();
    }
  }
  if (!halt.empty()) {
    SPDLOG_INFO("every target found by {}; stopping the other robots", robots_[m]);
  }
  for (auto& h : halt) h.request_stop();
  return true;
}

void Crew::Lost(const std::string& object) {
  std::scoped_lock lock(mutex_);
  found_.erase(object);
}

std::set<std::string> Crew::found() const {
  std::scoped_lock lock(mutex_);
  std::set<std::string> out;
  for (const auto& [object, at] : found_) out.insert(object);
  return out;
}

bool Crew::Finished() const {
  std::scoped_lock lock(mutex_);
  return finished_;
}

Memory Crew::Outcomes(const std::string& search_id, const std::vector<std::string>& targets,
                      const std::string& map_id, double now_s) const {
  std::scoped_lock lock(mutex_);
  Memory memory;
  for (const auto& target : targets) {
    SearchOutcome o{search_id, target, map_id, now_s, std::nullopt, searched_};
    if (auto it = found_.find(target); it != found_.end()) {
      o.found_at = it->second.location;
      o.searched = it->second.missed;
    }
    if (o.found_at || !o.searched.empty()) memory.outcomes.push_back(std::move(o));
  }
  return memory;
}

std::pair<int, int> Crew::Counts() const {
  std::scoped_lock lock(mutex_);
  std::set<std::string> planned;
  for (const auto& k : members_) {
    if (k.in) planned.insert(k.planned.begin(), k.planned.end());
  }
  for (const auto& id : searched_ids_) planned.erase(id);
  const int done = static_cast<int>(searched_ids_.size());
  return {done, done + static_cast<int>(planned.size())};
}

// By the crew's belief, no target still sought can be at the location: the others rightly leave
// it out, and so does the search's outcome.
bool Crew::RuledOut(const std::string& location_id) const {
  const auto it = belief_.find(location_id);
  if (it == belief_.end()) return false;
  return std::all_of(it->second.begin(), it->second.end(), [](double p) { return p <= 0; });
}

bool Crew::AllIdle() const {
  return std::all_of(members_.begin(), members_.end(),
                     [&](const Member& k) { return !k.in || (k.idle && k.seen == news_); });
}

bool Crew::AwaitWork(size_t m, std::stop_token stop) {
  std::unique_lock lock(mutex_);
  Member& me = members_[m];
  me.idle = true;
  changed_.notify_all();
  changed_.wait(lock, stop, [&] { return me.seen != news_ || AllIdle() || finished_; });
  me.idle = false;
  return !stop.stop_requested() && !finished_ && me.seen != news_;
}

const maps::Passages& Crew::PassagesOf(std::shared_ptr<const maps::Costmap> costmap,
                                       double robot_radius_m) {
  std::call_once(passages_found_, [&] {
    passages_costmap_ = std::move(costmap);
    passages_ = std::make_unique<maps::Passages>(*passages_costmap_, robot_radius_m);
    SPDLOG_INFO("{} narrow passages on the map, where the robots take turns", passages_->count());
  });
  return *passages_;
}

// The members other than m whose drives hold one of `passages`.
std::vector<size_t> Crew::HoldersOf(size_t m, const std::set<std::int32_t>& passages) const {
  std::vector<size_t> out;
  for (size_t k = 0; k < members_.size(); ++k) {
    const auto& held = members_[k].passages;
    if (k != m && std::any_of(held.begin(), held.end(),
                              [&](std::int32_t p) { return passages.count(p) > 0; })) {
      out.push_back(k);
    }
  }
  return out;
}

std::vector<std::string> Crew::Holding(size_t m, const std::set<std::int32_t>& passages) const {
  std::scoped_lock lock(mutex_);
  std::vector<std::string> out;
  for (size_t k : HoldersOf(m, passages)) out.push_back(robots_[k]);
  return out;
}

bool Crew::Hold(size_t m, const std::set<std::int32_t>& passages,
                std::chrono::duration<double> wait, std::stop_token stop) {
  std::unique_lock lock(mutex_);
  const bool turn =
      changed_.wait_for(lock, stop, wait, [&] { return HoldersOf(m, passages).empty(); });
  members_[m].passages = passages;
  return turn;
}

void Crew::Passed(size_t m) {
  std::scoped_lock lock(mutex_);
  if (members_[m].passages.empty()) return;
  members_[m].passages.clear();
  changed_.notify_all();
}

std::optional<CrewEnd> Crew::Ended(size_t m, MemberEnd end) {
  std::scoped_lock lock(mutex_);
  Member& me = members_[m];
  me.passages.clear();
  SPDLOG_INFO("robot {} is done: {} ({})", robots_[m], ToString(end.state), end.message);
  me.in = false;
  me.end = std::move(end);
  me.claimed.clear();
  me.viewpoint.reset();
  me.planned.clear();
  News();
  if (std::any_of(members_.begin(), members_.end(), [](const Member& k) { return k.in; })) {
    return std::nullopt;
  }
  return End();
}

// The search's outcome from its robots' ends: every target found; else stopped; else what no
// robot searched, each with the reason of the robot that last tried it.
CrewEnd Crew::End() const {
  CrewEnd out;
  std::vector<std::string> stopped, failed, stuck;
  std::map<std::string, EventUnsearched> unsearched;
  for (size_t k = 0; k < members_.size(); ++k) {
    const MemberEnd& e = *members_[k].end;
    out.recovery_s += e.recovery_s;
    out.elapsed_s = std::max(out.elapsed_s, e.elapsed_s);
    const std::string words = robots_[k] + ": " + e.message;
    if (e.storage_failed)
      return {SearchState::kFailed, e.message, {}, out.recovery_s, out.elapsed_s};
    if (e.state == SearchState::kCancelled || e.state == SearchState::kInterrupted) {
      out.state = e.state;
      stopped.push_back(words);
    }
    if (e.state == SearchState::kFailed) failed.push_back(words);
    if (!e.stuck.empty()) stuck.push_back(robots_[k] + " " + e.stuck);
    for (const auto& u : e.unsearched) {
      if (searched_ids_.count(u.location_id) || RuledOut(u.location_id)) continue;
      EventUnsearched& kept = unsearched[u.location_id];
      kept = {u.location_id, u.location_name, robots_[k] + ": " + u.reason,
              kept.attempts + u.attempts};
    }
  }
  const std::string found =
      "found " + std::to_string(found_.size()) + " of " + std::to_string(targets_);
  if (found_.size() == targets_) {
    out.state = SearchState::kSucceeded;
    out.message = "found every target";
    return out;
  }
  if (!stopped.empty()) {
    out.message = fmt::format("{}", fmt::join(stopped, "; "));
    return out;
  }
  for (const auto& [id, u] : unsearched) out.unsearched.push_back(u);
  if (failed.size() == members_.size()) {
    out.state = SearchState::kFailed;
    out.message = fmt::format("{}", fmt::join(failed, "; "));
    return out;
  }
  if (out.unsearched.empty()) {
    out.state = SearchState::kExhausted;
    out.message = "searched every location; " + found;
    return out;
  }
  std::vector<std::pair<std::string, std::string>> words;
  for (const auto& u : out.unsearched) words.emplace_back(u.location_name, u.reason);
  out.state = SearchState::kIncomplete;
  out.message = (stuck.empty() ? "" : fmt::format("{}; ", fmt::join(stuck, "; "))) + found + "; " +
                NotSearchedWords(words);
  return out;
}

}  // namespace seekd::search
