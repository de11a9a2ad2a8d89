#include "models/presets/BroccoliPicker.hpp"

#include <array>
#include <stdexcept>

#include <fmt/format.h>

#include "models/calibration/Fitted.hpp"
#include "models/cells/Workcell.hpp"
#include "models/line/LineSpec.hpp"
#include "models/line/ParameterReader.hpp"

namespace cropline::models {
namespace {

using Need = ParameterReader::Need;
using engine::Dimension;

ComponentSpecPtr read_broccoli_picker(std::string name, ParameterReader& r) {
  BroccoliPicker::Spec b;
  b.name = std::move(name);
  if (auto v = r.quantity<Dimension::speed>("arm_speed", Need::required)) b.arm_speed = *v;
  if (r.choice("time_model", {"table", "fit"}, Need::optional) == "fit") {
    b.time_model = BroccoliCalibration::TimeModel::fit;
  }
  b.allow_extrapolation = r.boolean("allow_extrapolation", Need::optional).value_or(false);
  if (auto d = r.distribution<Dimension::length>("ball_diameter", Need::optional)) {
    b.diameter = *d;
  }
  if (auto f = r.number_between("field_failure_factor", Need::optional, 0, 100)) {
    b.field_failure_factor = *f;
  }
  b.arm_breakdowns = BreakdownSpec::read_modes(r, "the arm of " + r.context());
  if (r.failed()) return nullptr;
  for (const auto& [key, message] : BroccoliPicker::problems(b)) r.error(key, message);
  if (r.failed()) return nullptr;
  const auto& cal = fitted<BroccoliCalibration>();
  const double v = b.arm_speed.m_per_s();
  if (v < cal.min_speed() - 1e-12 || v > cal.max_speed() + 1e-12) {
    r.warn(
        fmt::format("broccoli_picker '{}': arm speed {} m/s is outside the measured {}..{} m/s "
                    "(extrapolated with the a + b/v fit)",
                    b.name, v, cal.min_speed(), cal.max_speed()));
  }
  return make_spec<BroccoliPicker>(std::move(b));
}

std::unique_ptr<LineComponent> build_broccoli_picker(const ComponentSpec& spec, LineContext& c) {
  return std::make_unique<Workcell>(
      c, BroccoliPicker::describe(*LineSpec::get<BroccoliPicker>(spec), c.parameters.broccoli()));
}

}  // namespace

const ComponentKind& BroccoliPicker::kind() {
  static const ComponentKind k{
      "broccoli_picker",
      "the broccoli paper's picker: a six-axis arm with the clamp-and-cut manipulator over a "
      "ridge",
      Role::machine, &read_broccoli_picker, &build_broccoli_picker};
  return k;
}

std::vector<std::pair<std::string, std::string>> BroccoliPicker::problems(const Spec& spec) {
  std::vector<std::pair<std::string, std::string>> out;
  const auto& cal = fitted<BroccoliCalibration>();
  const std::string who = fmt::format("broccoli_picker '{}'", spec.name);
  if (auto p =
          cal.speed_problem(spec.arm_speed.m_per_s(), spec.time_model, spec.allow_extrapolation)) {
    out.emplace_back("arm_speed", fmt::format("{}: {}", who, *p));
  }
  if (auto p = BroccoliCrop::diameter_problem(spec.diameter.in(1000), cal)) {
    out.emplace_back("ball_diameter", fmt::format("{}: {}", who, *p));
  }
  return out;
}

BroccoliPicker::Segments BroccoliPicker::segments_of(const Spec& spec) {
  return segments_of(spec, fitted<BroccoliCalibration>());
}

BroccoliPicker::Segments BroccoliPicker::segments_of(const Spec& spec,
                                                     const BroccoliCalibration& c) {
  const double v = spec.arm_speed.m_per_s();
  return {c.reach_time(v, spec.time_model, spec.allow_extrapolation), c.pick_time(),
          c.release_time(v, spec.time_model, spec.allow_extrapolation)};
}

bool BroccoliPicker::extrapolated(const Spec& spec) {
  const auto& c = fitted<BroccoliCalibration>();
  const double v = spec.arm_speed.m_per_s();
  return v < c.min_speed() - 1e-12 || v > c.max_speed() + 1e-12;
}

WorkcellSpec BroccoliPicker::describe(const Spec& spec) {
  return describe(spec, fitted<BroccoliCalibration>());
}

WorkcellSpec BroccoliPicker::describe(const Spec& spec, const BroccoliCalibration& calibration) {
  if (const auto p = problems(spec); !p.empty()) throw std::invalid_argument(p.front().second);
  const Segments seg = segments_of(spec, calibration);
  WorkcellSpec w;
  w.name = spec.name;
  w.resources = {"arm"};
  w.breakdowns = {spec.arm_breakdowns};
  w.crop.kind = WorkcellSpec::Crop::Kind::broccoli;
  w.crop.ball_diameter = spec.diameter;
  w.crop.field_failure_factor = spec.field_failure_factor;
  auto add = [&](const char* name, double seconds) {
    WorkcellSpec::Operation op;
    op.name = name;
    op.resource = 0;
    op.duration = engine::TimeDistribution::canonical(engine::Distribution::constant(seconds));
    w.operations.push_back(std::move(op));
    return &w.operations.back();
  };
  // Where a replay draws the arm: over the plant and over the basket beside the ridge. The
  // paper gives no layout and the times are its time model's, so these points time nothing.
  w.places = {{"over the plant", {0.0, 0.0, 0.0}}, {"over the basket", {0.4, 0.6, 0.0}}};
  add(Activity::reach, seg.reach)->takes = true;
  w.operations.back().move = std::array<std::size_t, 2>{1, 0};
  add(Activity::cut, seg.pick)->outcome = true;
  add(Activity::release, seg.release)->delivers = true;
  w.operations.back().move = std::array<std::size_t, 2>{0, 1};
  return w;
}

}  // namespace cropline::models
