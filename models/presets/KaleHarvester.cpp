#include "models/presets/KaleHarvester.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "models/cells/Workcell.hpp"
#include "models/line/Limits.hpp"
#include "models/line/LineSpec.hpp"
#include "models/line/ParameterReader.hpp"

namespace cropline::models {
namespace {

using Need = ParameterReader::Need;
using Bound = ParameterReader::Bound;
using engine::Dimension;

constexpr double kDeg = std::numbers::pi / 180;
constexpr double kJointLimitDegS = 300;  // the kale paper's arm
constexpr double kPaperTime = 3.0, kPaperFingerSpeed = 50;

ComponentSpecPtr read_kale_harvester(std::string name, ParameterReader& r) {
  KaleHarvester::Spec k;
  k.name = std::move(name);
  k.crop = KaleCrop::mature_greenhouse();
  if (auto n = r.integer("grippers", Need::optional, 1, Limits::kGrippers)) {
    k.grippers = std::size_t(*n);
  }
  if (auto n = r.integer("arms", Need::optional, 1, Limits::kArms)) k.arms = std::size_t(*n);
  if (auto t = r.time("pipeline_index_time", Need::optional, Bound::non_negative)) {
    k.pipeline_index = *t;
  }
  if (auto w = r.quantity<Dimension::angular_speed>("finger_speed", Need::required)) {
    k.crop.finger_speed = *w;
  }
  if (auto a = r.quantity<Dimension::angle>("finger_rotation", Need::optional)) {
    k.finger_rotation = *a;
  }
  if (r.has("arm_speed") && r.string_if_any("arm_speed") != "calibrated") {
    if (auto f = r.quantity<Dimension::ratio>("arm_speed", Need::required)) {
      k.speed_override = f->canonical();
    }
  }
  const auto policy = r.choice("failure_policy", {"skip", "retry"}, Need::optional);
  if (policy == "retry") k.policy = GripperHead::FailurePolicy::retry;
  if (auto n = r.integer("max_retries", Need::optional, 0, Limits::kRetries)) {
    k.max_retries = std::size_t(*n);
  }
  if (auto f = r.number_between("retry_failure_factor", Need::optional, 0, 100)) {
    k.retry_failure_factor = *f;
  }
  if (auto t = r.time("retry_time", Need::optional, Bound::non_negative)) k.retry_time = *t;
  if (auto w = r.numbers("inclination_weights", Need::optional, 0)) {
    if (w->size() != 4) {
      r.error("inclination_weights",
              fmt::format("'inclination_weights' of {} needs 4 weights (30-45, 45-60, 60-75, "
                          "75-90 deg), found {}",
                          r.context(), w->size()));
    } else {
      for (std::size_t i = 0; i < 4; ++i) k.crop.inclination_weights[i] = (*w)[i];
    }
  }
  if (auto d = r.distribution<Dimension::length>("stalk_diameter", Need::optional)) {
    k.crop.stalk_diameter = *d;
  }
  if (auto m = r.distribution<Dimension::mass>("mass", Need::optional)) k.crop.mass = *m;
  k.crop.allow_extrapolation = r.boolean("allow_extrapolation", Need::optional).value_or(false);
  // The arm's geometry (an assumption: the paper gives the reach, not the layout).
  if (auto l = r.quantity<Dimension::length>("link1", Need::optional)) k.link1 = *l;
  if (auto l = r.quantity<Dimension::length>("link2", Need::optional)) k.link2 = *l;
  if (auto p = r.point("grasp_point", Need::optional)) k.grasp_point = {(*p)[0], (*p)[1], (*p)[2]};
  if (auto p = r.point("belt_point", Need::optional)) k.belt_point = {(*p)[0], (*p)[1], (*p)[2]};
  if (auto l = r.quantity<Dimension::length>("approach", Need::optional, Bound::non_negative)) {
    k.approach = *l;
  }
  if (auto l = r.quantity<Dimension::length>("draw_out", Need::optional, Bound::non_negative)) {
    k.draw_out = *l;
  }
  k.arm_breakdowns = BreakdownSpec::read_modes(r, "the arms of " + r.context());
  if (r.failed()) return nullptr;
  for (const auto& [key, message] : KaleHarvester::problems(k)) r.error(key, message);
  if (r.failed()) return nullptr;
  if (k.crop.allow_extrapolation && !KaleCrop::measured(k.crop.finger_speed)) {
    r.warn(fmt::format(
        "kale_harvester '{}': finger speed {} deg/s is outside the measured {}..{} deg/s "
        "(extrapolated)",
        k.name, k.crop.finger_speed.deg_per_s(), KaleCalibration::kSpeedLevels.front(),
        KaleCalibration::kSpeedLevels.back()));
  }
  return make_spec<KaleHarvester>(std::move(k));
}

std::unique_ptr<LineComponent> build_kale_harvester(const ComponentSpec& spec, LineContext& c) {
  return std::make_unique<Workcell>(c,
                                    KaleHarvester::describe(*LineSpec::get<KaleHarvester>(spec)));
}

}  // namespace

const ComponentKind& KaleHarvester::kind() {
  static const ComponentKind k{
      "kale_harvester",
      "the kale paper's harvester: three-axis arms with K grabbing mechanisms over a "
      "cultivation pipeline",
      Role::machine, &read_kale_harvester, &build_kale_harvester};
  return k;
}

JointArm KaleHarvester::arm_for(const Spec& s, double override) {
  // As describe() gives the arm's kinematics: the same products, so the same times to the bit.
  const AxisLimits joint{(override * kJointLimitDegS) * kDeg, (5 * kJointLimitDegS) * kDeg};
  const AxisLimits z{override * 0.5, 2.0};
  return JointArm(s.link1.m(), s.link2.m(), {joint, joint, z});
}

KaleHarvester::Segments KaleHarvester::segments_at(const Spec& spec, double override,
                                                   double finger_speed) {
  const JointArm arm = arm_for(spec, override);
  const Eigen::Vector3d grasp = spec.grasp_point;
  const Eigen::Vector3d beside = grasp - Eigen::Vector3d(0, spec.approach.m(), 0);
  const Eigen::Vector3d lifted = grasp + Eigen::Vector3d(0, 0, spec.draw_out.m());
  const double fingers = spec.finger_rotation.deg() / finger_speed;
  return {arm.move_time(beside, grasp),           fingers, arm.move_time(grasp, lifted),
          arm.move_time(lifted, spec.belt_point), fingers, arm.move_time(spec.belt_point, beside)};
}

KaleHarvester::Segments KaleHarvester::segments_of(const Spec& spec) {
  const double override =
      spec.speed_override ? *spec.speed_override : calibrate_override(spec).value_or(1.0);
  return segments_at(spec, override, spec.crop.finger_speed.deg_per_s());
}

std::optional<double> KaleHarvester::calibrate_override(const Spec& spec) {
  // Bisection: the three segments shrink monotonically as the arm gets faster.
  auto time_at = [&](double override) {
    const Segments seg = segments_at(spec, override, kPaperFingerSpeed);
    return seg.reach_in + seg.grasp + seg.draw_out;
  };
  if (time_at(1.0) > kPaperTime) return std::nullopt;
  double lo = 1e-3, hi = 1.0;
  // Until the interval is two neighbouring doubles (about 55 steps), after which a step would
  // change neither end.
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (time_at(mid) > kPaperTime ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

WorkcellSpec KaleHarvester::describe(const Spec& spec) {
  using Op = WorkcellSpec::Operation;
  if (const auto p = problems(spec); !p.empty()) throw std::invalid_argument(p.front().second);
  const Segments seg = segments_of(spec);
  const auto k = static_cast<std::uint32_t>(spec.grippers);
  WorkcellSpec w;
  w.name = spec.name;
  const Eigen::Vector3d grasp = spec.grasp_point;
  const Eigen::Vector3d beside = grasp - Eigen::Vector3d(0, spec.approach.m(), 0);
  const Eigen::Vector3d lifted = grasp + Eigen::Vector3d(0, 0, spec.draw_out.m());
  constexpr std::size_t kBeside = 0, kStalk = 1, kLifted = 2, kBelt = 3;
  for (const auto& [name, p] : {std::pair{"beside the pipe", beside}, std::pair{"stalk", grasp},
                                std::pair{"lifted", lifted}, std::pair{"belt", spec.belt_point}}) {
    w.places.push_back({name, {p.x(), p.y(), p.z()}});
  }
  w.crop.kind = WorkcellSpec::Crop::Kind::kale;
  w.crop.kale = spec.crop;
  w.crop.retry_failure_factor = spec.retry_failure_factor;
  auto constant = [](double s) {
    return engine::TimeDistribution::canonical(engine::Distribution::constant(s));
  };
  const std::size_t pipeline = spec.arms;
  for (std::size_t a = 0; a < spec.arms; ++a) {
    w.resources.push_back(spec.arms == 1 ? "arm" : fmt::format("arm{}", a + 1));
  }
  w.resources.push_back("pipeline");
  w.breakdowns.resize(w.resources.size());
  for (std::size_t a = 0; a < spec.arms; ++a) w.breakdowns[a] = spec.arm_breakdowns;
  // Each arm as the joint arm that times its moves (arm_for), so that a description written
  // out moves its arms as the preset does.
  {
    const double override =
        spec.speed_override ? *spec.speed_override : calibrate_override(spec).value_or(1.0);
    WorkcellSpec::Kinematics arm;
    arm.kind = WorkcellSpec::Kinematics::Kind::joint_arm;
    arm.link1 = spec.link1.m();
    arm.link2 = spec.link2.m();
    arm.joint_speed_deg = override * kJointLimitDegS;
    arm.joint_acceleration_deg = 5 * kJointLimitDegS;
    arm.vertical_speed = override * 0.5;
    arm.vertical_acceleration = 2.0;
    w.kinematics.assign(w.resources.size(), std::nullopt);
    for (std::size_t a = 0; a < spec.arms; ++a) w.kinematics[a] = arm;
  }
  // Each arm's operations, then the pipeline's index; `first` is each arm's reach in.
  std::vector<std::size_t> first, drawn, handed;
  for (std::size_t a = 0; a < spec.arms; ++a) {
    auto add = [&](const char* name, double seconds,
                   std::optional<std::array<std::size_t, 2>> move) {
      Op op;
      op.name = spec.arms == 1 ? name : fmt::format("{} {}", name, a + 1);
      op.resource = a;
      op.duration = constant(seconds);
      op.items = k;
      op.move = move;
      w.operations.push_back(std::move(op));
      return w.operations.size() - 1;
    };
    first.push_back(
        add(Activity::reach_in, seg.reach_in, std::array<std::size_t, 2>{kBeside, kStalk}));
    w.operations.back().takes = true;
    add(Activity::grasp, seg.grasp, std::nullopt);
    w.operations.back().outcome = true;
    if (spec.policy == GripperHead::FailurePolicy::retry) {
      w.operations.back().retries = static_cast<std::uint32_t>(spec.max_retries);
      w.operations.back().retry_time = spec.retry_time;
    }
    drawn.push_back(
        add(Activity::draw_out, seg.draw_out, std::array<std::size_t, 2>{kStalk, kLifted}));
    add(Activity::swing, seg.swing, std::array<std::size_t, 2>{kLifted, kBelt});
    add(Activity::release, seg.release, std::nullopt);
    if (spec.arms > 1) {
      // Several arms hand their kale to the one belt in turn, arm 1 first.
      handed.push_back(add("hand over", 0, std::nullopt));
    }
    w.operations.back().delivers = true;
    add(Activity::back, seg.back, std::array<std::size_t, 2>{kBelt, kBeside});
  }
  for (std::size_t a = 0; a < handed.size(); ++a) {
    if (a == 0) {
      w.operations[handed[0]].after.push_back({handed.back(), 1});
    } else {
      w.operations[handed[a]].after.push_back({handed[a - 1], 0});
    }
  }
  Op index;
  index.name = Activity::index;
  index.resource = pipeline;
  index.duration = constant(spec.pipeline_index.to_seconds());
  for (const std::size_t d : drawn) index.after.push_back({d, 0});
  w.operations.push_back(std::move(index));
  for (const std::size_t f : first) w.operations[f].after.push_back({w.operations.size() - 1, 1});
  return w;
}

std::vector<std::pair<std::string, std::string>> KaleHarvester::problems(const Spec& spec) {
  std::vector<std::pair<std::string, std::string>> out;
  // Every point of the cycle within the arm's horizontal reach, before any move is timed.
  const double outer = spec.link1.m() + spec.link2.m();
  const double inner = std::abs(spec.link1.m() - spec.link2.m());
  const Eigen::Vector3d grasp = spec.grasp_point;
  const std::pair<const char*, Eigen::Vector3d> points[] = {
      {"grasp_point", grasp},
      {"approach", grasp - Eigen::Vector3d(0, spec.approach.m(), 0)},
      {"draw_out", grasp + Eigen::Vector3d(0, 0, spec.draw_out.m())},
      {"belt_point", spec.belt_point}};
  for (const auto& [key, p] : points) {
    const double r = std::hypot(p.x(), p.y());
    if (r > outer + 1e-12 || r < inner - 1e-12) {
      out.emplace_back(key,
                       fmt::format("kale harvester '{}': the {} ({:.3f}, {:.3f}, {:.3f}) m "
                                   "is {:.3f} m from the arm's axis, outside its reach of "
                                   "{:.3f} to {:.3f} m",
                                   spec.name,
                                   std::string_view(key) == "approach"   ? "point beside the pipe"
                                   : std::string_view(key) == "draw_out" ? "lifted point"
                                                                         : key,
                                   p.x(), p.y(), p.z(), r, inner, outer));
      // The points beside and above follow the stalk's: one error for it is enough.
      if (std::string_view(key) == "grasp_point") break;
    }
  }
  if (!out.empty()) return out;
  if (spec.speed_override && !(*spec.speed_override > 0 && *spec.speed_override <= 1)) {
    out.emplace_back("arm_speed",
                     fmt::format("'arm_speed' of kale_harvester '{}' is a share of the arm's 300 "
                                 "deg/s and cannot exceed 100 %",
                                 spec.name));
  }
  if (!spec.speed_override && !calibrate_override(spec)) {
    const Segments full = segments_at(spec, 1.0, kPaperFingerSpeed);
    out.emplace_back(
        "arm_speed",
        fmt::format("kale harvester '{}': even at full speed reach-in, grasp and draw-out take "
                    "{:.2f} s, more than the paper's 3 s",
                    spec.name, full.reach_in + full.grasp + full.draw_out));
  }
  if (spec.grippers == 0) {
    out.emplace_back("grippers", fmt::format("kale harvester '{}' needs at least one grabbing "
                                             "mechanism",
                                             spec.name));
  }
  if (spec.arms == 0) {
    out.emplace_back("arms", fmt::format("kale harvester '{}' needs at least one arm", spec.name));
  }
  if (spec.pipeline_index < engine::Time::zero()) {
    out.emplace_back(
        "pipeline_index_time",
        fmt::format("kale harvester '{}': the pipeline index time is negative", spec.name));
  }
  for (auto& [key, message] : KaleCrop::problems(spec.crop)) {
    out.emplace_back(key, fmt::format("kale_harvester '{}': {}", spec.name, message));
  }
  return out;
}

}  // namespace cropline::models
