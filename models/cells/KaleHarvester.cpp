#include "models/cells/KaleHarvester.hpp"

#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "models/calibration/Fitted.hpp"
#include "models/equipment/MachineState.hpp"

namespace cropline::models {
namespace {

constexpr double kDeg = std::numbers::pi / 180;
constexpr double kJointLimitDegS = 300;  // the kale paper's arm
constexpr double kPaperTime = 3.0, kPaperFingerSpeed = 50;

}  // namespace

JointArm KaleHarvester::arm_for(const Spec& s, double override) {
  const AxisLimits joint{override * kJointLimitDegS * kDeg, 5 * kJointLimitDegS * kDeg};
  const AxisLimits z{override * 0.5, 2.0};
  return JointArm(s.link1, s.link2, {joint, joint, z});
}

KaleHarvester::Segments KaleHarvester::segments_at(const Spec& spec, double override,
                                                   double finger_speed) {
  const JointArm arm = arm_for(spec, override);
  const Eigen::Vector3d grasp = spec.grasp_point;
  const Eigen::Vector3d beside = grasp - Eigen::Vector3d(0, spec.approach, 0);
  const Eigen::Vector3d lifted = grasp + Eigen::Vector3d(0, 0, spec.draw_out);
  const double fingers = spec.finger_rotation_deg / finger_speed;
  return {arm.move_time(beside, grasp),           fingers, arm.move_time(grasp, lifted),
          arm.move_time(lifted, spec.belt_point), fingers, arm.move_time(spec.belt_point, beside)};
}

KaleHarvester::Segments KaleHarvester::segments_of(const Spec& spec) {
  const double override = spec.speed_override ? *spec.speed_override : calibrate_override(spec);
  return segments_at(spec, override, spec.crop.finger_speed_deg_s);
}

std::string KaleHarvester::arm_name(const Spec& spec, std::size_t arm) {
  return spec.arms == 1 ? spec.name : fmt::format("{}/arm{}", spec.name, arm + 1);
}

double KaleHarvester::calibrate_override(const Spec& spec) {
  // Bisection: the three segments shrink monotonically as the arm gets faster.
  auto time_at = [&](double override) {
    const Segments seg = segments_at(spec, override, kPaperFingerSpeed);
    return seg.reach_in + seg.grasp + seg.draw_out;
  };
  if (time_at(1.0) > kPaperTime) {
    throw std::invalid_argument(fmt::format(
        "kale harvester '{}': even at full speed reach-in, grasp and draw-out take {:.2f} s, "
        "more than the paper's 3 s",
        spec.name, time_at(1.0)));
  }
  double lo = 1e-3, hi = 1.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (time_at(mid) > kPaperTime ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

KaleHarvester::KaleHarvester(engine::Simulation& sim, Spec spec, FlowStats& flow)
    : CropCell(sim, spec.name, flow),
      spec_(std::move(spec)),
      override_(spec_.speed_override ? *spec_.speed_override : calibrate_override(spec_)),
      crop_(spec_.crop, calibration_for<KaleCalibration>(sim, spec_.parameter_uncertainty, "kale")),
      head_({spec_.name, spec_.grippers, KaleCrop::kHolePitchM,
             engine::Time::seconds(spec_.finger_rotation_deg / spec_.crop.finger_speed_deg_s),
             engine::Time::seconds(spec_.finger_rotation_deg / spec_.crop.finger_speed_deg_s),
             spec_.policy, spec_.max_retries, engine::Time::zero()}),
      plants_(sim.random_stream(spec_.name + "/plants")),
      grabs_(sim.random_stream(spec_.name + "/grabs")),
      drawn_(sim, spec_.name + "/drawn") {
  if (!(override_ > 0 && override_ <= 1)) {
    throw std::invalid_argument(
        fmt::format("kale harvester '{}': arm speed must be in (0, 100 %]", spec_.name));
  }
  if (spec_.arms == 0) {
    throw std::invalid_argument(
        fmt::format("kale harvester '{}' needs at least one arm", spec_.name));
  }
  if (!(spec_.pipeline_index_s >= 0)) {
    throw std::invalid_argument(
        fmt::format("kale harvester '{}': the pipeline index time is negative", spec_.name));
  }
  for (std::size_t a = 0; a < spec_.arms; ++a) {
    indexed_.push_back(std::make_unique<engine::Store<int>>(sim, arm_name(spec_, a) + "/indexed"));
    turn_.push_back(std::make_unique<engine::Store<int>>(sim, arm_name(spec_, a) + "/turn"));
  }
  std::vector<std::string> kinds;
  for (const char* k : KaleCalibration::kFailureKinds) kinds.emplace_back(k);
  declare_failures(kinds);
}

engine::Process KaleHarvester::run() {
  for (std::size_t a = 0; a < spec_.arms; ++a) {
    arms_.push_back(arm(a));
    sim_.start(arms_.back(), arm_name(spec_, a));
  }
  const engine::Time index = engine::Time::seconds(spec_.pipeline_index_s);
  const std::string pipeline = spec_.name + "/pipeline";
  for (std::uint64_t cycle = 0;; ++cycle) {
    for (std::size_t a = 0; a < spec_.arms; ++a) (void)co_await drawn_.get();
    const engine::Time t0 = sim_.now();
    co_await sim_.delay(index);
    trace(pipeline, t0, "index", cycle);
    for (std::size_t a = 0; a < spec_.arms; ++a) co_await indexed_[a]->put(1);
  }
}

engine::Process KaleHarvester::arm(std::size_t index) {
  const Segments seg = segments();
  const std::string who = arm_name(spec_, index);
  // The cell's machine state follows the first arm.
  auto state = [&](std::size_t s) {
    if (index == 0) set_state(s);
  };
  using engine::Time;
  if (index == 0) co_await turn_[0]->put(1);
  for (std::uint64_t cycle = 0;; ++cycle) {
    if (cycle > 0) (void)co_await indexed_[index]->get();  // the pipeline is in place at first
    // K neighbouring holes come under the head together.
    std::vector<Item> batch;
    for (std::size_t k = 0; k < spec_.grippers; ++k) {
      if (index == 0) {
        batch.push_back(co_await take());
      } else {
        batch.push_back(co_await in_->get());
      }
    }
    std::vector<KaleCrop::Plant> plants;
    for (std::size_t k = 0; k < batch.size(); ++k) plants.push_back(crop_.draw(plants_));

    state(MachineState::busy);
    Time t0 = sim_.now();
    co_await sim_.delay(Time::seconds(seg.reach_in));
    trace(who, t0, "reach in", batch.front().id);
    t0 = sim_.now();
    const GripperHead::Grasp g = head_.grasp(
        batch.size(),
        [&](std::size_t k, std::size_t, engine::RandomStream& rng) -> std::size_t {
          if (spec_.ideal) return 0;
          return crop_.grab(plants[k], rng);
        },
        grabs_);
    co_await sim_.delay(g.duration);
    trace(who, t0, "grasp", batch.front().id);
    t0 = sim_.now();
    co_await sim_.delay(Time::seconds(seg.draw_out));
    trace(who, t0, "draw out", batch.front().id);
    co_await drawn_.put(1);
    t0 = sim_.now();
    co_await sim_.delay(Time::seconds(seg.swing));
    trace(who, t0, "swing to belt", batch.front().id);
    t0 = sim_.now();
    co_await sim_.delay(Time::seconds(seg.release));
    trace(who, t0, "release", batch.front().id);

    // Good kale drop onto the belt in the arms' turn; the arm waits while the belt has no room.
    state(MachineState::blocked);
    (void)co_await turn_[index]->get();
    for (std::size_t k = 0; k < batch.size(); ++k) {
      count_attempt();
      if (g.outcome[k] == 0) {
        count_good();
        co_await out_->put(batch[k]);
      } else {
        count_failure(KaleCalibration::kFailureKinds[g.outcome[k] - 1]);
      }
    }
    co_await turn_[(index + 1) % spec_.arms]->put(1);
    state(MachineState::busy);
    t0 = sim_.now();
    co_await sim_.delay(Time::seconds(seg.back));
    trace(who, t0, "return", batch.front().id);
  }
}

}  // namespace cropline::models
