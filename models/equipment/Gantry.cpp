#include "models/equipment/Gantry.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "models/equipment/MotionProfile.hpp"

namespace cropline::models {

Gantry::Gantry(std::string name, std::vector<AxisLimits> axes, Coordination coordination)
    : name_(std::move(name)), axes_(std::move(axes)), coordination_(coordination) {
  if (axes_.empty() || axes_.size() > 3) {
    throw std::invalid_argument(
        fmt::format("gantry '{}' needs 1 to 3 axes, got {}", name_, axes_.size()));
  }
  for (const AxisLimits& a : axes_) MotionProfile::validate(a);
}

std::vector<double> Gantry::axis_times(const Eigen::VectorXd& from,
                                       const Eigen::VectorXd& to) const {
  if (from.size() != static_cast<Eigen::Index>(axes_.size()) || to.size() != from.size()) {
    throw std::invalid_argument(
        fmt::format("gantry '{}' has {} axes, the move is between points of {} and {} coordinates",
                    name_, axes_.size(), from.size(), to.size()));
  }
  std::vector<double> times(axes_.size());
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    times[i] = MotionProfile::move_time(to[k] - from[k], axes_[i]);
  }
  return times;
}

double Gantry::move_time(const Eigen::VectorXd& from, const Eigen::VectorXd& to) const {
  const std::vector<double> t = axis_times(from, to);
  return coordination_ == Coordination::simultaneous ? *std::max_element(t.begin(), t.end())
                                                     : std::accumulate(t.begin(), t.end(), 0.0);
}

}  // namespace cropline::models
