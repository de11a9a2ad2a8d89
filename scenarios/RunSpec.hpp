#pragma once

#include <cstdint>
#include <optional>

#include "engine/Time.hpp"
#include "models/line/RunOptions.hpp"

namespace cropline::scenarios {

// How a scenario is run: an observation window of a horizon or an item count after a
// warm-up, repeated over independent replications of one master seed.
struct RunSpec {
  std::optional<engine::Time> horizon;
  std::optional<std::uint64_t> items;
  engine::Time warmup;
  std::uint64_t replications = 10;
  std::uint64_t seed = 1;
  // Draw each replication's calibrated parameters from their posterior, so that intervals
  // include how little data the rates rest on.
  bool parameter_uncertainty = false;
  // Every crop cell succeeds at every attempt and no machine breaks down, so that a cell's
  // run can be checked against its analytic cycle (see scheduling/).
  bool deterministic = false;

  models::RunOptions options() const { return {deterministic, parameter_uncertainty}; }
};

}  // namespace cropline::scenarios
