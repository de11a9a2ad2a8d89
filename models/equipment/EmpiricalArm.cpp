#include "models/equipment/EmpiricalArm.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace cropline::models {

EmpiricalArm::EmpiricalArm(double a, double b, double speed, double v_min, double v_max,
                           bool allow_extrapolation)
    : a_(a), b_(b), speed_(speed), v_min_(v_min), v_max_(v_max) {
  if (!(speed > 0))
    throw std::invalid_argument(fmt::format("arm speed must be positive, got {}", speed));
  if (extrapolated() && !allow_extrapolation) {
    throw std::invalid_argument(fmt::format(
        "arm speed {} m/s is outside the calibrated range {}..{} m/s; allow extrapolation to "
        "use it",
        speed, v_min, v_max));
  }
}

double EmpiricalArm::move_time(const Eigen::Vector3d&, const Eigen::Vector3d&) const {
  return time_at(speed_);
}

std::string EmpiricalArm::describe() const {
  return fmt::format("fitted arm, t = {:.4f} + {:.4f} / v s at v = {} m/s{}", a_, b_, speed_,
                     extrapolated() ? " (EXTRAPOLATED beyond the calibrated range)" : "");
}

}  // namespace cropline::models
