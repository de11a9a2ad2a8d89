#include "models/calibration/ReplicationParameters.hpp"

#include <fmt/format.h>

#include "engine/Quantiles.hpp"
#include "models/calibration/CalibrationSet.hpp"
#include "models/calibration/Fitted.hpp"
#include "models/crops/BroccoliCrop.hpp"

namespace cropline::models {

engine::RandomStream ReplicationParameters::stream(const char* crop) const {
  return engine::RandomStream(seed_, draw_, fmt::format("parameters/{}", crop));
}

const KaleCalibration& ReplicationParameters::base_kale() const {
  return calibrations_ ? calibrations_->kale() : fitted<KaleCalibration>();
}

const SeedlingCalibration& ReplicationParameters::base_seedling() const {
  return calibrations_ ? calibrations_->seedling() : fitted<SeedlingCalibration>();
}

const BroccoliCalibration& ReplicationParameters::base_broccoli() const {
  return calibrations_ ? calibrations_->broccoli() : fitted<BroccoliCalibration>();
}

const KaleCalibration& ReplicationParameters::kale() {
  used_ = used_ | ParameterGroups::only(ParameterGroup::kale_position) |
          ParameterGroups::only(ParameterGroup::kale_inclination) |
          ParameterGroups::only(ParameterGroup::kale_finger_speed);
  if (!uncertain_) return base_kale();
  if (!kale_) {
    engine::RandomStream rng = stream("kale");
    kale_ = base_kale().draw(rng, groups_);
  }
  return *kale_;
}

const SeedlingCalibration& ReplicationParameters::seedling() {
  used_ = used_ | ParameterGroups::only(ParameterGroup::seedling_failure_modes) |
          ParameterGroups::only(ParameterGroup::seedling_integrity);
  if (!uncertain_) return base_seedling();
  if (!seedling_) {
    engine::RandomStream rng = stream("seedling");
    seedling_ = base_seedling().draw(rng, groups_);
  }
  return *seedling_;
}

void ReplicationParameters::draw_broccoli() {
  if (broccoli_) return;
  engine::RandomStream rng = stream("broccoli");
  broccoli_ = base_broccoli().draw(rng, groups_);
  // Drawn whether or not the group is uncertain, so that the stream stays in step.
  const double u = rng.uniform_open01();
  damage_ = groups_.has(ParameterGroup::broccoli_damage)
                ? engine::Quantiles::beta(0.5, BroccoliCrop::kLosslessTrials + 0.5, u)
                : 0.0;
}

const BroccoliCalibration& ReplicationParameters::broccoli() {
  used_ = used_ | ParameterGroups::only(ParameterGroup::broccoli_diameter) |
          ParameterGroups::only(ParameterGroup::broccoli_cut_height) |
          ParameterGroups::only(ParameterGroup::broccoli_damage);
  if (!uncertain_) return base_broccoli();
  draw_broccoli();
  return *broccoli_;
}

double ReplicationParameters::broccoli_damage() {
  used_ = used_ | ParameterGroups::only(ParameterGroup::broccoli_damage);
  if (!uncertain_) return 0.0;
  draw_broccoli();
  return damage_;
}

}  // namespace cropline::models
