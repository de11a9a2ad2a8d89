#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "engine/Trace.hpp"
#include "models/calibration/ParameterGroups.hpp"
#include "models/line/LineResult.hpp"
#include "scenarios/Precision.hpp"
#include "scenarios/RunSummary.hpp"
#include "scenarios/Scenario.hpp"

namespace cropline::scenarios {

// Runs a scenario's replications: run r uses the streams of (seed, r), so the same run of two
// scenarios shares its random numbers. Under parameter uncertainty run r is at posterior draw
// r mod outer_draws (docs/uncertainty.md).
class ScenarioRunner {
 public:
  // `trace`, when given, records every activity of the run; `groups` are the parameter groups
  // drawn from their posterior under parameter uncertainty (the others at their estimates);
  // `intervals`, when not 0, measures the run from its start in that many equal intervals.
  static models::LineResult run_replication(
      const Scenario& s, std::uint64_t run, engine::Trace* trace = nullptr,
      models::ParameterGroups groups = models::ParameterGroups::all(), std::uint32_t intervals = 0);
  // The KPIs of one run, by name, in a fixed order (those the scenario asks for).
  static std::vector<std::pair<std::string, double>> kpi_values(const Scenario& s,
                                                                const models::LineResult& r);
  // `results[r]` is run r. Under parameter uncertainty each KPI is summarised by the nested
  // decomposition; every interval is clipped to what its KPI can be. Runs measured in
  // intervals (run's own) also judge their warm-up (RunSummary::warmup), with a warning where
  // it is short or the line has not settled.
  static RunSummary summarize(const Scenario& s, const std::vector<models::LineResult>& results);
  // Each parameter group's variance of each KPI's long-run value: `results_by_group[g]` are
  // the scenario's runs with `groups[g]` alone drawn.
  using GroupVariances = std::map<std::string, std::vector<std::pair<std::string, double>>>;
  static GroupVariances group_variances(
      const Scenario& s, const std::vector<models::ParameterGroup>& groups,
      std::span<const std::vector<models::LineResult>> results_by_group);
  // Runs each parameter group the line uses drawn alone, at every run of the scenario's
  // design, and gives each group's variance of each KPI's long-run value.
  static GroupVariances weigh_groups(const Scenario& s, unsigned jobs = 0);
  // The parameter groups the scenario's line rests on, from building it.
  static models::ParameterGroups parameter_groups(const Scenario& s);
  // Every run, on `jobs` threads (0: all cores; the numbers are the same for any); under
  // parameter uncertainty also each group's runs, to weigh the groups. `trace0`, when given,
  // records run 0's activities. `progress`, when given, hears (runs done, runs) after each.
  static RunSummary run(const Scenario& s, engine::Trace* trace0 = nullptr, unsigned jobs = 0,
                        const std::function<void(std::uint64_t, std::uint64_t)>& progress = {});
  // Replications are added in rounds until the precision is reached or `max_replications`
  // have run: each round asks for the replications the last half-width says are needed
  // (it falls as one over their square root), and at least the scenario's replications more.
  // Run r is the same run however many are run, so the summary is `run`'s with the final
  // replications, to the bit; it says what was asked and whether it was reached. Throws
  // InputError for a KPI the vocabulary does not have or the scenario does not report, and
  // under parameter uncertainty, whose interval narrows with posterior draws, not with
  // replications.
  static RunSummary run(const Scenario& s, const Precision& precision,
                        engine::Trace* trace0 = nullptr, unsigned jobs = 0,
                        const std::function<void(std::uint64_t, std::uint64_t)>& progress = {});

  // Throws InputError when `runs` results of lines of `components` components together would
  // be more than Limits::kComponentRunsHeld, before any of them runs.
  static void check_held(std::uint64_t components, std::uint64_t runs);

 private:
  using Progress = std::function<void(std::uint64_t, std::uint64_t)>;
  // Every run of each design (the parameter groups drawn), on one pool; results[d][r]. The
  // full design's runs (d = 0) are measured in `intervals` when not 0.
  static std::vector<std::vector<models::LineResult>> run_designs(
      const Scenario& s, const std::vector<models::ParameterGroups>& designs, engine::Trace* trace0,
      unsigned jobs, const Progress& progress, std::uint32_t intervals = 0);
  static std::vector<models::ParameterGroup> groups_of(const Scenario& s);
  // Each KPI's uncertainty attributed to the parameter groups, from their runs alone.
  static void attribute(RunSummary& summary, const GroupVariances& variances);
};

}  // namespace cropline::scenarios
