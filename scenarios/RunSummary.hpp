#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/ConfidenceInterval.hpp"

namespace cropline::scenarios {

// A scenario's KPIs over its replications, each as a mean with a 95 % confidence interval.
struct RunSummary {
  struct Kpi {
    std::string name;
    engine::ConfidenceInterval ci;
  };
  struct Machine {
    std::string name;
    std::vector<Kpi> states;  // busy, blocked, starved, failed, idle shares
  };

  std::string scenario;
  std::uint64_t replications = 0;
  std::uint64_t seed = 0;
  std::uint64_t events = 0;
  std::vector<Kpi> kpis;
  std::vector<Machine> machines;
  std::vector<std::string> warnings;

  const engine::ConfidenceInterval& kpi(const std::string& name) const;
  // {"scenario", "replications", "kpis": {name: {"mean", "ci95": [lo, hi], "half_width"}},
  //  "machines": {name: {state: {...}}}, "warnings": [...]}; an undefined interval is null.
  // A KPI named "group.name" (failures.not_picked) nests as kpis.group.name.
  nlohmann::json to_json() const;
  std::string to_table() const;
};

}  // namespace cropline::scenarios
