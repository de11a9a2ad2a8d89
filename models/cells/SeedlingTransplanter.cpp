#include "models/cells/SeedlingTransplanter.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "models/calibration/Fitted.hpp"
#include "models/equipment/MachineState.hpp"

namespace cropline::models {
namespace {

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
      crop_(spec_.crop,
            calibration_for<SeedlingCalibration>(sim, spec_.parameter_uncertainty, "seedling")),
      plan_(picking_plan(spec_)),
      segments_(plan_segments(spec_, plan_)),
      outcomes_(sim.random_stream(spec_.name + "/seedlings")) {
  if (!(spec_.crop.frequency_per_min > 0)) {
    throw std::invalid_argument(
        fmt::format("seedling transplanter '{}': frequency must be positive", spec_.name));
  }
  double slowest = 0;
  for (const Segments& s : segments_) slowest = std::max(slowest, s.total());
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

const char* SeedlingTransplanter::order_name(PickingOrder order) {
  switch (order) {
    case PickingOrder::row_major:
      return "row_major";
    case PickingOrder::serpentine:
      return "serpentine";
    case PickingOrder::optimized:
      return "optimized";
  }
  return "?";
}

std::vector<SeedlingTransplanter::Segments> SeedlingTransplanter::plan_segments(
    const Spec& spec, const std::vector<int>& plan) {
  const Gantry gantry(spec.name, {spec.x, spec.y});
  const std::size_t n = plan.size();
  const double pitch = kTrayWidthM / cells_per_row(spec);
  const double h = spec.hover_m;
  std::vector<Segments> out;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = (plan[i] + 0.5) * pitch;
    const double x_next = (plan[(i + 1) % n] + 0.5) * pitch;
    const auto pot = static_cast<double>(i % static_cast<std::size_t>(spec.destination_per_row));
    const double x_pot = kTrayWidthM + spec.transfer_m + pot * spec.pot_pitch_m;
    Segments s{};
    s.approach_grasp = gantry.move_time(at(x, h), at(x, -spec.cell_depth_m)) + spec.pin_time_s +
                       gantry.move_time(at(x, -spec.cell_depth_m), at(x, h));
    s.transfer = gantry.move_time(at(x, h), at(x_pot, h));
    s.plant = gantry.move_time(at(x_pot, h), at(x_pot, -spec.pot_depth_m)) + spec.pin_time_s +
              gantry.move_time(at(x_pot, -spec.pot_depth_m), at(x_pot, h));
    s.back = gantry.move_time(at(x_pot, h), at(x_next, h));
    out.push_back(s);
  }
  return out;
}

std::vector<int> SeedlingTransplanter::picking_plan(const Spec& spec) {
  if (spec.destination_per_row < 1) {
    throw std::invalid_argument(fmt::format(
        "seedling transplanter '{}': destination_per_row must be at least 1", spec.name));
  }
  const int cells = cells_per_row(spec);
  // Whole tray rows and whole destination rows; serpentine also needs an even row count.
  int rows = std::lcm(cells, spec.destination_per_row) / cells;
  if (spec.picking_order == PickingOrder::serpentine) rows = std::lcm(rows, 2);
  std::vector<int> plan;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cells; ++c) {
      const bool reversed = spec.picking_order == PickingOrder::serpentine && r % 2 == 1;
      plan.push_back(reversed ? cells - 1 - c : c);
    }
  }
  if (spec.picking_order != PickingOrder::optimized) return plan;

  // 2-opt within each tray row over the gantry's real move times: reversing a stretch of a row
  // changes which cell goes to which pot. The moves that depend on the order are the transfer
  // from each cell to its pot and the return from that pot to the next cell.
  auto moving = [&](const std::vector<int>& p) {
    double t = 0;
    for (const Segments& s : plan_segments(spec, p)) t += s.transfer + s.back;
    return t;
  };
  double best = moving(plan);
  for (bool improved = true; improved;) {
    improved = false;
    for (int r = 0; r < rows; ++r) {
      for (int a = 0; a < cells - 1; ++a) {
        for (int b = a + 1; b < cells; ++b) {
          std::vector<int> trial = plan;
          std::reverse(trial.begin() + r * cells + a, trial.begin() + r * cells + b + 1);
          // Strictly better by more than rounding, so that the search ends.
          if (const double t = moving(trial); t < best - 1e-12) {
            best = t;
            plan = std::move(trial);
            improved = true;
          }
        }
      }
    }
  }
  return plan;
}

engine::Process SeedlingTransplanter::run() {
  using engine::Time;
  const Time period = Time::seconds(this->period());
  Time tray_ready, pots_ready;  // when the conveyors are in place again
  std::uint64_t grasped = 0, planted = 0;
  for (;;) {
    const Item item = co_await take();
    const Time cycle_start = sim_.now();
    const Segments& seg = segments(grasped);
    set_state(MachineState::busy);
    if (sim_.now() < tray_ready) co_await sim_.delay(tray_ready - sim_.now());
    Time t0 = sim_.now();
    co_await sim_.delay(Time::seconds(seg.approach_grasp));
    trace(t0, "approach and grasp", item.id);
    if (++grasped % static_cast<std::uint64_t>(cells_per_row(spec_)) == 0) {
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
    const std::size_t outcome = spec_.ideal ? 0 : crop_.transplant(outcomes_);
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
