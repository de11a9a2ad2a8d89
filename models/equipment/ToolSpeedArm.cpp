#include "models/equipment/ToolSpeedArm.hpp"

#include <fmt/format.h>

#include "models/equipment/MotionProfile.hpp"

namespace cropline::models {

ToolSpeedArm::ToolSpeedArm(AxisLimits tool) : tool_(tool) {
  MotionProfile::validate(tool_);
}

double ToolSpeedArm::move_time(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  return MotionProfile::move_time((to - from).norm(), tool_);
}

std::string ToolSpeedArm::describe() const {
  return fmt::format("tool-speed arm, {} m/s, {} m/s^2", tool_.max_speed, tool_.max_acceleration);
}

}  // namespace cropline::models
