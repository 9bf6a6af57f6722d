#include "seekd/search/strategies.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace seekd::search {
namespace {

double Wrap(double a) { return std::remainder(a, 2 * M_PI); }

bool Fatal(const Status& s) {
  return s.code() == StatusCode::kCancelled || s.code() == StatusCode::kDeadlineExceeded ||
         s.code() == StatusCode::kUnavailable || s.code() == StatusCode::kInternal;
}

// Runs one motion unless a stop was requested, and reports CANCELLED when one came during it:
// no motion starts after a cancel (the robot was told to stop; the motion may have been cut
// short).
Status Move(const StrategyContext& ctx, const std::function<Status()>& motion) {
  if (ctx.stop.stop_requested()) return Status(StatusCode::kCancelled, "search cancelled");
  Status s = motion();
  if (ctx.stop.stop_requested()) return Status(StatusCode::kCancelled, "search cancelled");
  return s;
}

// Turns to face the polygon's centroid.
Status FaceCentre(StrategyContext& ctx, const Eigen::Vector2d& centre) {
  SEEKD_ASSIGN_OR_RETURN(auto pose, ctx.robot.GetPose(ctx.deadline(0)));
  const Eigen::Vector2d to = centre - pose.xy();
  const double turn = Wrap(std::atan2(to.y(), to.x()) - pose.yaw);
  return ctx.robot.Rotate(turn, ctx.deadline(std::abs(turn) / 0.3));
}

// What the costmap's walls (and other furniture) leave in view of the location.
maps::ClearSight ClearOf(const StrategyContext& ctx) {
  return [&ctx](const Eigen::Vector2d& eye, const Eigen::Vector2d& p) {
    return maps::NothingBetween(ctx.costmap, ctx.polygon, eye, p);
  };
}

// One look at furniture with levels, the camera tilted to `pitch_rad` (a fixed camera is not
// told): what it saw is added to the coverage and told with each level's share so far. A head
// that did not tilt still looks, but where it points is not known, so nothing is counted seen.
Status LookAtPitch(StrategyContext& ctx, const Pose2D& pose, double pitch_rad,
                   const StrategyOptions& options, StrategyReport& report, std::string note) {
  const maps::CameraModel& camera = *ctx.camera;
  Status tilt;
  if (camera.pitch_max_rad - camera.pitch_min_rad > 1e-9) {
    tilt = Move(ctx, [&] { return ctx.robot.TiltCamera(pitch_rad, ctx.deadline(2)); });
    if (Fatal(tilt)) return tilt;
    if (!tilt.ok())
      note += (note.empty() ? "" : "; ") + ("the head did not tilt: " + tilt.message());
  }
  SEEKD_ASSIGN_OR_RETURN(auto seen, ctx.detector.Detect(ctx.targets, options.detect_timeout_s,
                                                        ctx.deadline(options.detect_timeout_s)));
  ++report.looks;
  if (tilt.ok()) ctx.coverage->Look(camera, pose, pitch_rad, ClearOf(ctx));
  StrategyEvent e{StrategyEvent::Kind::kLooked, pose, std::move(seen), std::move(note)};
  e.pitch_rad = pitch_rad;
  for (size_t i = 0; i < ctx.coverage->levels().size(); ++i) {
    e.level_shares.push_back(ctx.coverage->SeenShare(i));
  }
  ctx.emit(e);
  return Status::Ok();
}

// From where the robot stands, a look at each level of which it would see at least 1 % more (in
// ctx.level_order, else the highest first), at the pitch that sees most of what is left of it;
// the others are left for another stop.
Status LookAtEachLevel(StrategyContext& ctx, const StrategyOptions& options, StrategyReport& report,
                       std::string note) {
  SEEKD_ASSIGN_OR_RETURN(auto pose, ctx.robot.GetPose(ctx.deadline(0)));
  std::vector<size_t> order = ctx.level_order;
  if (order.empty()) {
    for (size_t i = ctx.coverage->levels().size(); i-- > 0;) order.push_back(i);
  }
  bool looked = false;
  for (const size_t i : order) {
    const maps::Look look = ctx.coverage->BestNewLook(*ctx.camera, pose, i, 0.05, ClearOf(ctx));
    if (look.share < 0.01) continue;
    SEEKD_RETURN_IF_ERROR(LookAtPitch(ctx, pose, look.pitch_rad, options, report, note));
    looked = true;
    if (ctx.done()) return Status::Ok();
  }
  if (!looked) {
    ctx.emit({StrategyEvent::Kind::kNote, pose, {}, "no level left to see from here"});
  }
  return Status::Ok();
}

// Backs away from furniture with a level under another when the approach left the camera nearer
// than StandOffToSeeUnder: close up, the level above hides all but the front of the one under it.
// The front is the nearest point of the levels along the heading.
Status StandBackForLowerLevels(StrategyContext& ctx, const StrategyOptions& options) {
  SEEKD_ASSIGN_OR_RETURN(auto pose, ctx.robot.GetPose(ctx.deadline(0)));
  const Eigen::Vector2d heading(std::cos(pose.yaw), std::sin(pose.yaw));
  const maps::LevelStack& levels = ctx.coverage->levels();
  const double needed = maps::StandOffToSeeUnder(*ctx.camera, levels, heading);
  double front = std::numeric_limits<double>::infinity();
  for (const auto& level : levels) {
    for (const auto& v : level.polygon) front = std::min(front, (v - pose.xy()).dot(heading));
  }
  const double back = needed - front;
  if (needed <= 0 || back < 0.05) return Status::Ok();
  return Move(ctx, [&] {
    return ctx.robot.ApproachSurface(options.approach_distance_m + back, ctx.deadline(10));
  });
}

// True when every level of furniture with levels has been seen all over (99 %): the strategy may
// end there. Short of it, it goes on as on flat furniture: what it sees beyond the threshold that
// makes the location searched is still looked at.
bool LevelsSeen(const StrategyContext& ctx) {
  return ctx.coverage != nullptr && ctx.coverage->Covered(0.99);
}

// Faces the centre, approaches the surface and looks: the paper's "search point".
Status LookFromHere(StrategyContext& ctx, const Eigen::Vector2d& centre,
                    const StrategyOptions& options, StrategyReport& report) {
  if (ctx.stop.stop_requested()) return Status(StatusCode::kCancelled, "search cancelled");
  SEEKD_RETURN_IF_ERROR(Move(ctx, [&] { return FaceCentre(ctx, centre); }));
  const Status approach = Move(ctx, [&] {
    return ctx.robot.ApproachSurface(options.approach_distance_m, ctx.deadline(10));
  });
  if (Fatal(approach)) return approach;
  std::string note = approach.ok() ? "" : "no surface to approach: " + approach.message();
  if (ctx.coverage != nullptr && ctx.camera != nullptr) {
    if (approach.ok()) {
      const Status back = StandBackForLowerLevels(ctx, options);
      if (Fatal(back)) return back;
      if (!back.ok()) note = "could not stand back for the lower levels: " + back.message();
    }
    return LookAtEachLevel(ctx, options, report, std::move(note));
  }
  SEEKD_ASSIGN_OR_RETURN(auto seen, ctx.detector.Detect(ctx.targets, options.detect_timeout_s,
                                                        ctx.deadline(options.detect_timeout_s)));
  ++report.looks;
  SEEKD_ASSIGN_OR_RETURN(auto pose, ctx.robot.GetPose(ctx.deadline(0)));
  ctx.emit({StrategyEvent::Kind::kLooked, pose, seen, std::move(note)});
  return Status::Ok();
}

// One of step-by-step's drives, unless the costmap or the obstruction sensor says the way is
// blocked. Returns what blocked it ("" when the robot drove), or the failure that ends the
// strategy.
Result<std::string> DriveStep(StrategyContext& ctx, const StrategyOptions& options) {
  SEEKD_ASSIGN_OR_RETURN(auto pose, ctx.robot.GetPose(ctx.deadline(0)));
  if (CostmapBlocksDrive(ctx.costmap, pose, options.step_m)) {
    return std::string("the costmap shows an obstacle ahead");
  }
  SEEKD_ASSIGN_OR_RETURN(auto blocked, ctx.robot.ObstructionAhead(options.step_m, ctx.deadline(0)));
  if (blocked) return std::string("obstruction ahead");
  const Status drive = Move(ctx, [&] {
    return ctx.robot.DriveStraight(options.step_m, ctx.deadline(options.step_m / 0.1));
  });
  if (Fatal(drive)) return drive;
  return std::string(drive.code() == StatusCode::kAborted ? "obstruction ahead" : "");
}

// One turn by the strategy's angle (direction -1: right, +1: left), then one step ahead: why
// the step stopped short ("" when it did not).
Result<std::string> TurnAndStep(StrategyContext& ctx, const StrategyOptions& options,
                                double direction) {
  const Status turn = Move(ctx, [&] {
    return ctx.robot.Rotate(direction * options.turn_rad, ctx.deadline(options.turn_rad / 0.3));
  });
  if (!turn.ok()) return turn;
  return DriveStep(ctx, options);
}

std::string LapDone(const StrategyOptions& options, int stops) {
  return "lap done: within " + std::to_string(options.lap_radius_m).substr(0, 4) +
         " m of the start after " + std::to_string(stops) + " stops";
}

// The paper's "go back to the start position"; when that fails, the executor's recoveries
// are tried, and a robot that still cannot get back ends the location searched only in part.
bool ReturnToStart(StrategyContext& ctx, const Pose2D& start, StrategyReport& report) {
  Status back = ctx.robot.NavigateTo(start, ctx.deadline(60), ctx.stop);
  if (!back.ok() && !Fatal(back) && !ctx.stop.stop_requested()) back = ctx.recover(start, back);
  if (back.ok()) return true;
  if (Fatal(back) || ctx.stop.stop_requested()) {
    report.status =
        ctx.stop.stop_requested() ? Status(StatusCode::kCancelled, "search cancelled") : back;
    report.ended_because = "stopped: " + report.status.message();
    return false;
  }
  report.partly = true;
  report.ended_because = "could not return to the start: " + back.message();
  return false;
}

}  // namespace

bool CostmapBlocksDrive(const maps::Costmap& costmap, const Pose2D& from, double distance_m) {
  const auto first = costmap.CellAt(from.xy());
  const bool start_free = first && costmap.IsFree(*first);
  const Eigen::Vector2d direction(std::cos(from.yaw), std::sin(from.yaw));
  const double step = costmap.info().resolution / 2;
  for (double s = step; s < distance_m + step; s += step) {
    const auto cell = costmap.CellAt(from.xy() + std::min(s, distance_m) * direction);
    if (!cell) return true;
    if (start_free ? !costmap.IsFree(*cell) : costmap.IsObstacle(*cell)) return true;
  }
  return false;
}

StrategyReport SearchStepByStep(StrategyContext& ctx, const StrategyOptions& options) {
  StrategyReport report;
  const Eigen::Vector2d centre = maps::Centroid(ctx.polygon);
  auto start = ctx.robot.GetPose(ctx.deadline(0));
  if (!start.ok()) {
    report.status = start.status();
    return report;
  }
  double direction = -1;  // right first
  int returns = 0;
  int stops = 0;  // since the last return to the start
  for (int total = 0; total < options.max_stops; ++total) {
    if (Status s = LookFromHere(ctx, centre, options, report); !s.ok()) {
      report.status = s;
      report.ended_because = "stopped: " + s.message();
      return report;
    }
    ++stops;
    if (ctx.done()) {
      report.ended_because = "every target found";
      return report;
    }
    if (LevelsSeen(ctx)) {
      report.ended_because = "every level seen after " + std::to_string(stops) + " stops";
      return report;
    }
    auto pose = ctx.robot.GetPose(ctx.deadline(0));
    if (!pose.ok()) {
      report.status = pose.status();
      return report;
    }
    if (stops >= options.min_stops_for_lap &&
        (pose->xy() - start->xy()).norm() <= options.lap_radius_m) {
      report.ended_because = LapDone(options, stops);
      return report;
    }
    auto obstruction = TurnAndStep(ctx, options, direction);
    if (!obstruction.ok()) {
      report.status = obstruction.status();
      return report;
    }
    if (obstruction->empty()) continue;
    auto here = ctx.robot.GetPose(ctx.deadline(0));
    ctx.emit({StrategyEvent::Kind::kObstructed, here.ok() ? *here : *start, {}, *obstruction});
    if (returns == 1) {
      report.ended_because = "sent to the start a second time";
      return report;
    }
    if (!ReturnToStart(ctx, *start, report)) return report;
    ++returns;
    direction = +1;  // go round the other way
    stops = 0;       // the position counter is reset on return
    ctx.emit(
        {StrategyEvent::Kind::kReturnedToStart, *start, {}, "back at the start, turning left now"});
  }
  report.ended_because = "stop limit reached";
  return report;
}

StrategyReport SearchPrecomputedPoints(StrategyContext& ctx, const StrategyOptions& options) {
  StrategyReport report;
  const Eigen::Vector2d centre = maps::Centroid(ctx.polygon);
  maps::ViewpointOptions band = options.points_band;
  band.candidates = options.precomputed_points;
  auto points = maps::GenerateViewpoints(ctx.polygon, ctx.costmap, -1, band, ctx.rng);
  auto angle = [&](const Eigen::Vector2d& p) {
    return std::atan2(p.y() - centre.y(), p.x() - centre.x());
  };
  std::sort(points.begin(), points.end(),
            [&](const auto& a, const auto& b) { return angle(a) < angle(b); });
  // Start the tour at the point nearest the robot.
  auto pose = ctx.robot.GetPose(ctx.deadline(0));
  if (!pose.ok()) {
    report.status = pose.status();
    return report;
  }
  if (!points.empty()) {
    const auto nearest =
        std::min_element(points.begin(), points.end(), [&](const auto& a, const auto& b) {
          return (a - pose->xy()).norm() < (b - pose->xy()).norm();
        });
    std::rotate(points.begin(), nearest, points.end());
  }
  for (const auto& p : points) {
    if (ctx.stop.stop_requested()) {
      report.status = Status(StatusCode::kCancelled, "search cancelled");
      return report;
    }
    Pose2D goal{p.x(), p.y(), angle(p) + M_PI};
    const Status nav = ctx.robot.NavigateTo(goal, ctx.deadline(60), ctx.stop);
    if (Fatal(nav)) {
      report.status = nav;
      return report;
    }
    if (!nav.ok()) {
      ++report.points_skipped;
      ctx.emit({StrategyEvent::Kind::kPointSkipped, goal, {}, nav.message()});
      continue;
    }
    ctx.emit({StrategyEvent::Kind::kPointReached, goal, {}, ""});
    if (Status s = LookFromHere(ctx, centre, options, report); !s.ok()) {
      report.status = s;
      return report;
    }
    if (ctx.done()) {
      report.ended_because = "every target found";
      return report;
    }
    if (LevelsSeen(ctx)) {
      report.ended_because = "every level seen";
      return report;
    }
  }
  report.ended_because = std::to_string(points.size() - report.points_skipped) + " of " +
                         std::to_string(points.size()) + " points searched";
  return report;
}

StrategyReport SearchLocation(Strategy strategy, StrategyContext& ctx,
                              const StrategyOptions& options) {
  switch (strategy) {
    case Strategy::kStepByStep:
      return SearchStepByStep(ctx, options);
    case Strategy::kPrecomputedPoints:
      return SearchPrecomputedPoints(ctx, options);
    case Strategy::kVisitOnly:
      break;
  }
  StrategyReport report;
  report.ended_because = "visited (searching skipped)";
  return report;
}

}  // namespace seekd::search
