#include "models/cells/BroccoliPicker.hpp"

#include <boost/math/distributions/beta.hpp>

#include "models/calibration/Fitted.hpp"
#include "models/equipment/MachineState.hpp"

namespace cropline::models {
namespace {

BroccoliPicker::Parameters parameters(engine::Simulation& sim, bool uncertain) {
  if (!uncertain) return {fitted<BroccoliCalibration>(), 0.0};
  engine::RandomStream rng(sim.seed(), sim.replication(), "parameters/broccoli");
  BroccoliCalibration c = fitted<BroccoliCalibration>().draw(rng);
  const boost::math::beta_distribution<> damage(0.5, BroccoliCrop::kLosslessTrials + 0.5);
  return {std::move(c), boost::math::quantile(damage, rng.uniform_open01())};
}

}  // namespace

BroccoliPicker::BroccoliPicker(engine::Simulation& sim, Spec spec, FlowStats& flow)
    : BroccoliPicker(sim, spec, flow, parameters(sim, spec.parameter_uncertainty)) {}

BroccoliPicker::BroccoliPicker(engine::Simulation& sim, Spec spec, FlowStats& flow,
                               Parameters drawn)
    : CropCell(sim, spec.name, flow),
      spec_(std::move(spec)),
      calibration_(std::move(drawn.calibration)),
      crop_(spec_.diameter_mm, calibration_, drawn.damage),
      reach_(calibration_.reach_time(spec_.arm_speed_m_s, spec_.time_model,
                                     spec_.allow_extrapolation)),
      pick_(calibration_.pick_time()),
      release_(calibration_.release_time(spec_.arm_speed_m_s, spec_.time_model,
                                         spec_.allow_extrapolation)),
      plants_(sim.random_stream(spec_.name + "/plants")),
      picks_(sim.random_stream(spec_.name + "/picks")) {
  declare_failures({"not_picked", "refused_too_wide"});
  declare_quality("height_over_12cm");
  declare_quality("lossless");
}

BroccoliPicker::Segments BroccoliPicker::segments_of(const Spec& spec) {
  const BroccoliCalibration& c = fitted<BroccoliCalibration>();
  return {c.reach_time(spec.arm_speed_m_s, spec.time_model, spec.allow_extrapolation),
          c.pick_time(),
          c.release_time(spec.arm_speed_m_s, spec.time_model, spec.allow_extrapolation)};
}

bool BroccoliPicker::extrapolated() const {
  return spec_.arm_speed_m_s < calibration_.min_speed() - 1e-12 ||
         spec_.arm_speed_m_s > calibration_.max_speed() + 1e-12;
}

engine::Process BroccoliPicker::run() {
  using engine::Time;
  for (;;) {
    const Item item = co_await take();
    const BroccoliCrop::Plant plant = crop_.draw(plants_);
    set_state(MachineState::busy);
    Time t0 = sim_.now();
    co_await sim_.delay(Time::seconds(reach_));
    trace(t0, "reach", item.id);
    t0 = sim_.now();
    BroccoliCrop::Pick p = crop_.pick(plant, picks_);
    if (spec_.ideal) p = {BroccoliCrop::picked, p.height_over_12cm, false};
    co_await sim_.delay(Time::seconds(pick_));
    trace(t0, "clamp and cut", item.id);
    t0 = sim_.now();
    co_await sim_.delay(Time::seconds(release_));
    trace(t0, "release to basket", item.id);
    count_attempt();
    if (p.outcome == BroccoliCrop::picked) {
      count_good();
      record_quality("height_over_12cm", p.height_over_12cm ? 1.0 : 0.0);
      record_quality("lossless", p.damaged ? 0.0 : 1.0);
      set_state(MachineState::blocked);
      co_await out_->put(item);
    } else {
      count_failure(p.outcome == BroccoliCrop::not_picked ? "not_picked" : "refused_too_wide");
    }
  }
}

}  // namespace cropline::models
