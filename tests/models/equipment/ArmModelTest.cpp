#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

#include "models/equipment/EmpiricalArm.hpp"
#include "models/equipment/JointArm.hpp"
#include "models/equipment/MotionProfile.hpp"
#include "models/equipment/ToolSpeedArm.hpp"

namespace cropline::models {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

JointArm kale_arm() {
  // 300 deg/s joints as on the kale harvester, 0.5 + 0.5 m links (reach 1 m).
  const AxisLimits joint{300 * kDeg, 1500 * kDeg};
  return JointArm(0.5, 0.5, {joint, joint, AxisLimits{0.5, 2.0}});
}

TEST(JointArm, InverseKinematicsRoundTrips) {
  const JointArm arm = kale_arm();
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.6, 0.2, -0.1), Eigen::Vector3d(-0.3, 0.7, 0.2),
                                   Eigen::Vector3d(0.05, -0.9, 0.0)}) {
    for (const int elbow : {1, -1}) {
      const Eigen::Vector3d q = arm.inverse_kinematics(p, elbow);
      EXPECT_LT((arm.forward_kinematics(q) - p).norm(), 1e-12);
    }
  }
  EXPECT_THROW(arm.inverse_kinematics(Eigen::Vector3d(1.2, 0, 0), 1), std::domain_error);
}

TEST(JointArm, MoveTakesTheSlowestJoint) {
  const JointArm arm = kale_arm();
  // A pure rotation of the base by 90 degrees at constant radius: only joint 1 moves.
  const Eigen::Vector3d a(0.7, 0.0, 0.0), b(0.0, 0.7, 0.0);
  const double expected = MotionProfile::move_time(90 * kDeg, {300 * kDeg, 1500 * kDeg});
  EXPECT_NEAR(arm.move_time(a, b), expected, 1e-9);
  // Adding a long vertical stroke makes z the slowest axis.
  const Eigen::Vector3d c(0.0, 0.7, 0.3);
  EXPECT_NEAR(arm.move_time(a, c), MotionProfile::move_time(0.3, {0.5, 2.0}), 1e-9);
}

TEST(ToolSpeedArm, StraightLineAtToolSpeed) {
  const ToolSpeedArm arm({3.4, 10.0});
  const Eigen::Vector3d a(0, 0, 0), b(0.3, 0.4, 0);  // 0.5 m
  EXPECT_NEAR(arm.move_time(a, b), MotionProfile::move_time(0.5, {3.4, 10.0}), 1e-12);
}

TEST(EmpiricalArm, RefusesSpeedsOutsideItsDataUnlessAllowed) {
  const EmpiricalArm arm(1.0, 4.0, 3.4, 2.2, 3.4);
  EXPECT_NEAR(arm.move_time({}, {}), 1.0 + 4.0 / 3.4, 1e-12);
  EXPECT_FALSE(arm.extrapolated());
  try {
    EmpiricalArm fast(1.0, 4.0, 4.0, 2.2, 3.4);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "arm speed 4 m/s is outside the calibrated range 2.2..3.4 m/s; allow "
                 "extrapolation to use it");
  }
  const EmpiricalArm allowed(1.0, 4.0, 4.0, 2.2, 3.4, true);
  EXPECT_TRUE(allowed.extrapolated());
  EXPECT_NE(allowed.describe().find("EXTRAPOLATED"), std::string::npos);
}

}  // namespace
}  // namespace cropline::models
