#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/calibration/Assumption.hpp"

namespace cropline::models {

// Every named assumption of the models that a scenario can override (docs/assumptions.md),
// and those it cannot yet, with their reasons.
class AssumptionLedger {
 public:
  static const std::vector<Assumption>& all();
  // What the models assume without a key to change it.
  static const std::vector<std::string>& fixed();
  static nlohmann::json json();
  static std::string text();
  // docs/assumptions.md is this text; a test keeps them equal.
  static std::string markdown();
};

}  // namespace cropline::models
