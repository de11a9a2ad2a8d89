#pragma once

#include <memory>
#include <optional>

#include "models/calibration/BroccoliCalibration.hpp"
#include "models/calibration/KaleCalibration.hpp"
#include "models/calibration/SeedlingCalibration.hpp"
#include "models/calibration/TrialData.hpp"

namespace cropline::models {

// The calibrated models a scenario runs with: fitted from the papers' tables, and for each
// crop whose tables the scenario replaces by the user's own trials, fitted from those.
class CalibrationSet {
 public:
  // Fits the crops whose tables `data` replaces; the others are the papers' fits, shared.
  explicit CalibrationSet(TrialData data);

  const KaleCalibration& kale() const;
  const BroccoliCalibration& broccoli() const;
  const SeedlingCalibration& seedling() const;
  const TrialData& data() const { return data_; }

 private:
  TrialData data_;
  std::optional<KaleCalibration> kale_;
  std::optional<BroccoliCalibration> broccoli_;
  std::optional<SeedlingCalibration> seedling_;
};

}  // namespace cropline::models
