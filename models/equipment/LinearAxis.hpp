#pragma once

#include <limits>

#include "engine/Quantity.hpp"
#include "models/equipment/AxisLimits.hpp"

namespace cropline::models {

// The kinematic limits of a linear axis (a gantry's belt actuator), typed; a jerk of infinity
// means a trapezoidal velocity profile.
struct LinearAxis {
  engine::Speed max_speed;
  engine::Acceleration max_acceleration;
  engine::Jerk max_jerk = engine::units::m_per_s3(std::numeric_limits<double>::infinity());

  AxisLimits limits() const {
    return {max_speed.m_per_s(), max_acceleration.m_per_s2(), max_jerk.m_per_s3()};
  }
};

}  // namespace cropline::models
