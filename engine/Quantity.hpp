#pragma once

#include <compare>
#include <string_view>

namespace cropline::engine {

// Physical dimensions of the quantities a model takes. Durations are engine::Time (exact
// nanoseconds); everything else is a Quantity of its dimension.
enum class Dimension {
  length,                // canonical unit m
  time,                  // s (for distributions of durations; a duration itself is a Time)
  speed,                 // m/s
  acceleration,          // m/s^2
  jerk,                  // m/s^3
  angle,                 // deg
  angular_speed,         // deg/s
  angular_acceleration,  // deg/s^2
  frequency,             // 1/s
  force,                 // N
  mass,                  // kg
  ratio,                 // 1 (a share; "95 %" is 0.95)
};

// A value of one dimension, held in that dimension's canonical unit: SI, except angles, which
// are held in degrees because the papers, the calibration tables and the scenarios all speak
// degrees (so "40 deg/s" stays exactly 40, with no round trip through radians). The type
// keeps a length from being passed as a speed; the accessors name the unit they return.
template <Dimension D>
class Quantity {
 public:
  constexpr Quantity() = default;
  // From a value in the canonical unit.
  static constexpr Quantity canonical(double v) { return Quantity(v); }
  constexpr double canonical() const { return v_; }

  // Accessors in the units the models compute in.
  constexpr double m() const requires(D == Dimension::length) { return v_; }
  constexpr double mm() const requires(D == Dimension::length) { return v_ * 1000; }
  constexpr double m_per_s() const requires(D == Dimension::speed) { return v_; }
  constexpr double m_per_s2() const requires(D == Dimension::acceleration) { return v_; }
  constexpr double m_per_s3() const requires(D == Dimension::jerk) { return v_; }
  constexpr double deg() const requires(D == Dimension::angle) { return v_; }
  constexpr double deg_per_s() const requires(D == Dimension::angular_speed) { return v_; }
  constexpr double per_s() const requires(D == Dimension::frequency) { return v_; }
  constexpr double per_min() const requires(D == Dimension::frequency) { return v_ * 60; }
  constexpr double newtons() const requires(D == Dimension::force) { return v_; }
  constexpr double kg() const requires(D == Dimension::mass) { return v_; }
  constexpr double g() const requires(D == Dimension::mass) { return v_ * 1000; }

  constexpr auto operator<=>(const Quantity&) const = default;
  constexpr Quantity operator+(Quantity o) const { return Quantity(v_ + o.v_); }
  constexpr Quantity operator-(Quantity o) const { return Quantity(v_ - o.v_); }
  constexpr Quantity operator-() const { return Quantity(-v_); }
  constexpr Quantity operator*(double k) const { return Quantity(v_ * k); }
  constexpr Quantity operator/(double k) const { return Quantity(v_ / k); }
  constexpr double operator/(Quantity o) const { return v_ / o.v_; }

 private:
  constexpr explicit Quantity(double v) : v_(v) {}
  double v_ = 0;
};

using Length = Quantity<Dimension::length>;
using Speed = Quantity<Dimension::speed>;
using Acceleration = Quantity<Dimension::acceleration>;
using Jerk = Quantity<Dimension::jerk>;
using Angle = Quantity<Dimension::angle>;
using AngularSpeed = Quantity<Dimension::angular_speed>;
using AngularAcceleration = Quantity<Dimension::angular_acceleration>;
using Frequency = Quantity<Dimension::frequency>;
using Force = Quantity<Dimension::force>;
using Mass = Quantity<Dimension::mass>;

namespace units {
constexpr Length m(double v) {
  return Length::canonical(v);
}
constexpr Length mm(double v) {
  return Length::canonical(v * 1e-3);
}
constexpr Speed m_per_s(double v) {
  return Speed::canonical(v);
}
constexpr Acceleration m_per_s2(double v) {
  return Acceleration::canonical(v);
}
constexpr Jerk m_per_s3(double v) {
  return Jerk::canonical(v);
}
constexpr Angle deg(double v) {
  return Angle::canonical(v);
}
constexpr AngularSpeed deg_per_s(double v) {
  return AngularSpeed::canonical(v);
}
constexpr Frequency per_min(double v) {
  return Frequency::canonical(v * (1.0 / 60));
}
constexpr Force newtons(double v) {
  return Force::canonical(v);
}
constexpr Mass g(double v) {
  return Mass::canonical(v * 1e-3);
}
}  // namespace units

}  // namespace cropline::engine
