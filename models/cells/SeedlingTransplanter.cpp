#include "models/cells/SeedlingTransplanter.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "models/equipment/MachineState.hpp"

namespace cropline::models {
namespace {

const SeedlingCalibration& fitted() {
  static const SeedlingCalibration c = SeedlingCalibration::fit();
  return c;
}

SeedlingCalibration calibration_for(engine::Simulation& sim, bool uncertain) {
  if (!uncertain) return fitted();
  engine::RandomStream rng(sim.seed(), sim.replication(), "parameters/seedling");
  return fitted().draw(rng);
}

constexpr double kTrayWidthM = 0.280;

Eigen::VectorXd at(double x, double y) {
  Eigen::VectorXd p(2);
  p << x, y;
  return p;
}

}  // namespace

SeedlingTransplanter::SeedlingTransplanter(engine::Simulation& sim, Spec spec, FlowStats& flow)
    : CropCell(sim, spec.name, flow),
      spec_(std::move(spec)),
      crop_(spec_.crop, calibration_for(sim, spec_.parameter_uncertainty)),
      gantry_(spec_.name, {spec_.x, spec_.y}),
      outcomes_(sim.random_stream(spec_.name + "/seedlings")) {
  if (!(spec_.crop.frequency_per_min > 0)) {
    throw std::invalid_argument(
        fmt::format("seedling transplanter '{}': frequency must be positive", spec_.name));
  }
  double slowest = 0;
  for (int c = 0; c < crop_.cells_per_row(); ++c) slowest = std::max(slowest, segments(c).total());
  if (slowest > period() + 1e-9) {
    throw std::invalid_argument(fmt::format(
        "seedling transplanter '{}': {} plants/min needs a cycle of {:.3f} s, but the gantry "
        "needs {:.3f} s a seedling",
        spec_.name, spec_.crop.frequency_per_min, period(), slowest));
  }
  std::vector<std::string> kinds;
  for (const char* m : SeedlingCalibration::kFailureModes) kinds.emplace_back(m);
  declare_failures(kinds);
  declare_quality("integrity_pct");
}

SeedlingTransplanter::Segments SeedlingTransplanter::segments(int col) const {
  const int n = crop_.cells_per_row();
  const double pitch = kTrayWidthM / n;
  const double x = (col + 0.5) * pitch;
  const double x_next = ((col + 1) % n + 0.5) * pitch;
  const double x_pot = kTrayWidthM + spec_.transfer_m;
  const double h = spec_.hover_m;
  Segments s{};
  s.approach_grasp = gantry_.move_time(at(x, h), at(x, -spec_.cell_depth_m)) + spec_.pin_time_s +
                     gantry_.move_time(at(x, -spec_.cell_depth_m), at(x, h));
  s.transfer = gantry_.move_time(at(x, h), at(x_pot, h));
  s.plant = gantry_.move_time(at(x_pot, h), at(x_pot, -spec_.pot_depth_m)) + spec_.pin_time_s +
            gantry_.move_time(at(x_pot, -spec_.pot_depth_m), at(x_pot, h));
  s.back = gantry_.move_time(at(x_pot, h), at(x_next, h));
  return s;
}

engine::Process SeedlingTransplanter::run() {
  using engine::Time;
  const Time period = Time::seconds(this->period());
  Time tray_ready, pots_ready;  // when the conveyors are in place again
  std::uint64_t grasped = 0, planted = 0;
  for (;;) {
    const Item item = co_await take();
    const Time cycle_start = sim_.now();
    const int col = static_cast<int>(grasped % static_cast<std::uint64_t>(crop_.cells_per_row()));
    const Segments seg = segments(col);
    set_state(MachineState::busy);
    if (sim_.now() < tray_ready) co_await sim_.delay(tray_ready - sim_.now());
    Time t0 = sim_.now();
    co_await sim_.delay(Time::seconds(seg.approach_grasp));
    trace(t0, "approach and grasp", item.id);
    if (++grasped % static_cast<std::uint64_t>(crop_.cells_per_row()) == 0) {
      tray_ready = sim_.now() + Time::seconds(spec_.tray_index_s);
    }
    t0 = sim_.now();
    co_await sim_.delay(Time::seconds(seg.transfer));
    trace(t0, "transfer", item.id);
    if (sim_.now() < pots_ready) co_await sim_.delay(pots_ready - sim_.now());
    t0 = sim_.now();
    co_await sim_.delay(Time::seconds(seg.plant));
    trace(t0, "plant", item.id);
    if (++planted % static_cast<std::uint64_t>(spec_.destination_per_row) == 0) {
      pots_ready = sim_.now() + Time::seconds(spec_.pot_index_s);
    }
    const std::size_t outcome = crop_.transplant(outcomes_);
    count_attempt();
    record_quality("integrity_pct", crop_.integrity_pct());
    if (outcome == 0) {
      count_good();
      set_state(MachineState::blocked);
      co_await out_->put(item);
      set_state(MachineState::busy);
    } else {
      count_failure(SeedlingCalibration::kFailureModes[outcome - 1]);
    }
    t0 = sim_.now();
    co_await sim_.delay(Time::seconds(seg.back));
    trace(t0, "return", item.id);
    // The controller starts the next seedling one period after this one started.
    if (sim_.now() < cycle_start + period) {
      co_await sim_.delay(cycle_start + period - sim_.now());
    }
  }
}

}  // namespace cropline::models
