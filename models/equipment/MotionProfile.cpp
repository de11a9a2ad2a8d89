#include "models/equipment/MotionProfile.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace cropline::models {
namespace {

// Time to change speed between 0 and w, and the distance covered meanwhile.
double ramp_time(double w, double a, double j) {
  if (std::isinf(j)) return w / a;
  return w * j >= a * a ? w / a + a / j : 2.0 * std::sqrt(w / j);
}

// Peak speed of a move of distance d that never cruises: solves d = w ramp_time(w).
double short_move_peak(double d, double a, double j) {
  if (std::isinf(j)) return std::sqrt(d * a);
  // Branch without constant acceleration: d = 2 w^(3/2) / sqrt(j).
  const double w_pure = std::cbrt(d * d * j / 4.0);
  if (w_pure * j <= a * a) return w_pure;
  // With constant acceleration: w^2 / a + w a / j - d = 0.
  const double b = a / j;
  return 0.5 * a * (-b + std::sqrt(b * b + 4.0 * d / a));
}

}  // namespace

void MotionProfile::validate(const AxisLimits& l) {
  if (!(l.max_speed > 0) || !std::isfinite(l.max_speed)) {
    throw std::invalid_argument(fmt::format("axis speed must be positive, got {}", l.max_speed));
  }
  if (!(l.max_acceleration > 0) || !std::isfinite(l.max_acceleration)) {
    throw std::invalid_argument(
        fmt::format("axis acceleration must be positive, got {}", l.max_acceleration));
  }
  if (!(l.max_jerk > 0)) {
    throw std::invalid_argument(fmt::format("axis jerk must be positive, got {}", l.max_jerk));
  }
}

MotionProfile::Shape MotionProfile::shape(const AxisLimits& l) {
  return std::isinf(l.max_jerk) ? Shape::trapezoid : Shape::s_curve;
}

double MotionProfile::peak_speed(double distance, const AxisLimits& l) {
  validate(l);
  const double d = std::abs(distance);
  const double v = l.max_speed, a = l.max_acceleration, j = l.max_jerk;
  const double ramp_distance = v * ramp_time(v, a, j);  // both ramps together
  return d >= ramp_distance ? v : short_move_peak(d, a, j);
}

double MotionProfile::move_time(double distance, const AxisLimits& l) {
  validate(l);
  const double d = std::abs(distance);
  if (d == 0) return 0;
  const double v = l.max_speed, a = l.max_acceleration, j = l.max_jerk;
  const double ramp = ramp_time(v, a, j);
  if (d >= v * ramp) return 2.0 * ramp + (d - v * ramp) / v;
  return 2.0 * ramp_time(short_move_peak(d, a, j), a, j);
}

}  // namespace cropline::models
