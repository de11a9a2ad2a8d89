#pragma once

#include <string>

#include <Eigen/Core>

namespace cropline::models {

// How long a robot arm takes to move its tool between two points (metres, in the arm's base
// frame). Implementations: JointArm (joint speeds), ToolSpeedArm (straight-line tool speed),
// EmpiricalArm (a time fitted to measurements).
class ArmModel {
 public:
  virtual ~ArmModel() = default;
  virtual double move_time(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const = 0;
  virtual std::string describe() const = 0;
};

}  // namespace cropline::models
