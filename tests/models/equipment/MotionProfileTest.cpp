#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "models/equipment/Gantry.hpp"
#include "models/equipment/MotionProfile.hpp"

namespace cropline::models {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Integrates a rest-to-rest jerk-limited move: jerk +j, 0, -j to reach
// the peak speed, the mirror image to stop, with a cruise between when the peak is the top
// speed. Returns the distance covered in the time the profile says the move takes; used to
// check the closed forms against the motion they claim to describe.
double integrate_distance(double total_time, double peak, const AxisLimits& l) {
  const double a = l.max_acceleration, j = l.max_jerk;
  double tj, ta;  // jerk phase, constant-acceleration phase
  if (std::isinf(j)) {
    tj = 0;
    ta = peak / a;
  } else if (peak * j >= a * a) {
    tj = a / j;
    ta = peak / a - tj;
  } else {
    tj = std::sqrt(peak / j);
    ta = 0;
  }
  const double ramp = 2 * tj + ta;
  const double cruise = total_time - 2 * ramp;
  EXPECT_GE(cruise, -1e-9);
  const double acc_peak = std::isinf(j) ? a : j * tj;
  EXPECT_LE(acc_peak, a * (1 + 1e-12));
  EXPECT_LE(peak, l.max_speed * (1 + 1e-12));

  // Piecewise-constant jerk (or, for a trapezoid, piecewise-constant acceleration),
  // integrated exactly piece by piece.
  double x = 0, v = 0, acc = 0;
  auto piece = [&](double tau, double jerk, bool hold_acc, double held) {
    if (hold_acc) acc = held;
    x += v * tau + acc * tau * tau / 2 + jerk * tau * tau * tau / 6;
    v += acc * tau + jerk * tau * tau / 2;
    acc += jerk * tau;
  };
  const bool trapezoid = std::isinf(j);
  const double jj = trapezoid ? 0 : j;
  piece(tj, jj, trapezoid, a);
  piece(ta, 0, trapezoid, a);
  piece(tj, -jj, trapezoid, a);
  piece(cruise, 0, true, 0);
  piece(tj, -jj, trapezoid, -a);
  piece(ta, 0, trapezoid, -a);
  piece(tj, jj, trapezoid, -a);
  EXPECT_NEAR(v, 0.0, 1e-6 * l.max_speed);
  return x;
}

void check_move(double d, const AxisLimits& l) {
  const double t = MotionProfile::move_time(d, l);
  const double peak = MotionProfile::peak_speed(d, l);
  EXPECT_NEAR(integrate_distance(t, peak, l), d, 1e-6 * d + 1e-9) << "d = " << d;
}

TEST(MotionProfile, TrapezoidClosedForms) {
  const AxisLimits l{1.0, 2.0, kInf};
  // Ramps take 0.5 s and 0.25 m each; 0.5 m of cruise at 1 m/s.
  EXPECT_DOUBLE_EQ(MotionProfile::move_time(1.0, l), 1.5);
  // Too short for 1 m/s: a triangle, 2 sqrt(d / a).
  EXPECT_DOUBLE_EQ(MotionProfile::move_time(0.2, l), 2 * std::sqrt(0.1));
  EXPECT_DOUBLE_EQ(MotionProfile::peak_speed(0.2, l), std::sqrt(0.4));
  // Exactly at the limit both forms agree.
  EXPECT_DOUBLE_EQ(MotionProfile::move_time(0.5, l), 1.0);
  EXPECT_DOUBLE_EQ(MotionProfile::move_time(-1.0, l), 1.5);
  EXPECT_EQ(MotionProfile::move_time(0.0, l), 0.0);
}

TEST(MotionProfile, SCurveClosedForms) {
  const AxisLimits l{1.0, 2.0, 10.0};
  // Ramp to 1 m/s: 0.2 s of jerk, 0.3 s of constant acceleration, 0.2 s of jerk: 0.7 s and
  // 0.35 m; 2 m is then 0.7 + 1.3 + 0.7 s.
  EXPECT_NEAR(MotionProfile::move_time(2.0, l), 2.7, 1e-12);
  // Very short: pure jerk, t = 4 (d / (2 j))^(1/3).
  EXPECT_NEAR(MotionProfile::move_time(0.01, l), 4 * std::cbrt(0.01 / 20), 1e-12);
  // Short but reaching a: peak w from w^2 / a + w a / j = d.
  const double w = -0.2 + std::sqrt(0.04 + 1.0);
  EXPECT_NEAR(MotionProfile::peak_speed(0.5, l), w, 1e-12);
  EXPECT_NEAR(MotionProfile::move_time(0.5, l), 2 * (w / 2 + 0.2), 1e-12);
  EXPECT_EQ(MotionProfile::shape(l), MotionProfile::Shape::s_curve);
}

TEST(MotionProfile, ProfilesCoverExactlyTheDistance) {
  const std::vector<AxisLimits> limits = {
      {1.0, 2.0, kInf}, {1.0, 2.0, 10.0}, {2.5, 8.0, 50.0}, {0.3, 5.0, 1.0}};
  for (const AxisLimits& l : limits) {
    for (const double d : {0.001, 0.05, 0.2, 0.5, 0.7, 1.0, 3.0}) check_move(d, l);
  }
}

TEST(MotionProfile, JerkLimitOnlyEverSlowsAMove) {
  for (const double d : {0.01, 0.1, 1.0, 10.0}) {
    EXPECT_GT(MotionProfile::move_time(d, {1.0, 2.0, 10.0}),
              MotionProfile::move_time(d, {1.0, 2.0, kInf}));
  }
}

TEST(MotionProfile, BadLimitsAreRefused) {
  try {
    MotionProfile::move_time(1.0, {-1.0, 2.0, kInf});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "axis speed must be positive, got -1");
  }
  EXPECT_THROW(MotionProfile::move_time(1.0, {1.0, 0.0, kInf}), std::invalid_argument);
  EXPECT_THROW(MotionProfile::move_time(1.0, {1.0, 1.0, 0.0}), std::invalid_argument);
}

TEST(Gantry, MoveTakesTheSlowestAxisOrTheSumInSequence) {
  const AxisLimits x{1.0, 2.0, 10.0}, y{0.5, 1.0, 10.0};
  const Gantry together("g", {x, y});
  const Gantry in_turn("g", {x, y}, Gantry::Coordination::sequential);
  Eigen::VectorXd a(2), b(2);
  a << 0.0, 0.0;
  b << 0.68, 0.5;
  const double tx = MotionProfile::move_time(0.68, x), ty = MotionProfile::move_time(0.5, y);
  EXPECT_DOUBLE_EQ(together.move_time(a, b), std::max(tx, ty));
  EXPECT_DOUBLE_EQ(in_turn.move_time(a, b), tx + ty);
  Eigen::VectorXd c(3);
  c << 0, 0, 0;
  try {
    (void)together.move_time(a, c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "gantry 'g' has 2 axes, the move is between points of 2 and 3 coordinates");
  }
}

}  // namespace
}  // namespace cropline::models
