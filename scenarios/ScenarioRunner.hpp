#pragma once

#include <cstdint>

#include "models/line/LineResult.hpp"
#include "scenarios/RunSummary.hpp"
#include "scenarios/Scenario.hpp"

namespace cropline::scenarios {

// Runs a scenario's replications: replication r uses the streams of (seed, r), so the same
// replication of two scenarios shares its random numbers.
class ScenarioRunner {
 public:
  static models::LineResult run_replication(const Scenario& s, std::uint64_t replication);
  static RunSummary summarize(const Scenario& s, const std::vector<models::LineResult>& results);
  static RunSummary run(const Scenario& s);
};

}  // namespace cropline::scenarios
