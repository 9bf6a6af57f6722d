#pragma once
// The robot as a search sees it: a pose its localisation reports off the search's map is not
// believed (ABORTED, as a lost robot), so that neither the search nor a strategy plans from it;
// and before each motion the search's events are stored (`recorded`), so that no motion is
// commanded that is not recorded. A motion whose events cannot be stored fails with the cause.

#include <functional>

#include "seekd/core/names.hpp"
#include "seekd/hw/robot_adapter.hpp"
#include "seekd/maps/occupancy_grid.hpp"

namespace seekd::search {

// OK, or ABORTED naming the pose when it lies off `map`.
inline Status CheckOnTheMap(const Pose2D& p, const maps::GridInfo& map) {
  if (map.Contains(p.xy())) return Status::Ok();
  return Status(StatusCode::kAborted, "the robot reports a pose off the map (" +
                                          std::to_string(p.x) + ", " + std::to_string(p.y) +
                                          "): not believed; is it localised on this map?");
}

class OnTheMap final : public hw::RobotAdapter {
 public:
  OnTheMap(hw::RobotAdapter& inner, const maps::GridInfo& map, std::function<Status()> recorded)
      : inner_(inner), map_(map), recorded_(std::move(recorded)) {}
  Result<Pose2D> GetPose(hw::Deadline d) override {
    auto p = inner_.GetPose(d);
    if (p.ok()) SEEKD_RETURN_IF_ERROR(CheckOnTheMap(*p, map_));
    return p;
  }
  Status NavigateTo(const Pose2D& goal, hw::Deadline d, std::stop_token stop) override {
    SEEKD_RETURN_IF_ERROR(recorded_());
    return inner_.NavigateTo(goal, d, stop);
  }
  Status Rotate(double a, hw::Deadline d) override {
    SEEKD_RETURN_IF_ERROR(recorded_());
    return inner_.Rotate(a, d);
  }
  Status DriveStraight(double m, hw::Deadline d) override {
    SEEKD_RETURN_IF_ERROR(recorded_());
    return inner_.DriveStraight(m, d);
  }
  Status ApproachSurface(double m, hw::Deadline d) override {
    SEEKD_RETURN_IF_ERROR(recorded_());
    return inner_.ApproachSurface(m, d);
  }
  Result<bool> ObstructionAhead(double m, hw::Deadline d) override {
    return inner_.ObstructionAhead(m, d);
  }
  Status Stop() override { return inner_.Stop(); }
  Status TiltCamera(double pitch_rad, hw::Deadline d) override {
    SEEKD_RETURN_IF_ERROR(recorded_());
    return inner_.TiltCamera(pitch_rad, d);
  }

 private:
  hw::RobotAdapter& inner_;
  const maps::GridInfo& map_;
  std::function<Status()> recorded_;
};

}  // namespace seekd::search
