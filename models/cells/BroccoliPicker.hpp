#pragma once

#include <string>
#include <utility>
#include <vector>

#include "engine/Quantity.hpp"
#include "models/calibration/BroccoliCalibration.hpp"
#include "models/cells/CropCell.hpp"
#include "models/crops/BroccoliCrop.hpp"
#include "models/line/ComponentKind.hpp"
#include "models/line/ComponentSpec.hpp"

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
    engine::Speed arm_speed = engine::units::m_per_s(3.4);
    BroccoliCalibration::TimeModel time_model = BroccoliCalibration::TimeModel::table;
    bool allow_extrapolation = false;
    engine::LengthDistribution diameter = BroccoliCrop::paper_diameters();
    // The laboratory's failure probabilities times this in the field (an assumption).
    double field_failure_factor = 1.0;
    // The spec as a component of a line (LineSpec::components).
    operator ComponentSpecPtr() const;
  };
  static const ComponentKind& kind();

  struct Activity {
    static constexpr const char* reach = "reach";
    static constexpr const char* cut = "clamp and cut";
    static constexpr const char* release = "release to basket";
  };

  BroccoliPicker(LineContext& context, Spec spec);

  double cycle_time() const { return reach_ + pick_ + release_; }
  // Reach, clamp-and-cut and release times of a specification, from the fitted calibration.
  struct Segments {
    double reach, pick, release;
  };
  static Segments segments_of(const Spec& spec);
  bool extrapolated() const;
  static std::vector<std::pair<std::string, std::string>> problems(const Spec& spec);

 private:
  engine::Process run() override;

  Spec spec_;
  BroccoliCalibration calibration_;
  BroccoliCrop crop_;
  double reach_, pick_, release_;
  engine::RandomStream plants_, picks_;
};

inline BroccoliPicker::Spec::operator ComponentSpecPtr() const {
  return make_spec<BroccoliPicker>(*this);
}

}  // namespace cropline::models
