#include "models/equipment/JointArm.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "models/equipment/MotionProfile.hpp"

namespace cropline::models {
namespace {

double wrap(double angle) {
  return std::remainder(angle, 2 * std::numbers::pi);
}

}  // namespace

JointArm::JointArm(double l1, double l2, std::array<AxisLimits, 3> joints)
    : l1_(l1), l2_(l2), joints_(joints) {
  if (!(l1 > 0) || !(l2 > 0)) {
    throw std::invalid_argument(fmt::format("arm links must be positive, got {} and {}", l1, l2));
  }
  for (const AxisLimits& j : joints_) MotionProfile::validate(j);
}

Eigen::Vector3d JointArm::inverse_kinematics(const Eigen::Vector3d& p, int elbow) const {
  const double r2 = p.x() * p.x() + p.y() * p.y();
  const double c2 = (r2 - l1_ * l1_ - l2_ * l2_) / (2 * l1_ * l2_);
  if (c2 < -1 - 1e-12 || c2 > 1 + 1e-12) {
    throw std::domain_error(
        fmt::format("point ({:.4f}, {:.4f}) m is out of the arm's reach "
                    "({:.4f} to {:.4f} m)",
                    p.x(), p.y(), std::abs(l1_ - l2_), l1_ + l2_));
  }
  const double theta2 = (elbow >= 0 ? 1 : -1) * std::acos(std::clamp(c2, -1.0, 1.0));
  const double theta1 =
      std::atan2(p.y(), p.x()) - std::atan2(l2_ * std::sin(theta2), l1_ + l2_ * std::cos(theta2));
  return {wrap(theta1), theta2, p.z()};
}

Eigen::Vector3d JointArm::forward_kinematics(const Eigen::Vector3d& q) const {
  return {l1_ * std::cos(q[0]) + l2_ * std::cos(q[0] + q[1]),
          l1_ * std::sin(q[0]) + l2_ * std::sin(q[0] + q[1]), q[2]};
}

double JointArm::move_time(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  double best = std::numeric_limits<double>::infinity();
  for (const int elbow : {1, -1}) {
    const Eigen::Vector3d a = inverse_kinematics(from, elbow);
    const Eigen::Vector3d b = inverse_kinematics(to, elbow);
    double t = 0;
    for (int k = 0; k < 3; ++k) {
      const double delta = k < 2 ? wrap(b[k] - a[k]) : b[k] - a[k];
      t = std::max(t, MotionProfile::move_time(delta, joints_[static_cast<std::size_t>(k)]));
    }
    best = std::min(best, t);
  }
  return best;
}

std::string JointArm::describe() const {
  return fmt::format("joint arm, links {} m + {} m, joint speeds {:.0f}/{:.0f} deg/s, z {} m/s",
                     l1_, l2_, joints_[0].max_speed * 180 / std::numbers::pi,
                     joints_[1].max_speed * 180 / std::numbers::pi, joints_[2].max_speed);
}

}  // namespace cropline::models
