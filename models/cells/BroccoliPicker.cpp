#include "models/cells/BroccoliPicker.hpp"

#include <array>
#include <stdexcept>

#include <fmt/format.h>

#include "models/calibration/Fitted.hpp"
#include "models/equipment/MachineState.hpp"
#include "models/line/LineSpec.hpp"
#include "models/line/ParameterReader.hpp"

namespace cropline::models {
namespace {

using Need = ParameterReader::Need;
using engine::Dimension;

// In the order of BroccoliCrop's outcomes after `picked`, and of the quality outcomes.
constexpr std::array<const char*, 3> kFailures = {"not_picked", "cut_too_low", "refused_too_wide"};
constexpr std::array<const char*, 1> kQuality = {"lossless"};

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
  return std::make_unique<BroccoliPicker>(c, *LineSpec::get<BroccoliPicker>(spec));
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

BroccoliPicker::BroccoliPicker(LineContext& context, Spec spec)
    : CropCell(context, spec.name),
      spec_(std::move(spec)),
      calibration_(context.parameters.broccoli()),
      crop_(spec_.diameter.in(1000), calibration_, context.parameters.broccoli_damage(),
            spec_.field_failure_factor),
      reach_(calibration_.reach_time(spec_.arm_speed.m_per_s(), spec_.time_model,
                                     spec_.allow_extrapolation)),
      pick_(calibration_.pick_time()),
      release_(calibration_.release_time(spec_.arm_speed.m_per_s(), spec_.time_model,
                                         spec_.allow_extrapolation)),
      plants_(sim_.random_stream(spec_.name + "/plants")),
      picks_(sim_.random_stream(spec_.name + "/picks")) {
  declare_failures(kFailures);
  declare_quality(kQuality);
}

BroccoliPicker::Segments BroccoliPicker::segments_of(const Spec& spec) {
  const BroccoliCalibration& c = fitted<BroccoliCalibration>();
  const double v = spec.arm_speed.m_per_s();
  return {c.reach_time(v, spec.time_model, spec.allow_extrapolation), c.pick_time(),
          c.release_time(v, spec.time_model, spec.allow_extrapolation)};
}

bool BroccoliPicker::extrapolated() const {
  const double v = spec_.arm_speed.m_per_s();
  return v < calibration_.min_speed() - 1e-12 || v > calibration_.max_speed() + 1e-12;
}

engine::Process BroccoliPicker::run() {
  using engine::Time;
  for (;;) {
    const Item item = co_await take();
    const BroccoliCrop::Plant plant = crop_.draw(plants_);
    set_state(MachineState::busy);
    Time t0 = sim_.now();
    co_await sim_.delay(Time::seconds(reach_));
    trace(t0, Activity::reach, item.id);
    t0 = sim_.now();
    BroccoliCrop::Pick p = crop_.pick(plant, picks_);
    if (ideal_) p = {BroccoliCrop::picked, false};
    co_await sim_.delay(Time::seconds(pick_));
    trace(t0, Activity::cut, item.id);
    t0 = sim_.now();
    co_await sim_.delay(Time::seconds(release_));
    trace(t0, Activity::release, item.id);
    count_attempt();
    if (p.outcome == BroccoliCrop::picked) {
      count_good();
      record_quality(0, p.damaged ? 0.0 : 1.0);
      set_state(MachineState::blocked);
      co_await out_->put(item);
    } else {
      count_failure(p.outcome - 1);
    }
  }
}

}  // namespace cropline::models
