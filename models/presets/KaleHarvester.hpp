#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/Quantity.hpp"
#include "models/cells/WorkcellSpec.hpp"
#include "models/crops/KaleCrop.hpp"
#include "models/equipment/GripperHead.hpp"
#include "models/equipment/JointArm.hpp"
#include "models/line/ComponentKind.hpp"
#include "models/line/ComponentSpec.hpp"

namespace cropline::models {

// The kale paper's harvester, as a preset: the parameters a `kale_harvester` component takes,
// and the workcell description (describe) that the line builds and the scheduler analyses
// from them. One or more three-axis arms, each with K double-finger grabbing mechanisms at the
// 100 mm hole pitch, over one cultivation pipeline. A cycle of an arm: reach in from beside
// the pipe, close the fingers through 30 deg at the finger speed, draw the kale out upwards,
// swing to the belt conveyor, open the fingers, hand the kale to the belt, return beside the
// next holes. The pipeline indexes arms x K holes once every arm has drawn its kale out, and
// the arms wait for it before reaching in again. Arms hand over to the shared belt in turn,
// arm 1 first, so the order on the belt is fixed.
//
// The arm's programmed speed (a fraction of its 300 deg/s joint limit) is not in the paper.
// Unless the scenario gives it, it is calibrated here from the paper's one timing statement:
// reach-in + grasp + draw-out take about 3 s at 40..60 deg/s, taken as exactly 3 s at 50 deg/s.
class KaleHarvester final {
 public:
  struct Spec {
    std::string name;
    std::size_t grippers = 1;
    engine::Angle finger_rotation = engine::units::deg(30);
    KaleCrop::Spec crop;
    GripperHead::FailurePolicy policy = GripperHead::FailurePolicy::skip;
    std::size_t max_retries = 0;
    // A retry's failure probabilities are this times the first grasp's (1: independent), and
    // each retry round takes retry_time beyond closing the fingers again (assumptions).
    double retry_failure_factor = 1.0;
    engine::Time retry_time;
    std::optional<double> speed_override;  // share (0, 1] of the joint limits; none: calibrated
    std::size_t arms = 1;
    engine::Time pipeline_index;  // the pipeline advancing arms x K holes
    // Geometry in the arm's base frame; points in metres.
    engine::Length link1 = engine::units::m(0.5), link2 = engine::units::m(0.5);
    Eigen::Vector3d grasp_point{0.55, 0.35, -0.10};    // stalk of the middle hole
    engine::Length approach = engine::units::m(0.10);  // reach in from this far beside the pipe
    engine::Length draw_out = engine::units::m(0.15);  // lift
    Eigen::Vector3d belt_point{0.0, 0.6, 0.05};        // release over the belt
    // Each arm's failure modes (`breakdowns`, `[[component.failure_mode]]`); none: it does not
    // fail. Each arm draws its own failures.
    std::vector<BreakdownSpec> arm_breakdowns = {};
    // The spec as a component of a line (LineSpec::components).
    operator ComponentSpecPtr() const;
  };
  // Builds a Workcell from describe(spec).
  static const ComponentKind& kind();

  // The names of the activities the arms and the pipeline perform.
  struct Activity {
    static constexpr const char* reach_in = "reach in";
    static constexpr const char* grasp = "grasp";
    static constexpr const char* draw_out = "draw out";
    static constexpr const char* swing = "swing to belt";
    static constexpr const char* release = "release";
    static constexpr const char* back = "return";
    static constexpr const char* index = "index";
  };

  // Times of one cycle's segments at the arm speed (calibrated when the spec has none) and
  // the finger speed.
  struct Segments {
    double reach_in, grasp, draw_out, swing, release, back;
    double total() const { return reach_in + grasp + draw_out + swing + release + back; }
  };
  static Segments segments_of(const Spec& spec);
  // The override giving reach-in + grasp + draw-out = 3 s at 50 deg/s; nullopt when even
  // the full joint speed is too slow for that.
  static std::optional<double> calibrate_override(const Spec& spec);
  // The machine as a workcell description: per arm, reach in (taking K kale), grasp (their
  // outcomes, with the retries), draw out, swing to the belt, release, a hand-over in the
  // arms' turn when there are several, and return; the pipeline indexes once every arm has
  // drawn out and holds each arm's next reach. The moves are the arm's, between the places
  // beside, at and above the stalk and over the belt. Throws std::invalid_argument for a spec
  // with problems.
  static WorkcellSpec describe(const Spec& spec);
  // What the cell cannot run with, by the scenario key at fault; empty for a valid spec.
  static std::vector<std::pair<std::string, std::string>> problems(const Spec& spec);

 private:
  static Segments segments_at(const Spec& spec, double override, double finger_speed);
  static JointArm arm_for(const Spec& spec, double override);
};

inline KaleHarvester::Spec::operator ComponentSpecPtr() const {
  return make_spec<KaleHarvester>(*this);
}

}  // namespace cropline::models
