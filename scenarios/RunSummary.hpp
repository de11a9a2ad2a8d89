#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/ConfidenceInterval.hpp"
#include "scenarios/KpiUncertainty.hpp"
#include "scenarios/Precision.hpp"
#include "scenarios/WarmupStudy.hpp"

namespace cropline::scenarios {

// A scenario's KPIs over its replications, each as a mean with a 95 % confidence interval;
// under parameter uncertainty the interval is the Monte Carlo one of the nested design and
// each KPI also carries its uncertainty interval given the calibration data.
struct RunSummary {
  struct Kpi {
    std::string name;
    engine::ConfidenceInterval ci;
    std::optional<KpiUncertainty> uncertainty;
  };
  struct Machine {
    std::string name;
    std::vector<Kpi> states;  // busy, blocked, starved, failed, idle shares
  };

  std::string scenario;
  std::uint64_t replications = 0;  // runs, at every draw together
  std::uint64_t outer_draws = 0;   // posterior draws; 0 without parameter uncertainty
  std::uint64_t seed = 0;
  std::string window;  // each run's observation window, as RunSpec::window() gives it
  std::uint64_t events = 0;
  std::vector<Kpi> kpis;
  std::vector<Machine> machines;
  std::vector<std::string> warnings;
  // Where the replications were run to a precision: what was asked and what came of it.
  std::optional<Precision::Outcome> target;
  // The papers' tables the scenario replaced by the user's own trials: (table, file).
  std::vector<std::pair<std::string, std::string>> trials;
  // The warm-up judged from these runs, each measured in intervals from its start; none where
  // they cannot be (WarmupStudy::check_intervals: an item count, one run, past 10,000 runs).
  std::optional<WarmupStudy> warmup;

  const engine::ConfidenceInterval& kpi(const std::string& name) const;
  // {"scenario", "replications", "kpis": {name: {"mean", "ci95": [lo, hi], "half_width"}},
  //  "machines": {name: {state: {...}}}, "warnings": [...], and, where the scenario
  //  calibrates from the user's trials, "trials": [{"table", "file"}], and, where run to a
  //  precision, "target": {"kpi", "half_width", "max_replications", "reached"}, and "warmup"
  //  (WarmupStudy::check_json, or null)}; an undefined interval is null.
  // A KPI named "group.name" (failures.not_picked) nests as kpis.group.name. Under parameter
  // uncertainty, "outer_draws" and each KPI's "uncertainty": {"interval95", "half_width",
  // "parameter_share", "noise_share", "groups": {name: {"share", "half_width_if_repeated"}}}
  // (docs/uncertainty.md).
  nlohmann::json to_json() const;
  std::string to_table() const;
};

}  // namespace cropline::scenarios
