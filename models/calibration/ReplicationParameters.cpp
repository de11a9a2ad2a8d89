#include "models/calibration/ReplicationParameters.hpp"

#include "engine/Quantiles.hpp"
#include "models/calibration/Fitted.hpp"
#include "models/crops/BroccoliCrop.hpp"

namespace cropline::models {

const KaleCalibration& ReplicationParameters::kale() {
  if (!uncertain_) return fitted<KaleCalibration>();
  if (!kale_) {
    engine::RandomStream rng = sim_.random_stream("parameters/kale");
    kale_ = fitted<KaleCalibration>().draw(rng);
  }
  return *kale_;
}

const SeedlingCalibration& ReplicationParameters::seedling() {
  if (!uncertain_) return fitted<SeedlingCalibration>();
  if (!seedling_) {
    engine::RandomStream rng = sim_.random_stream("parameters/seedling");
    seedling_ = fitted<SeedlingCalibration>().draw(rng);
  }
  return *seedling_;
}

void ReplicationParameters::draw_broccoli() {
  if (broccoli_) return;
  engine::RandomStream rng = sim_.random_stream("parameters/broccoli");
  broccoli_ = fitted<BroccoliCalibration>().draw(rng);
  damage_ = engine::Quantiles::beta(0.5, BroccoliCrop::kLosslessTrials + 0.5, rng.uniform_open01());
}

const BroccoliCalibration& ReplicationParameters::broccoli() {
  if (!uncertain_) return fitted<BroccoliCalibration>();
  draw_broccoli();
  return *broccoli_;
}

double ReplicationParameters::broccoli_damage() {
  if (!uncertain_) return 0.0;
  draw_broccoli();
  return damage_;
}

}  // namespace cropline::models
