#pragma once

#include <limits>

namespace cropline::models {

// Kinematic limits of one linear or rotary axis, in SI units (m or rad, per s, s^2, s^3).
// A jerk of infinity means a trapezoidal velocity profile.
struct AxisLimits {
  double max_speed = 0;
  double max_acceleration = 0;
  double max_jerk = std::numeric_limits<double>::infinity();
};

}  // namespace cropline::models
