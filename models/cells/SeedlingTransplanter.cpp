#include "models/cells/SeedlingTransplanter.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "models/calibration/Fitted.hpp"
#include "models/equipment/MachineState.hpp"
#include "models/line/Limits.hpp"
#include "models/line/LineSpec.hpp"
#include "models/line/ParameterReader.hpp"

namespace cropline::models {
namespace {

constexpr double kTrayWidthM = 0.280;
constexpr std::array<const char*, 1> kQuality = {"integrity_pct"};

Eigen::VectorXd at(double x, double y) {
  Eigen::VectorXd p(2);
  p << x, y;
  return p;
}

using Need = ParameterReader::Need;
using Bound = ParameterReader::Bound;
using engine::Dimension;

ComponentSpecPtr read_seedling_transplanter(std::string name, ParameterReader& r) {
  SeedlingTransplanter::Spec s;
  s.name = std::move(name);
  if (r.has("tray_cells")) {
    if (auto c = r.integer("tray_cells", Need::required, 1, INT32_MAX)) {
      if (*c != 128 && *c != 72) {
        r.error("tray_cells",
                fmt::format("'tray_cells' of {} must be 128 or 72, found {}", r.context(), *c));
      }
      s.crop.tray_cells = static_cast<int>(*c);
    }
  }
  if (auto c = r.choice("crop", {"tomato", "cucumber", "pepper"}, Need::required)) s.crop.crop = *c;
  if (auto f = r.quantity<Dimension::frequency>("frequency", Need::required)) s.crop.frequency = *f;
  if (auto f = r.quantity<Dimension::force>("spring_force", Need::optional))
    s.crop.spring_force = *f;
  if (auto d = r.quantity<Dimension::length>("penetration_depth", Need::optional)) {
    s.crop.depth = *d;
  }
  if (auto t = r.time("tray_index_time", Need::optional, Bound::non_negative)) s.tray_index = *t;
  if (auto t = r.time("pot_index_time", Need::optional, Bound::non_negative)) s.pot_index = *t;
  if (auto n = r.integer("destination_per_row", Need::optional, 1, Limits::kDestinationsPerRow)) {
    s.destination_per_row = int(*n);
  }
  if (auto p = r.quantity<Dimension::length>("pot_pitch", Need::optional, Bound::non_negative)) {
    s.pot_pitch = *p;
  }
  std::vector<std::string> orders;
  for (const auto o : SeedlingTransplanter::kPickingOrders) {
    orders.emplace_back(SeedlingTransplanter::order_name(o));
  }
  if (const auto order = r.choice("picking_order", orders, Need::optional)) {
    for (const auto o : SeedlingTransplanter::kPickingOrders) {
      if (*order == SeedlingTransplanter::order_name(o)) s.picking_order = o;
    }
  }
  s.crop.allow_extrapolation = r.boolean("allow_extrapolation", Need::optional).value_or(false);
  {
    const auto& names = SeedlingCalibration::kFailureScalings;
    if (const auto v = r.choice("failure_scaling", {names.begin(), names.end()}, Need::optional)) {
      const auto at = std::find(names.begin(), names.end(), *v) - names.begin();
      s.crop.failure_scaling = static_cast<SeedlingCalibration::FailureScaling>(at);
    }
  }
  // The cell's geometry and pin time (assumptions: the paper gives neither).
  if (auto l = r.quantity<Dimension::length>("hover", Need::optional)) s.hover = *l;
  if (auto l = r.quantity<Dimension::length>("cell_depth", Need::optional, Bound::non_negative)) {
    s.cell_depth = *l;
  }
  if (auto l = r.quantity<Dimension::length>("pot_depth", Need::optional, Bound::non_negative)) {
    s.pot_depth = *l;
  }
  if (auto l =
          r.quantity<Dimension::length>("transfer_distance", Need::optional, Bound::non_negative)) {
    s.transfer = *l;
  }
  if (auto t = r.time("pin_time", Need::optional, Bound::non_negative)) s.pin_time = *t;
  if (auto v = r.quantity<Dimension::speed>("gantry_speed", Need::optional)) {
    s.x.max_speed = s.y.max_speed = *v;
  }
  if (auto a = r.quantity<Dimension::acceleration>("gantry_acceleration", Need::optional)) {
    s.x.max_acceleration = s.y.max_acceleration = *a;
  }
  if (auto j = r.quantity<Dimension::jerk>("gantry_jerk", Need::optional)) {
    s.x.max_jerk = s.y.max_jerk = *j;
  }
  if (r.failed()) return nullptr;
  for (const auto& [key, message] : SeedlingTransplanter::problems(s)) r.error(key, message);
  if (r.failed()) return nullptr;
  return make_spec<SeedlingTransplanter>(std::move(s));
}

std::unique_ptr<LineComponent> build_seedling_transplanter(const ComponentSpec& spec,
                                                           LineContext& c) {
  return std::make_unique<SeedlingTransplanter>(c, *LineSpec::get<SeedlingTransplanter>(spec));
}

}  // namespace

const ComponentKind& SeedlingTransplanter::kind() {
  static const ComponentKind k{
      "seedling_transplanter",
      "the seedling paper's workcell: an X-Y gantry with a four-pin gripper between a plug-tray "
      "conveyor and a pot conveyor",
      Role::machine, &read_seedling_transplanter, &build_seedling_transplanter};
  return k;
}

std::vector<std::pair<std::string, std::string>> SeedlingTransplanter::problems(const Spec& spec) {
  std::vector<std::pair<std::string, std::string>> out;
  const std::string who = fmt::format("seedling_transplanter '{}'", spec.name);
  for (auto& [key, message] : SeedlingCrop::problems(spec.crop, fitted<SeedlingCalibration>())) {
    out.emplace_back(key, fmt::format("{}: {}", who, message));
  }
  if (!(spec.crop.frequency.per_min() > 0)) {
    out.emplace_back("frequency", fmt::format("seedling transplanter '{}': frequency must be "
                                              "positive",
                                              spec.name));
  }
  if (spec.destination_per_row < 1) {
    out.emplace_back("destination_per_row",
                     fmt::format("seedling transplanter '{}': destination_per_row must be at "
                                 "least 1",
                                 spec.name));
  }
  if (!out.empty()) return out;
  double slowest = 0;
  for (const Segments& s : plan_segments(spec, picking_plan(spec))) {
    slowest = std::max(slowest, s.total());
  }
  if (slowest > period_of(spec) + 1e-9) {
    out.emplace_back(
        "frequency",
        fmt::format("seedling transplanter '{}': {} plants/min needs a cycle of {:.3f} s, but the "
                    "gantry needs {:.3f} s a seedling",
                    spec.name, spec.crop.frequency.per_min(), period_of(spec), slowest));
  }
  return out;
}

SeedlingTransplanter::SeedlingTransplanter(LineContext& context, Spec spec)
    : CropCell(context, spec.name),
      spec_(std::move(spec)),
      crop_(spec_.crop, context.parameters.seedling()),
      plan_(picking_plan(spec_)),
      segments_(plan_segments(spec_, plan_)),
      outcomes_(sim_.random_stream(spec_.name + "/seedlings")) {
  if (const auto p = problems(spec_); !p.empty()) throw std::invalid_argument(p.front().second);
  declare_failures(SeedlingCalibration::kFailureModes);
  declare_quality(kQuality);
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
  const Gantry gantry(spec.name, {spec.x.limits(), spec.y.limits()});
  const std::size_t n = plan.size();
  const double pitch = kTrayWidthM / cells_per_row(spec);
  const double h = spec.hover.m();
  const double cell_depth = spec.cell_depth.m(), pot_depth = spec.pot_depth.m();
  const double pin = spec.pin_time.to_seconds();
  std::vector<Segments> out;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = (plan[i] + 0.5) * pitch;
    const double x_next = (plan[(i + 1) % n] + 0.5) * pitch;
    const auto pot = static_cast<double>(i % static_cast<std::size_t>(spec.destination_per_row));
    const double x_pot = kTrayWidthM + spec.transfer.m() + pot * spec.pot_pitch.m();
    Segments s{};
    s.approach_grasp = gantry.move_time(at(x, h), at(x, -cell_depth)) + pin +
                       gantry.move_time(at(x, -cell_depth), at(x, h));
    s.transfer = gantry.move_time(at(x, h), at(x_pot, h));
    s.plant = gantry.move_time(at(x_pot, h), at(x_pot, -pot_depth)) + pin +
              gantry.move_time(at(x_pot, -pot_depth), at(x_pot, h));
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
    trace(t0, Activity::approach, item.id);
    if (++grasped % static_cast<std::uint64_t>(cells_per_row(spec_)) == 0) {
      tray_ready = sim_.now() + spec_.tray_index;
    }
    t0 = sim_.now();
    co_await sim_.delay(Time::seconds(seg.transfer));
    trace(t0, Activity::transfer, item.id);
    if (sim_.now() < pots_ready) co_await sim_.delay(pots_ready - sim_.now());
    t0 = sim_.now();
    co_await sim_.delay(Time::seconds(seg.plant));
    trace(t0, Activity::plant, item.id);
    if (++planted % static_cast<std::uint64_t>(spec_.destination_per_row) == 0) {
      pots_ready = sim_.now() + spec_.pot_index;
    }
    const std::size_t outcome = ideal_ ? 0 : crop_.transplant(outcomes_);
    count_attempt();
    record_quality(0, crop_.integrity_pct());
    if (outcome == 0) {
      count_good();
      set_state(MachineState::blocked);
      co_await out_->put(item);
      set_state(MachineState::busy);
    } else {
      count_failure(outcome - 1);
    }
    t0 = sim_.now();
    co_await sim_.delay(Time::seconds(seg.back));
    trace(t0, Activity::back, item.id);
    // The controller starts the next seedling one period after this one started.
    if (sim_.now() < cycle_start + period) {
      co_await sim_.delay(cycle_start + period - sim_.now());
    }
  }
}

}  // namespace cropline::models
