#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace cropline::models {

class CalibrationSet;

// Every calibrated model beside the published numbers it came from, with residuals and the
// modelling choices stated: what `cropline calibrate` prints.
class CalibrationReport {
 public:
  static nlohmann::json json();
  static std::string text();

  // The fits from a scenario's own trials beside the papers': for each crop whose tables the
  // scenario replaces, every measured level with both fits and whether the user's fit lies
  // inside the user's binomial interval.
  static nlohmann::json trials_json(const CalibrationSet& trials);
  static std::string trials_text(const CalibrationSet& trials);
};

}  // namespace cropline::models
