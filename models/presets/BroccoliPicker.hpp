#pragma once

#include <string>
#include <utility>
#include <vector>

#include "engine/Quantity.hpp"
#include "models/calibration/BroccoliCalibration.hpp"
#include "models/cells/WorkcellSpec.hpp"
#include "models/crops/BroccoliCrop.hpp"
#include "models/line/ComponentKind.hpp"
#include "models/line/ComponentSpec.hpp"

namespace cropline::models {

// The broccoli paper's picker, as a preset: the parameters a `broccoli_picker` component
// takes, and the workcell description (describe) the line builds and the scheduler analyses.
// A six-axis arm hung over a ridge with plants every 400 mm, carrying the clamp-and-cut
// manipulator. A cycle per plant: reach the plant, envelop, clamp and cut (2.02 s), carry to a
// basket and release. Reach and release times depend on the arm speed through the calibrated
// time model; every attempt takes the full cycle, as in Table 4's averages over ten plants.
class BroccoliPicker final {
 public:
  struct Spec {
    std::string name;
    engine::Speed arm_speed = engine::units::m_per_s(3.4);
    BroccoliCalibration::TimeModel time_model = BroccoliCalibration::TimeModel::table;
    bool allow_extrapolation = false;
    engine::LengthDistribution diameter = BroccoliCrop::paper_diameters();
    // The laboratory's failure probabilities times this in the field (an assumption).
    double field_failure_factor = 1.0;
    // The arm's failure modes (`breakdowns`, `[[component.failure_mode]]`); none: it does not
    // fail.
    std::vector<BreakdownSpec> arm_breakdowns = {};
    // The spec as a component of a line (LineSpec::components).
    operator ComponentSpecPtr() const;
  };
  // Builds a Workcell from describe(spec) with the replication's calibration.
  static const ComponentKind& kind();

  struct Activity {
    static constexpr const char* reach = "reach";
    static constexpr const char* cut = "clamp and cut";
    static constexpr const char* release = "release to basket";
  };

  // Reach, clamp-and-cut and release times of a specification, from a calibration (the
  // fitted one unless given).
  struct Segments {
    double reach, pick, release;
    double total() const { return reach + pick + release; }
  };
  static Segments segments_of(const Spec& spec);
  static Segments segments_of(const Spec& spec, const BroccoliCalibration& calibration);
  // Whether the arm speed lies outside the measured range (allowed by allow_extrapolation).
  static bool extrapolated(const Spec& spec);
  // The machine as a workcell description: one arm that reaches (taking the plant), clamps and
  // cuts (its outcome) and releases to the basket (delivering a picked head). Throws
  // std::invalid_argument for a spec with problems.
  static WorkcellSpec describe(const Spec& spec);
  static WorkcellSpec describe(const Spec& spec, const BroccoliCalibration& calibration);
  static std::vector<std::pair<std::string, std::string>> problems(const Spec& spec);
};

inline BroccoliPicker::Spec::operator ComponentSpecPtr() const {
  return make_spec<BroccoliPicker>(*this);
}

}  // namespace cropline::models
