#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/ConfidenceInterval.hpp"
#include "scenarios/Scenario.hpp"

namespace cropline::experiments {

// One assumption at a time: each named assumption of the ledger (models::AssumptionLedger)
// that a component of the scenario has, set to each of its alternatives with everything else
// as the scenario says, run with the scenario's replications and seed. Common random numbers
// make each alternative's paired difference from the scenario far more precise than either
// level; the tornado orders the assumptions by how far their alternatives move the KPI.
struct Sensitivity {
  struct Variant {
    std::string component, key, default_value, alternative, source;
    std::optional<std::string> refused;     // why the scenario refuses the alternative
    engine::ConfidenceInterval level;       // the KPI with the alternative
    engine::ConfidenceInterval difference;  // paired by replication, alternative - scenario
  };
  // One bar of the tornado: an assumption of one component over its alternatives.
  struct Bar {
    std::string component, key;
    double low = 0, high = 0;  // the smallest and largest difference (0 included)
    std::size_t refused = 0;   // alternatives the scenario refuses
    double swing() const { return high - low; }
  };

  std::string scenario, kpi;
  engine::ConfidenceInterval base;
  std::vector<Variant> variants;  // in ledger order
  std::vector<Bar> bars;          // widest first

  static Sensitivity run(const scenarios::Scenario& s, const std::string& kpi, unsigned jobs = 0);
  nlohmann::json json() const;
  static Sensitivity from_json(const nlohmann::json& j);
  std::string text() const;
};

}  // namespace cropline::experiments
