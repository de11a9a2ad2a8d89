#pragma once

#include <string>

#include "models/equipment/ArmModel.hpp"
#include "models/equipment/AxisLimits.hpp"

namespace cropline::models {

// An arm programmed in tool speed: the tool moves in a straight line at up to `speed` with
// the given acceleration (and jerk), as the broccoli picker's six-axis arm at 2.2..3.4 m/s.
class ToolSpeedArm final : public ArmModel {
 public:
  explicit ToolSpeedArm(AxisLimits tool);

  double move_time(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const override;
  std::string describe() const override;

 private:
  AxisLimits tool_;
};

}  // namespace cropline::models
