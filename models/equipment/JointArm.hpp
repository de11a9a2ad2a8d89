#pragma once

#include <array>
#include <string>

#include <Eigen/Core>

#include "models/equipment/ArmModel.hpp"
#include "models/equipment/AxisLimits.hpp"

namespace cropline::models {

// A three-axis arm of the SCARA kind: two revolute joints in the horizontal plane (links l1,
// l2) and a vertical prismatic axis, as the kale harvester's arm (reach 0..1000 mm, joints up
// to 300 deg/s). Joint targets come from closed-form inverse kinematics; of the two elbow
// solutions the one closer to the start is taken. The move takes as long as its slowest joint,
// each with its own trapezoidal or S-curve profile.
class JointArm final : public ArmModel {
 public:
  JointArm(double l1, double l2, std::array<AxisLimits, 3> joints);

  // Joint coordinates (theta1 rad, theta2 rad, z m) for a tool position, elbow sign +1 or -1.
  // Throws std::domain_error for a point out of reach.
  Eigen::Vector3d inverse_kinematics(const Eigen::Vector3d& p, int elbow) const;
  Eigen::Vector3d forward_kinematics(const Eigen::Vector3d& q) const;

  double move_time(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const override;
  std::string describe() const override;

 private:
  double l1_, l2_;
  std::array<AxisLimits, 3> joints_;
};

}  // namespace cropline::models
