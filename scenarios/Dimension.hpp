#pragma once

#include <string_view>

namespace cropline::scenarios {

// Physical dimensions a scenario quantity may have; each is converted to SI at load.
enum class Dimension {
  length,                // m
  time,                  // s
  speed,                 // m/s
  acceleration,          // m/s^2
  jerk,                  // m/s^3
  angle,                 // rad
  angular_speed,         // rad/s
  angular_acceleration,  // rad/s^2
  frequency,             // 1/s
  force,                 // N
  mass,                  // kg
  ratio,                 // dimensionless, "%" allowed
};

std::string_view dimension_name(Dimension d);     // "a length", "a speed"
std::string_view dimension_example(Dimension d);  // "2 m", "0.5 m/s"

}  // namespace cropline::scenarios
