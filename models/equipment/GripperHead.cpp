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

GripperHead::Grasp GripperHead::grasp(std::size_t items, const OutcomeModel& model,
                                      engine::RandomStream& rng) const {
  if (items > spec_.grippers) {
    throw std::invalid_argument(fmt::format("gripper head '{}' has {} grippers, asked to grasp {}",
                                            spec_.name, spec_.grippers, items));
  }
  Grasp g;
  g.outcome.assign(items, 1);
  g.attempts.assign(items, 0);
  const std::size_t max_rounds = spec_.policy == FailurePolicy::retry ? 1 + spec_.max_retries : 1;
  for (std::size_t round = 0; round < max_rounds; ++round) {
    bool any = false;
    // Grippers draw in order, so a run is repeatable and K = 1 draws like a single gripper.
    for (std::size_t k = 0; k < items; ++k) {
      if (g.outcome[k] == 0) continue;
      any = true;
      g.outcome[k] = model(k, g.attempts[k]++, rng);
    }
    if (!any) break;
    ++g.rounds;
    g.duration += spec_.grasp_time;
  }
  if (spec_.policy == FailurePolicy::stop_for_clearing && g.successes() < items) {
    g.cleared = true;
    g.duration += spec_.clearing_time;
  }
  return g;
}

}  // namespace cropline::models
