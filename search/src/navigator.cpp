#include "navigator.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <functional>

#include "on_the_map.hpp"
#include "seekd/maps/polygon.hpp"

namespace seekd::search {
namespace {

std::string Coordinates(const Pose2D& p) {
  return "(" + std::to_string(p.x).substr(0, 5) + ", " + std::to_string(p.y).substr(0, 5) + ")";
}

}  // namespace

// A pose off the map (a driver that is not localised on this map, or garbage) is not
// believed: the last good one stays, and the search says so once.
void Navigator::RefreshPose() {
  auto p = run_.robot.robot->GetPose(run_.DeadlineFor(0));
  if (!p.ok()) return;
  if (run_.costmap) {
    if (Status on = CheckOnTheMap(*p, run_.costmap->info()); !on.ok()) {
      if (!off_map_reported_) {
        off_map_reported_ = true;
        SearchEvent e = recorder_.Event(EventKind::kNote);
        e.message = on.message();
        recorder_.Tell(std::move(e));
        SPDLOG_WARN("search {}: robot {}: {}", run_.id, run_.robot.id, on.message());
      }
      return;
    }
  }
  run_.pose = *p;
}

// Navigates to the viewpoint; when that fails, tries the recoveries before giving up on it.
Status Navigator::Navigate(const storage::LocationRecord& location, Pose2D& goal, double distance_m,
                           const std::vector<Eigen::Vector2d>& alternatives) {
  SearchEvent nav = recorder_.At(EventKind::kNavigating, location);
  nav.message = "to " + Coordinates(goal);
  recorder_.Tell(std::move(nav));
  Status reached = DriveTo(location, goal, run_.DeadlineFor(distance_m / 0.05));
  RefreshPose();
  // UNAVAILABLE: the driver is not there; CANCELLED without a stop of ours: it went away (or
  // restarted) during the motion.
  if ((reached.code() == StatusCode::kUnavailable || reached.code() == StatusCode::kCancelled) &&
      !run_.halt.stop_requested()) {
    reached = AwaitDriver(location, goal, reached);
  }
  if (!reached.ok() && reached.code() != StatusCode::kUnavailable && !run_.halt.stop_requested() &&
      run_.request.recovery.enabled) {
    reached = Recover(location, goal, alternatives, reached);
  }
  if (reached.ok()) {
    failed_in_a_row_ = 0;
    return reached;
  }
  if (run_.halt.stop_requested()) return reached;
  SearchEvent skipped = recorder_.At(EventKind::kViewpointSkipped, location);
  skipped.message = reached.ToString();
  recorder_.Tell(std::move(skipped));
  SPDLOG_WARN("search {}: viewpoint of {} skipped: {}", run_.id, location.spec.name,
              reached.ToString());
  if (++failed_in_a_row_ >= run_.request.recovery.stuck_after) {
    stuck_ = "the robot is stuck: " + std::to_string(failed_in_a_row_) +
             " navigations failed in a row, the last: " + reached.ToString();
    SPDLOG_WARN("search {}: {}", run_.id, stuck_);
  }
  return reached;
}

// A robot whose driver went away cannot recover by moving: wait for the driver to come back
// (at most reconnect_wait_s) and try the goal again once.
Status Navigator::AwaitDriver(const storage::LocationRecord& location, const Pose2D& goal,
                              const Status& failure) {
  if (!run_.robot.await_driver) return failure;
  SearchEvent e = recorder_.At(EventKind::kRecovery, location);
  e.message = "waiting up to " + std::to_string(std::lround(run_.robot.reconnect_wait_s)) +
              " s for the robot's driver after: " + failure.ToString();
  recorder_.Tell(std::move(e));
  SPDLOG_WARN("search {}: robot {} lost its driver; waiting for it: {}", run_.id, run_.robot.id,
              failure.message());
  if (Status back = run_.robot.await_driver(run_.halt.get_token()); !back.ok()) return failure;
  SPDLOG_INFO("search {}: robot {}'s driver is back", run_.id, run_.robot.id);
  Status reached = DriveTo(location, goal, NavigationDeadline(goal));
  RefreshPose();
  return reached;
}

// The recoveries of a navigation stack (move_base, Nav2), cheapest first, each announced: wait
// for localisation, turn in place, back up, and then another of the location's viewpoints;
// after each the goal is tried again. `goal` becomes the viewpoint that was reached.
Status Navigator::Recover(const storage::LocationRecord& location, Pose2D& goal,
                          const std::vector<Eigen::Vector2d>& alternatives, const Status& failure) {
  struct Recovery {
    const char* name;
    std::function<Status()> act;
  };
  OnTheMap robot(*run_.robot.robot, run_.costmap->info(), [this] { return recorder_.Recorded(); });
  std::vector<Recovery> recoveries = {
      {"re-localising", [&] { return run_.robot.robot->GetPose(run_.DeadlineFor(0)).status(); }},
      {"turning in place", [&] { return robot.Rotate(2 * M_PI, run_.DeadlineFor(10)); }},
      {"backing up", [&] { return robot.DriveStraight(-0.3, run_.DeadlineFor(2)); }},
  };
  const std::optional<Pose2D> other = OtherViewpoint(location, goal, alternatives);
  if (other) {
    recoveries.push_back({"trying another viewpoint", [&] {
                            goal = *other;
                            return Status::Ok();
                          }});
  }
  Status last = failure;
  for (const Recovery& r : recoveries) {
    if (run_.halt.stop_requested()) break;
    SearchEvent e = recorder_.At(EventKind::kRecovery, location);
    e.message = std::string(r.name) + " after: " + last.ToString();
    recorder_.Tell(std::move(e));
    SPDLOG_INFO("search {}: recovery for {}: {} ({})", run_.id, location.spec.name, r.name,
                last.ToString());
    const double t = run_.robot.clock->NowS();
    const Status acted = r.act();
    recovery_s_ += run_.robot.clock->NowS() - t;
    if (acted.code() == StatusCode::kCancelled) return acted;
    RefreshPose();
    if (run_.halt.stop_requested()) break;
    const double t_nav = run_.robot.clock->NowS();
    last = DriveTo(location, goal, NavigationDeadline(goal));
    RefreshPose();
    if (last.ok()) break;
    recovery_s_ += run_.robot.clock->NowS() - t_nav;  // a navigation that failed again is lost time
  }
  return last;
}

// The pose is reported while the robot drives (when the robot's pose_update_s says so).
Status Navigator::DriveTo(const storage::LocationRecord& location, const Pose2D& goal,
                          hw::Deadline deadline) {
  SEEKD_RETURN_IF_ERROR(recorder_.Recorded());
  if (run_.robot.pose_update_s <= 0) {
    return run_.robot.robot->NavigateTo(goal, deadline, run_.halt.get_token());
  }
  reporter_.Report(&location);
  Status status = run_.robot.robot->NavigateTo(goal, deadline, run_.halt.get_token());
  reporter_.Report(nullptr);
  return status;
}

hw::Deadline Navigator::NavigationDeadline(const Pose2D& goal) const {
  // Three times the straight line (paths in homes are rarely longer) at 0.05 m/s.
  return run_.DeadlineFor(3 * (goal.xy() - run_.pose.xy()).norm() / 0.05);
}

// The candidate viewpoint of the location nearest the robot that is not within 0.5 m of
// `goal`, facing the location; nullopt when there is none.
std::optional<Pose2D> Navigator::OtherViewpoint(
    const storage::LocationRecord& location, const Pose2D& goal,
    const std::vector<Eigen::Vector2d>& alternatives) const {
  const Eigen::Vector2d* best = nullptr;
  for (const auto& c : alternatives) {
    if ((c - goal.xy()).norm() < 0.5) continue;
    if (!best || (c - run_.pose.xy()).norm() < (*best - run_.pose.xy()).norm()) best = &c;
  }
  if (!best) return std::nullopt;
  const Eigen::Vector2d centre = maps::Centroid(location.spec.polygon);
  return Pose2D{best->x(), best->y(), std::atan2(centre.y() - best->y(), centre.x() - best->x())};
}

}  // namespace seekd::search
