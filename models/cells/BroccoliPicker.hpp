#pragma once

#include <string>

#include "models/calibration/BroccoliCalibration.hpp"
#include "models/cells/CropCell.hpp"
#include "models/crops/BroccoliCrop.hpp"

namespace cropline::models {

// The broccoli picker: a six-axis arm hung over a ridge with plants every 400 mm, carrying the
// clamp-and-cut manipulator. A cycle per plant: reach the plant, envelop, clamp and cut
// (2.02 s), carry to a basket and release. Reach and release times depend on the arm speed
// through the calibrated time model; every attempt takes the full cycle, as in Table 4's
// averages over ten plants.
class BroccoliPicker final : public CropCell {
 public:
  struct Spec {
    std::string name;
    double arm_speed_m_s = 3.4;
    BroccoliCalibration::TimeModel time_model = BroccoliCalibration::TimeModel::table;
    bool allow_extrapolation = false;
    engine::Distribution diameter_mm = BroccoliCrop::paper_diameters();
    bool parameter_uncertainty = false;
    bool ideal = false;  // every plant is picked, undamaged (deterministic runs)
  };

  BroccoliPicker(engine::Simulation& sim, Spec spec, FlowStats& flow);

  double cycle_time() const { return reach_ + pick_ + release_; }
  // Reach, clamp-and-cut and release times of a specification, from the fitted calibration.
  struct Segments {
    double reach, pick, release;
  };
  static Segments segments_of(const Spec& spec);
  bool extrapolated() const;

  // The calibration and damage probability of one replication (drawn once, when uncertain).
  struct Parameters {
    BroccoliCalibration calibration;
    double damage;
  };

 private:
  BroccoliPicker(engine::Simulation& sim, Spec spec, FlowStats& flow, Parameters drawn);
  engine::Process run() override;

  Spec spec_;
  BroccoliCalibration calibration_;
  BroccoliCrop crop_;
  double reach_, pick_, release_;
  engine::RandomStream plants_, picks_;
};

}  // namespace cropline::models
