#include "models/calibration/CalibrationSet.hpp"

#include "models/calibration/Fitted.hpp"

namespace cropline::models {

CalibrationSet::CalibrationSet(TrialData data) : data_(std::move(data)) {
  if (data_.replaces_any("kale")) kale_ = KaleCalibration::fit(data_);
  if (data_.replaces_any("broccoli")) broccoli_ = BroccoliCalibration::fit(data_);
  if (data_.replaces_any("seedling")) seedling_ = SeedlingCalibration::fit(data_);
}

const KaleCalibration& CalibrationSet::kale() const {
  return kale_ ? *kale_ : fitted<KaleCalibration>();
}

const BroccoliCalibration& CalibrationSet::broccoli() const {
  return broccoli_ ? *broccoli_ : fitted<BroccoliCalibration>();
}

const SeedlingCalibration& CalibrationSet::seedling() const {
  return seedling_ ? *seedling_ : fitted<SeedlingCalibration>();
}

}  // namespace cropline::models
