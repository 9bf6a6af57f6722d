#pragma once
// The robots of one search on several, and what they share: the belief, the locations searched
// (by anyone), the location each is at, the targets found, and who is still searching. Each
// robot runs its own loop on its own thread and asks the crew for its plan; the last to end
// stores the search's end.

#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stop_token>
#include <string>
#include <vector>

#include "seekd/core/search_event.hpp"
#include "seekd/maps/passages.hpp"
#include "seekd/search/planning.hpp"

namespace seekd::search {

// How one robot's part of the search ended, and what it did not search.
struct MemberEnd {
  SearchState state = SearchState::kExhausted;
  std::string message;
  std::vector<EventUnsearched> unsearched;
  double recovery_s = 0;
  double elapsed_s = 0;         // its robot time since the search started
  std::string stuck;            // why the robot counts as stuck; empty when it does not
  bool storage_failed = false;  // its events could not be stored
};

// "2 locations not searched: sofa (why), desk (why)", of (name, why) pairs.
std::string NotSearchedWords(const std::vector<std::pair<std::string, std::string>>& locations);

// The search's end, once every robot's part has ended.
struct CrewEnd {
  SearchState state = SearchState::kExhausted;
  std::string message;
  std::vector<EventUnsearched> unsearched;
  double recovery_s = 0;  // summed over the robots
  double elapsed_s = 0;   // the longest robot time
};

class Crew {
 public:
  Crew(std::vector<std::string> robots, bool stop_when_found, size_t targets);

  size_t size() const { return robots_.size(); }
  const std::string& robot(size_t m) const { return robots_[m]; }
  // The member's halt, so that the crew can stop it once every target is found.
  void Enlist(size_t m, std::stop_source halt);

  // Waits until every member still in the search has called it (or `stop`); false when stopped.
  bool Gather(std::stop_token stop);
  // The member speaks for the search (its state changes): the first still in it.
  bool Leads(size_t m) const;
  // Where the member stands before its first plan, and its pace for the split.
  void Stand(size_t m, const Eigen::Vector2d& at, const RobotPace& pace);

  // Member m's plan from `start`: what anyone has searched, the locations the others are at or
  // have in their share, and viewpoints within 0.5 m of the others' are left out; the belief
  // is the crew's. The plan's first location is m's from then on.
  [[nodiscard]] Result<PlanOutcome> Plan(size_t m, World& world, CostmapCache& cache,
                                         const PlanRequest& request, const Eigen::Vector2d& start,
                                         SearchProgress& own);
  // The member's location is done: searched through or not. Frees it for the others.
  void Done(size_t m, const std::string& location_id, const std::string& name, bool searched);
  // Bayes' rule on the crew's belief; a weak detection frees the location for another search.
  void Looked(const std::string& location_id, const std::vector<planner::LookOutcome>& outcomes,
              const planner::DetectorModel& model, bool search_again);
  // The target is found at `location` (true the first time); with stop_when_found and every
  // target found, every member is halted.
  bool Found(size_t m, const std::string& object, const std::string& location);
  void Lost(const std::string& object);  // a find whose event could not be stored
  std::set<std::string> found() const;
  bool Finished() const;  // every target found, and the search stops when they are
  // What the search remembers of each target: where it was found and what was searched before,
  // or everything searched.
  Memory Outcomes(const std::string& search_id, const std::vector<std::string>& targets,
                  const std::string& map_id, double now_s) const;
  // Locations searched, and in all (searched + planned by the members still searching).
  std::pair<int, int> Counts() const;

  // The narrow passages of the search's costmap (found at the first call), where two robots
  // cannot pass each other: the robots take turns through them.
  const maps::Passages& PassagesOf(std::shared_ptr<const maps::Costmap> costmap,
                                   double robot_radius_m);
  // The other members whose drives hold one of `passages`.
  std::vector<std::string> Holding(size_t m, const std::set<std::int32_t>& passages) const;
  // Waits while another member's drive holds one of `passages` (at most `wait`, or until
  // `stop`), then holds them for m's drive until Passed(m). False when it stopped waiting
  // without its turn (the wait ran out, or it was stopped); it holds them all the same.
  bool Hold(size_t m, const std::set<std::int32_t>& passages, std::chrono::duration<double> wait,
            std::stop_token stop);
  void Passed(size_t m);  // m's drive has ended

  // With nothing left to plan: waits until another member's news may give m work (true), or
  // every member is out of work or stopped (false).
  bool AwaitWork(size_t m, std::stop_token stop);
  // Member m has ended; the search's end when it is the last.
  std::optional<CrewEnd> Ended(size_t m, MemberEnd end);

 private:
  struct Member {
    bool in = true;                     // still searching
    bool idle = false;                  // waiting in AwaitWork
    std::uint64_t seen = 0;             // the news it has planned on
    std::optional<Eigen::Vector2d> at;  // where it will be free next
    RobotPace pace;
    std::string claimed;                // the location it is at (or on its way to)
    std::optional<Eigen::Vector2d> viewpoint;
    SearchProgress own;             // its own exclusions and failed viewpoints
    std::set<std::string> planned;  // the locations of its last plan not yet done
    std::set<std::int32_t> passages;  // the narrow passages its drive holds
    std::optional<MemberEnd> end;
    std::stop_source halt;
  };
  struct FoundAt {
    std::string location;
    std::vector<std::string> missed;
  };
  SearchProgress ProgressFor(size_t m, const World& world,
                             const std::set<std::string>& others_share) const;
  std::set<std::string> OthersShare(size_t m, World& world, CostmapCache& cache,
                                    const PlanRequest& request, const Eigen::Vector2d& start);
  bool AllIdle() const;
  std::vector<size_t> HoldersOf(size_t m, const std::set<std::int32_t>& passages) const;
  bool RuledOut(const std::string& location_id) const;
  CrewEnd End() const;
  void News();  // holding mutex_

  std::vector<std::string> robots_;
  bool stop_when_found_;
  size_t targets_;
  mutable std::mutex mutex_;
  std::condition_variable_any changed_;
  std::vector<Member> members_;
  std::uint64_t news_ = 0;
  std::uint64_t gathered_ = 0;  // generation of Gather
  size_t gathering_ = 0;
  planner::BeliefTable belief_;
  bool has_belief_ = false;
  std::set<std::string> searched_ids_;
  std::vector<std::string> searched_;  // names, in order
  std::map<std::string, FoundAt> found_;
  bool finished_ = false;
  std::once_flag passages_found_;
  std::shared_ptr<const maps::Costmap> passages_costmap_;  // what passages_ refers to
  std::unique_ptr<maps::Passages> passages_;
};

}  // namespace seekd::search
