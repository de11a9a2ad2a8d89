#include "models/presets/SeedlingTransplanter.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "models/calibration/Fitted.hpp"
#include "models/cells/Workcell.hpp"
#include "models/line/Limits.hpp"
#include "models/line/LineSpec.hpp"
#include "models/line/ParameterReader.hpp"

namespace cropline::models {
namespace {

constexpr double kTrayWidthM = 0.280;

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
  s.gantry_breakdowns = BreakdownSpec::read_modes(r, "the gantry of " + r.context());
  if (r.failed()) return nullptr;
  for (const auto& [key, message] : SeedlingTransplanter::problems(s)) r.error(key, message);
  if (r.failed()) return nullptr;
  return make_spec<SeedlingTransplanter>(std::move(s));
}

std::unique_ptr<LineComponent> build_seedling_transplanter(const ComponentSpec& spec,
                                                           LineContext& c) {
  return std::make_unique<Workcell>(
      c, SeedlingTransplanter::describe(*LineSpec::get<SeedlingTransplanter>(spec)));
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

std::vector<std::pair<std::string, std::string>> SeedlingTransplanter::problems(const Spec& spec,
                                                                                bool paced) {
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
  if (!out.empty() || !paced) return out;
  if (auto p = pace_problem(spec, plan_segments(spec, picking_plan(spec)))) {
    out.push_back(std::move(*p));
  }
  return out;
}

std::optional<std::pair<std::string, std::string>> SeedlingTransplanter::pace_problem(
    const Spec& spec, const std::vector<Segments>& segments) {
  double slowest = 0;
  for (const Segments& s : segments) slowest = std::max(slowest, s.total());
  if (slowest <= period_of(spec) + 1e-9) return std::nullopt;
  return std::pair{
      std::string("frequency"),
      fmt::format("seedling transplanter '{}': {} plants/min needs a cycle of {:.3f} s, but the "
                  "gantry needs {:.3f} s a seedling",
                  spec.name, spec.crop.frequency.per_min(), period_of(spec), slowest)};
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

WorkcellSpec SeedlingTransplanter::describe(const Spec& spec, bool paced) {
  using Op = WorkcellSpec::Operation;
  // The plan (an optimised order's search) and its times once, for the checks and the cycle.
  if (const auto p = problems(spec, false); !p.empty()) {
    throw std::invalid_argument(p.front().second);
  }
  const std::vector<int> plan = picking_plan(spec);
  const std::vector<Segments> segments = plan_segments(spec, plan);
  if (const auto p = paced ? pace_problem(spec, segments) : std::nullopt) {
    throw std::invalid_argument(p->second);
  }
  const std::size_t n = plan.size();
  const auto cells = static_cast<std::size_t>(cells_per_row(spec));
  const auto pots = static_cast<std::size_t>(spec.destination_per_row);
  WorkcellSpec w;
  w.name = spec.name;
  w.crop.kind = WorkcellSpec::Crop::Kind::seedling;
  w.crop.seedling = spec.crop;
  constexpr std::size_t kGantry = 0, kTray = 1, kPots = 2;
  w.resources = {"gantry", "tray conveyor", "pot conveyor"};
  w.breakdowns.resize(w.resources.size());
  w.breakdowns[kGantry] = spec.gantry_breakdowns;
  w.kinematics.resize(w.resources.size());
  // The gantry's axes, when both have the same limits (a workcell's gantry has one set): its
  // transfers and returns are then moves between the places below.
  if (const AxisLimits x = spec.x.limits(), y = spec.y.limits();
      x.max_speed == y.max_speed && x.max_acceleration == y.max_acceleration &&
      x.max_jerk == y.max_jerk) {
    WorkcellSpec::Kinematics g;
    g.kind = WorkcellSpec::Kinematics::Kind::gantry;
    g.speed = x.max_speed;
    g.acceleration = x.max_acceleration;
    g.jerk = x.max_jerk;
    w.kinematics[kGantry] = g;
  }
  // The gantry's places above each tray column and each pot, as plan_segments times its moves.
  const double pitch = kTrayWidthM / static_cast<double>(cells);
  const double h = spec.hover.m();
  for (std::size_t c = 0; c < cells; ++c) {
    w.places.push_back(
        {fmt::format("over cell {}", c + 1), {(static_cast<double>(c) + 0.5) * pitch, 0, h}});
  }
  for (std::size_t p = 0; p < pots; ++p) {
    const double x = kTrayWidthM + spec.transfer.m() + static_cast<double>(p) * spec.pot_pitch.m();
    w.places.push_back({fmt::format("over pot {}", p + 1), {x, 0, h}});
  }
  auto add = [&](std::string name, std::size_t resource, double seconds) {
    Op op;
    op.name = std::move(name);
    op.resource = resource;
    op.duration = engine::TimeDistribution::canonical(engine::Distribution::constant(seconds));
    w.operations.push_back(std::move(op));
    return w.operations.size() - 1;
  };
  struct Seedling {
    std::size_t start, approach, plant;
  };
  std::vector<Seedling> sd(n);
  std::vector<std::size_t> tray, pot;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t column = static_cast<std::size_t>(plan[i]);
    const std::size_t next = static_cast<std::size_t>(plan[(i + 1) % n]);
    const std::size_t at_pot = cells + i % pots;
    const auto& seg = segments[i];
    const std::size_t k = i + 1;
    sd[i].start = add(fmt::format("{} {}", Activity::start, k), kGantry, 0);
    w.operations.back().takes = true;
    sd[i].approach = add(fmt::format("{} {}", Activity::approach, k), kGantry, seg.approach_grasp);
    add(fmt::format("{} {}", Activity::transfer, k), kGantry, seg.transfer);
    w.operations.back().move = std::array<std::size_t, 2>{column, at_pot};
    sd[i].plant = add(fmt::format("{} {}", Activity::plant, k), kGantry, seg.plant);
    w.operations.back().outcome = true;
    w.operations.back().delivers = true;
    add(fmt::format("{} {}", Activity::back, k), kGantry, seg.back);
    w.operations.back().move = std::array<std::size_t, 2>{at_pot, next};
    if (k % cells == 0) {
      tray.push_back(add(fmt::format("{} after tray row {}", Activity::index, k / cells), kTray,
                         spec.tray_index.to_seconds()));
      w.operations.back().after.push_back({sd[i].approach, 0});
    }
    if (k % pots == 0) {
      pot.push_back(add(fmt::format("{} after destination row {}", Activity::index, k / pots),
                        kPots, spec.pot_index.to_seconds()));
      w.operations.back().after.push_back({sd[i].plant, 0});
    }
  }
  // The next seedling starts one period after this one started (the controller's pace, a lag
  // on the wait); its approach waits for the tray index after a row's last grasp, its plant for
  // the pot index after a row's last plant.
  const engine::Time period = engine::Time::seconds(period_of(spec));
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t next = (i + 1) % n;
    const std::uint32_t wrap = next == 0 ? 1 : 0;
    if (paced) {
      w.operations[sd[next].start].after.push_back({sd[i].start, wrap, period, "controller"});
    }
    if ((i + 1) % cells == 0) {
      w.operations[sd[next].approach].after.push_back({tray[i / cells], wrap});
    }
    if ((i + 1) % pots == 0) w.operations[sd[next].plant].after.push_back({pot[i / pots], wrap});
  }
  return w;
}

}  // namespace cropline::models
