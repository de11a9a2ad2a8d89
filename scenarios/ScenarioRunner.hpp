#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "engine/Trace.hpp"
#include "models/line/LineResult.hpp"
#include "scenarios/RunSummary.hpp"
#include "scenarios/Scenario.hpp"

namespace cropline::scenarios {

// Runs a scenario's replications: replication r uses the streams of (seed, r), so the same
// replication of two scenarios shares its random numbers.
class ScenarioRunner {
 public:
  // `trace`, when given, records every activity of the replication.
  static models::LineResult run_replication(const Scenario& s, std::uint64_t replication,
                                            engine::Trace* trace = nullptr);
  // The KPIs of one run, by name, in a fixed order (those the scenario asks for).
  static std::vector<std::pair<std::string, double>> kpi_values(const Scenario& s,
                                                                const models::LineResult& r);
  static RunSummary summarize(const Scenario& s, const std::vector<models::LineResult>& results);
  // Every replication, on `jobs` threads (0: all cores; the numbers are the same for any);
  // `trace0`, when given, records replication 0's activities.
  // `progress`, when given, hears (replications done, replications) after each.
  static RunSummary run(const Scenario& s, engine::Trace* trace0 = nullptr, unsigned jobs = 0,
                        const std::function<void(std::uint64_t, std::uint64_t)>& progress = {});
};

}  // namespace cropline::scenarios
