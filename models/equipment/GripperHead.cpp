#include "models/equipment/GripperHead.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

namespace cropline::models {

std::size_t GripperHead::Grasp::successes() const {
  return static_cast<std::size_t>(std::count(outcome.begin(), outcome.end(), std::size_t{0}));
}

GripperHead::GripperHead(Spec spec) : spec_(std::move(spec)) {
  if (spec_.grippers == 0) {
    throw std::invalid_argument(
        fmt::format("gripper head '{}' needs at least one gripper", spec_.name));
  }
  if (spec_.grasp_time < engine::Time::zero() || spec_.release_time < engine::Time::zero() ||
      spec_.clearing_time < engine::Time::zero()) {
    throw std::invalid_argument(fmt::format("gripper head '{}' has a negative time", spec_.name));
  }
}

GripperHead::OutcomeModel GripperHead::bernoulli(double p) {
  if (!(p >= 0 && p <= 1)) {
    throw std::invalid_argument(fmt::format("success probability must lie in [0, 1], got {}", p));
  }
  return [p](std::size_t, std::size_t, engine::RandomStream& rng) -> std::size_t {
    return rng.uniform01() < p ? 0 : 1;
  };
}

void GripperHead::check(std::size_t items) const {
  if (items > spec_.grippers) {
    throw std::invalid_argument(fmt::format("gripper head '{}' has {} grippers, asked to grasp {}",
                                            spec_.name, spec_.grippers, items));
  }
}

}  // namespace cropline::models
