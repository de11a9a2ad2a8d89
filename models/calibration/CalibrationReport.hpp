#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace cropline::models {

// Every calibrated model beside the published numbers it came from, with residuals and the
// modelling choices stated: what `cropline calibrate` prints.
class CalibrationReport {
 public:
  static nlohmann::json json();
  static std::string text();
};

}  // namespace cropline::models
