#pragma once

#include "models/equipment/AxisLimits.hpp"

namespace cropline::models {

// Point-to-point move time of one axis from rest to rest.
//
// Trapezoid (jerk unlimited): accelerate at a to v, cruise, decelerate. A move shorter than
// v^2 / a never reaches v and is a triangle: t = 2 sqrt(d / a).
//
// 7-segment S-curve (jerk j): each speed change is jerk up, constant acceleration, jerk down.
// Reaching speed w from rest takes T(w) = w / a + a / j when w j >= a^2 (a is reached), else
// T(w) = 2 sqrt(w / j) (a is never reached), over a distance w T(w) / 2. A move too short for
// the top speed peaks at the w that solves d = w T(w).
class MotionProfile {
 public:
  enum class Shape { trapezoid, s_curve };

  static double move_time(double distance, const AxisLimits& limits);
  // Peak speed reached during the move.
  static double peak_speed(double distance, const AxisLimits& limits);
  static Shape shape(const AxisLimits& limits);
  // Throws std::invalid_argument naming the bad limit.
  static void validate(const AxisLimits& limits);
};

}  // namespace cropline::models
