#include "models/cells/Workcell.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "models/calibration/Fitted.hpp"
#include "models/cells/WorkcellLoops.hpp"
#include "models/cells/WorkcellStepTables.hpp"
#include "models/equipment/Gantry.hpp"
#include "models/equipment/JointArm.hpp"
#include "models/equipment/MachineState.hpp"
#include "models/equipment/ToolSpeedArm.hpp"
#include "models/line/Limits.hpp"
#include "models/line/LineSpec.hpp"
#include "models/line/ParameterReader.hpp"

namespace cropline::models {
namespace {

using Need = ParameterReader::Need;
using engine::Dimension;

constexpr std::size_t kMaxResources = 100, kMaxOperations = 1000;
constexpr std::int64_t kMaxItemsAtOnce = Workcell::kMaxItemsAtOnce;

using Crop = WorkcellSpec::Crop;

// The crop model's parameters, by the keys its own cell kind takes.
void read_crop(ParameterReader& t, Crop& c) {
  const auto kind = t.choice("kind", {"kale", "broccoli", "seedling"}, Need::required);
  if (kind == "kale") {
    c.kind = Crop::Kind::kale;
    if (auto w = t.quantity<Dimension::angular_speed>("finger_speed", Need::required)) {
      c.kale.finger_speed = *w;
    }
    if (auto w = t.numbers("inclination_weights", Need::optional, 0)) {
      if (w->size() != 4) {
        t.error("inclination_weights",
                fmt::format("'inclination_weights' of {} needs 4 weights, found {}", t.context(),
                            w->size()));
      } else {
        for (std::size_t i = 0; i < 4; ++i) c.kale.inclination_weights[i] = (*w)[i];
      }
    }
    if (auto d = t.distribution<Dimension::length>("stalk_diameter", Need::optional)) {
      c.kale.stalk_diameter = *d;
    }
    if (auto m = t.distribution<Dimension::mass>("mass", Need::optional)) c.kale.mass = *m;
    c.kale.allow_extrapolation = t.boolean("allow_extrapolation", Need::optional).value_or(false);
    if (auto f = t.number_between("retry_failure_factor", Need::optional, 0, 100)) {
      c.retry_failure_factor = *f;
    }
    for (const auto& [key, message] : KaleCrop::problems(c.kale)) t.error(key, message);
  } else if (kind == "broccoli") {
    c.kind = Crop::Kind::broccoli;
    if (auto d = t.distribution<Dimension::length>("ball_diameter", Need::optional)) {
      c.ball_diameter = *d;
    }
    if (auto f = t.number_between("field_failure_factor", Need::optional, 0, 100)) {
      c.field_failure_factor = *f;
    }
    if (auto p = BroccoliCrop::diameter_problem(c.ball_diameter.in(1000),
                                                fitted<BroccoliCalibration>())) {
      t.error("ball_diameter", *p);
    }
  } else if (kind == "seedling") {
    c.kind = Crop::Kind::seedling;
    if (auto k = t.choice("crop", {"tomato", "cucumber", "pepper"}, Need::required)) {
      c.seedling.crop = *k;
    }
    // A number, as the seedling_transplanter takes it.
    if (auto n = t.integer("tray_cells", Need::optional, 1, INT32_MAX)) {
      if (*n != 128 && *n != 72) {
        t.error("tray_cells",
                fmt::format("'tray_cells' of {} must be 128 or 72, found {}", t.context(), *n));
      }
      c.seedling.tray_cells = static_cast<int>(*n);
    }
    if (auto f = t.quantity<Dimension::frequency>("frequency", Need::required)) {
      c.seedling.frequency = *f;
    }
    if (auto f = t.quantity<Dimension::force>("spring_force", Need::optional)) {
      c.seedling.spring_force = *f;
    }
    if (auto d = t.quantity<Dimension::length>("penetration_depth", Need::optional)) {
      c.seedling.depth = *d;
    }
    c.seedling.allow_extrapolation =
        t.boolean("allow_extrapolation", Need::optional).value_or(false);
    {
      const auto& names = SeedlingCalibration::kFailureScalings;
      if (const auto v =
              t.choice("failure_scaling", {names.begin(), names.end()}, Need::optional)) {
        const auto at = std::find(names.begin(), names.end(), *v) - names.begin();
        c.seedling.failure_scaling = static_cast<SeedlingCalibration::FailureScaling>(at);
      }
    }
    for (const auto& [key, message] :
         SeedlingCrop::problems(c.seedling, fitted<SeedlingCalibration>())) {
      t.error(key, message);
    }
  }
}

// "grasp" or "grasp@2": the operation and how many cycles back.
std::optional<WorkcellSpec::Wait> parse_wait(const std::string& text,
                                             const std::map<std::string, std::size_t>& ops,
                                             std::string& problem) {
  const auto at = text.find('@');
  const std::string name = text.substr(0, at);
  WorkcellSpec::Wait w;
  if (at != std::string::npos) {
    const std::string back = text.substr(at + 1);
    if (back.empty() || back.size() > 4 ||
        back.find_first_not_of("0123456789") != std::string::npos) {
      problem = fmt::format(
          "'{}': after '@' comes how many cycles back, a whole number up to "
          "9999",
          text);
      return std::nullopt;
    }
    w.cycles_back = static_cast<std::uint32_t>(std::stoul(back));
  }
  const auto it = ops.find(name);
  if (it == ops.end()) {
    problem = fmt::format("'{}' is not an operation of this workcell", name);
    return std::nullopt;
  }
  w.operation = it->second;
  return w;
}

using Mover = std::function<double(const Eigen::Vector3d&, const Eigen::Vector3d&)>;

// A resource's move time between two points, from its kinematics.
Mover mover_of(const std::string& name, const WorkcellSpec::Kinematics& k) {
  using K = WorkcellSpec::Kinematics;
  const AxisLimits tool{k.speed, k.acceleration, k.jerk};
  switch (k.kind) {
    case K::Kind::tool_arm: {
      auto arm = std::make_shared<ToolSpeedArm>(tool);
      return [arm](const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
        return arm->move_time(p, q);
      };
    }
    case K::Kind::joint_arm: {
      constexpr double rad = std::numbers::pi / 180;  // the angles are held in degrees
      const AxisLimits joint{k.joint_speed_deg * rad, k.joint_acceleration_deg * rad};
      auto arm = std::make_shared<JointArm>(
          k.link1, k.link2,
          std::array<AxisLimits, 3>{joint, joint, {k.vertical_speed, k.vertical_acceleration}});
      return [arm](const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
        return arm->move_time(p, q);
      };
    }
    case K::Kind::gantry: {
      auto g = std::make_shared<Gantry>(
          name, std::vector<AxisLimits>(3, tool),
          k.sequential ? Gantry::Coordination::sequential : Gantry::Coordination::simultaneous);
      return [g](const Eigen::Vector3d& p, const Eigen::Vector3d& q) { return g->move_time(p, q); };
    }
  }
  return {};
}

// A move's seconds, refused (std::domain_error) when the kernel's clock cannot hold them: a
// crawling axis is read without complaint, and its moves would stop the run.
double representable(double seconds) {
  (void)engine::Time::seconds(seconds);
  return seconds;
}

// The outcomes' stream, by crop: named as the papers' cells named theirs, so that a preset's
// description draws what the cell it replaced drew.
const char* outcome_stream(Crop::Kind kind) {
  switch (kind) {
    case Crop::Kind::kale:
      return "grabs";
    case Crop::Kind::broccoli:
      return "picks";
    case Crop::Kind::seedling:
      return "seedlings";
    case Crop::Kind::none:
      break;
  }
  return "outcomes";
}

// Each axis on which a place lies outside a gantry's travel (none without a travel).
std::vector<std::string> outside_travel(const WorkcellSpec& s, std::size_t resource,
                                        std::size_t place) {
  std::vector<std::string> out;
  const auto& kin = s.kinematics[resource];
  const auto& travel = kin ? kin->travel : std::nullopt;
  if (!travel) return out;
  const auto& p = s.places[place].at;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    if (p[axis] < -1e-12 || p[axis] > (*travel)[axis] + 1e-12) {
      out.push_back(fmt::format(
          "place '{}' is at {:.3f} m in {}, outside gantry '{}''s travel of 0 to {:.3f} m",
          s.places[place].name, p[axis], "xyz"[axis], s.resources[resource], (*travel)[axis]));
    }
  }
  return out;
}

// `[[component.pattern]]`: a grid (a plug tray: rows x columns from an origin, a step between
// columns and one between rows) or a line (a pipeline's holes, a ridge's plants: a count of
// points a step apart). Each point is a place, "name[k]" from 1, row by row.
void read_patterns(ParameterReader& r, WorkcellSpec& s, std::map<std::string, std::size_t>& places,
                   std::map<std::string, std::size_t>& patterns, WorkcellLoops& loops) {
  constexpr auto kMax = static_cast<std::int64_t>(WorkcellLoops::kMaxPoints);
  for (auto& t : r.tables("pattern", Need::optional)) {
    const auto n = t->string("name", Need::required);
    const auto kind = t->choice("kind", {"grid", "line"}, Need::required);
    const auto origin = t->point("origin", Need::required);
    WorkcellLoops::Pattern p;
    std::array<double, 3> across{}, down{};  // from one point to the next, and to the next row
    if (kind == "grid") {
      const auto rows = t->integer("rows", Need::required, 1, kMax);
      const auto columns = t->integer("columns", Need::required, 1, kMax);
      const auto cs = t->point("column_step", Need::required);
      const auto rs = t->point("row_step", Need::required);
      if (!rows || !columns || !cs || !rs) continue;
      if (*rows * *columns > kMax) {
        t->error("rows", fmt::format("pattern '{}' of {} has {} points; a pattern has at most {}",
                                     n.value_or(""), r.context(), *rows * *columns, kMax));
        continue;
      }
      p.rows = std::size_t(*rows);
      p.columns = std::size_t(*columns);
      across = *cs;
      down = *rs;
    } else if (kind == "line") {
      const auto count = t->integer("count", Need::required, 1, kMax);
      const auto step = t->point("step", Need::required);
      if (!count || !step) continue;
      p.columns = std::size_t(*count);
      across = *step;
    }
    if (!n || !kind || !origin) continue;
    if (places.contains(*n) || patterns.contains(*n)) {
      t->error("name", fmt::format("{} has two places or patterns named '{}'", r.context(), *n));
      continue;
    }
    p.name = *n;
    p.first_place = s.places.size();
    for (std::size_t row = 0; row < p.rows; ++row) {
      for (std::size_t col = 0; col < p.columns; ++col) {
        std::array<double, 3> at = *origin;
        for (std::size_t a = 0; a < 3; ++a) {
          at[a] += static_cast<double>(col) * across[a] + static_cast<double>(row) * down[a];
        }
        const std::string point = fmt::format("{}[{}]", *n, row * p.columns + col + 1);
        places.emplace(point, s.places.size());
        s.places.push_back({point, at});
      }
    }
    patterns.emplace(*n, loops.patterns.size());
    loops.patterns.push_back(std::move(p));
  }
}

// `[[component.loop]]`: the pattern it goes `over`, the `order` it visits the points in (a
// named order, or the points' numbers), and the `operations` done at each point, written one
// after another. Returns the loops' tables, where problems found later are reported.
std::vector<std::unique_ptr<ParameterReader>> read_loops(
    ParameterReader& r, const std::map<std::string, std::size_t>& patterns,
    const std::map<std::string, std::size_t>& ops, WorkcellLoops& loops) {
  auto tables = r.tables("loop", Need::optional);
  std::map<std::size_t, std::size_t> looped;  // operation -> its loop
  for (std::size_t l = 0; l < tables.size(); ++l) {
    ParameterReader& t = *tables[l];
    WorkcellLoops::Loop loop;
    const auto over = t.string("over", Need::required);
    const auto p = over ? patterns.find(*over) : patterns.end();
    if (over && p == patterns.end()) {
      t.error("over", fmt::format("'{}' is not a pattern of {}", *over, r.context()));
    }
    const auto names = t.strings("operations", Need::required);
    if (names && names->empty()) {
      t.error("operations", "a loop needs at least one operation");
    }
    if (names) {
      for (std::size_t k = 0; k < names->size(); ++k) {
        const auto it = ops.find((*names)[k]);
        if (it == ops.end()) {
          t.error_at_element(
              "operations", k,
              fmt::format("'{}' is not an operation of {}", (*names)[k], r.context()));
        } else if (!looped.emplace(it->second, l).second) {
          t.error_at_element("operations", k,
                             fmt::format("operation '{}' is in two loops", (*names)[k]));
        } else {
          // Kept in the loop even when out of order, so that its moves are read as a loop's.
          if (!loop.operations.empty() && it->second != loop.operations.back() + 1) {
            t.error_at_element("operations", k,
                               fmt::format("the operations of a loop are written one after "
                                           "another, in their order: '{}' does not follow '{}'",
                                           (*names)[k], (*names)[k - 1]));
          }
          loop.operations.push_back(it->second);
        }
      }
    }
    if (p == patterns.end()) {
      // Read, so that it is not reported as unknown besides.
      if (t.string_if_any("order")) {
        (void)t.string("order", Need::optional);
      } else if (t.has("order")) {
        (void)t.numbers("order", Need::optional, 1);
      }
      loops.loops.push_back(std::move(loop));
      continue;
    }
    loop.pattern = p->second;
    const auto& pattern = loops.patterns[loop.pattern];
    const std::size_t count = pattern.rows * pattern.columns;
    if (const auto order = t.string_if_any("order")) {
      if (const auto o =
              t.choice("order", {"row_major", "column_major", "serpentine"}, Need::required)) {
        loop.order = WorkcellLoops::order_of(*o, pattern.rows, pattern.columns);
      }
    } else if (t.has("order")) {
      // The points' numbers, each once: a picking order of one's own, or a part of the pattern.
      if (const auto nums = t.numbers("order", Need::required, 1)) {
        std::vector<bool> seen(count, false);
        for (std::size_t k = 0; k < nums->size(); ++k) {
          const double x = (*nums)[k];
          if (x != std::floor(x) || x > static_cast<double>(count)) {
            t.error_at_element("order", k,
                               fmt::format("'order' names points of pattern '{}' by their "
                                           "numbers, 1 to {}",
                                           pattern.name, count));
          } else if (seen[std::size_t(x) - 1]) {
            t.error_at_element(
                "order", k,
                fmt::format("point {} of pattern '{}' is visited twice", x, pattern.name));
          } else {
            seen[std::size_t(x) - 1] = true;
            loop.order.push_back(std::size_t(x) - 1);
          }
        }
      }
    } else {
      loop.order = WorkcellLoops::order_of("row_major", pattern.rows, pattern.columns);
    }
    loops.loops.push_back(std::move(loop));
  }
  return tables;
}

// Whether a move names a pattern (or a pattern's next point, "name+1").
bool names_pattern(const std::vector<std::string>& ends,
                   const std::map<std::string, std::size_t>& patterns) {
  for (const std::string& e : ends) {
    if (patterns.contains(e)) return true;
    if (e.size() > 2 && e.ends_with("+1") && patterns.contains(e.substr(0, e.size() - 2))) {
      return true;
    }
  }
  return false;
}

ComponentSpecPtr read_workcell(std::string name, ParameterReader& r) {
  WorkcellSpec s;
  s.name = std::move(name);
  std::map<std::string, std::size_t> resources, ops;
  auto res = r.tables("resource", Need::required);
  if (res.size() > kMaxResources) {
    r.error("resource", fmt::format("{} has {} resources; a workcell takes at most {}", r.context(),
                                    res.size(), kMaxResources));
    return nullptr;
  }
  std::vector<Mover> movers;  // each resource's move time, empty where it cannot move
  for (auto& t : res) {
    const auto n = t->string("name", Need::required);
    if (!n) continue;
    if (!resources.emplace(*n, s.resources.size()).second) {
      t->error("name", fmt::format("{} has two resources named '{}'", r.context(), *n));
    }
    s.resources.push_back(*n);
    s.breakdowns.emplace_back();
    s.breakdowns.back() =
        BreakdownSpec::read_modes(*t, fmt::format("resource '{}' of {}", *n, r.context()));
    s.kinematics.emplace_back();
    const std::string kind =
        t->choice("kind", {"generic", "gantry", "tool_arm", "joint_arm"}, Need::optional)
            .value_or("generic");
    using K = WorkcellSpec::Kinematics;
    K k;
    bool complete = true;
    auto need = [&](auto q, double& into, auto unit) {
      if (q) {
        into = unit(*q);
      } else {
        complete = false;
      }
    };
    if (kind == "tool_arm" || kind == "gantry") {
      // Straight-line tool moves (the broccoli paper's six-axis arm), or Cartesian axes.
      k.kind = kind == "gantry" ? K::Kind::gantry : K::Kind::tool_arm;
      need(t->quantity<Dimension::speed>("speed", Need::required), k.speed,
           [](auto q) { return q.m_per_s(); });
      need(t->quantity<Dimension::acceleration>("acceleration", Need::required), k.acceleration,
           [](auto q) { return q.m_per_s2(); });
      if (const auto j = t->quantity<Dimension::jerk>("jerk", Need::optional)) {
        k.jerk = j->m_per_s3();
      }
      if (kind == "gantry") {
        k.sequential = t->choice("coordination", {"simultaneous", "sequential"}, Need::optional) ==
                       "sequential";
        k.travel = t->point("travel", Need::optional);
      }
    } else if (kind == "joint_arm") {
      // Two revolute joints in the horizontal plane and a vertical axis (the kale paper's arm).
      k.kind = K::Kind::joint_arm;
      auto metres = [](auto q) { return q.m(); };
      need(t->quantity<Dimension::length>("link1", Need::required), k.link1, metres);
      need(t->quantity<Dimension::length>("link2", Need::required), k.link2, metres);
      need(t->quantity<Dimension::angular_speed>("joint_speed", Need::required), k.joint_speed_deg,
           [](auto q) { return q.deg_per_s(); });
      need(t->quantity<Dimension::angular_acceleration>("joint_acceleration", Need::required),
           k.joint_acceleration_deg, [](auto q) { return q.canonical(); });
      need(t->quantity<Dimension::speed>("vertical_speed", Need::required), k.vertical_speed,
           [](auto q) { return q.m_per_s(); });
      need(t->quantity<Dimension::acceleration>("vertical_acceleration", Need::required),
           k.vertical_acceleration, [](auto q) { return q.m_per_s2(); });
    } else {
      complete = false;  // generic: durations alone
    }
    if (complete) s.kinematics.back() = k;
    movers.push_back(complete ? mover_of(*n, k) : Mover{});
  }
  std::map<std::string, std::size_t> places, zones;
  for (auto& t : r.tables("place", Need::optional)) {
    const auto n = t->string("name", Need::required);
    const auto at = t->point("at", Need::required);
    if (!n || !at) continue;
    if (!places.emplace(*n, s.places.size()).second) {
      t->error("name", fmt::format("{} has two places named '{}'", r.context(), *n));
    }
    s.places.push_back({*n, *at});
  }
  for (auto& t : r.tables("zone", Need::optional)) {
    const auto n = t->string("name", Need::required);
    if (!n) continue;
    if (!zones.emplace(*n, s.zones.size()).second) {
      t->error("name", fmt::format("{} has two zones named '{}'", r.context(), *n));
    }
    s.zones.push_back(*n);
  }
  WorkcellLoops loops;
  std::map<std::string, std::size_t> patterns;
  read_patterns(r, s, places, patterns, loops);
  if (auto crop = r.table("crop", Need::optional)) read_crop(*crop, s.crop);
  auto op_tables = r.tables("operation", Need::required);
  if (op_tables.size() > kMaxOperations) {
    r.error("operation", fmt::format("{} has {} operations; a workcell takes at most {}",
                                     r.context(), op_tables.size(), kMaxOperations));
    return nullptr;
  }
  // Names first, so that an operation may wait for one written after it.
  for (std::size_t i = 0; i < op_tables.size(); ++i) {
    if (const auto n = op_tables[i]->string("name", Need::required)) {
      if (!ops.emplace(*n, i).second) {
        op_tables[i]->error("name",
                            fmt::format("{} has two operations named '{}'", r.context(), *n));
      }
    }
  }
  const auto loop_tables = read_loops(r, patterns, ops, loops);
  std::vector<std::vector<std::string>> holds(op_tables.size());
  for (std::size_t i = 0; i < op_tables.size(); ++i) {
    ParameterReader& t = *op_tables[i];
    const bool looped = loops.loop_of(i).has_value();
    WorkcellSpec::Operation op;
    op.name = t.string("name", Need::optional).value_or("");
    if (const auto by = t.string("by", Need::required)) {
      if (const auto it = resources.find(*by); it != resources.end()) {
        op.resource = it->second;
      } else {
        t.error("by", fmt::format("'{}' is not a resource of {}", *by, r.context()));
      }
    }
    if (t.has("move") == t.has("duration")) {
      t.error_here(
          fmt::format("operation '{}' of {} needs either 'duration' or 'move' (from one "
                      "place to another, by a gantry)",
                      op.name, r.context()));
    } else if (t.string_if_any("duration")) {
      // A plain time may be zero: an instant step such as a cycle start or a hand-over.
      if (auto d = t.time("duration", Need::required, ParameterReader::Bound::non_negative)) {
        op.duration =
            engine::TimeDistribution::canonical(engine::Distribution::constant(d->to_seconds()));
      }
    } else if (t.has("duration")) {
      if (auto d = t.distribution<Dimension::time>("duration", Need::required)) {
        if (d->min() < 0) {
          t.error("duration",
                  fmt::format("the duration of operation '{}' can be negative", op.name));
        }
        op.duration = *d;
      }
    } else if (const auto m = t.strings("move", Need::required)) {
      const auto by = t.string("by", Need::optional);
      const auto who = by ? resources.find(*by) : resources.end();
      if (m->size() != 2) {
        t.error("move", fmt::format("'move' of operation '{}' names two places, from and to; "
                                    "found {}",
                                    op.name, m->size()));
      } else if (who != resources.end() && !movers[who->second]) {
        t.error("move", fmt::format("operation '{}' moves, but resource '{}' is neither a "
                                    "gantry nor an arm (kind = \"gantry\", \"tool_arm\" or "
                                    "\"joint_arm\"): it cannot move between places",
                                    op.name, who->first));
      } else if (who != resources.end() && looped && names_pattern(*m, patterns)) {
        // Timed per iteration, as the loop is written out.
        WorkcellLoops::Move lm{i, {}};
        for (std::size_t e = 0; e < 2; ++e) {
          std::string end = (*m)[e];
          const bool next = end.size() > 2 && end.ends_with("+1") &&
                            patterns.contains(end.substr(0, end.size() - 2));
          if (next) end.resize(end.size() - 2);
          if (const auto p = patterns.find(end); p != patterns.end()) {
            lm.ends[e] = {p->second, true, next};
          } else if (const auto it = places.find(end); it != places.end()) {
            lm.ends[e] = {it->second, false, false};
          } else {
            t.error_at_element(
                "move", e,
                fmt::format("'{}' is not a place or pattern of {}", (*m)[e], r.context()));
          }
        }
        loops.moves.push_back(lm);
      } else if (who != resources.end()) {
        std::array<std::size_t, 2> ends{};
        bool ok = true;
        for (std::size_t e = 0; e < 2; ++e) {
          const auto it = places.find((*m)[e]);
          if (it == places.end()) {
            t.error_at_element(
                "move", e,
                names_pattern({(*m)[e]}, patterns)
                    ? fmt::format(
                          "'{}' names a pattern of {}: a move to a pattern's point of "
                          "the iteration is made only inside a [[component.loop]] (or "
                          "name one point, '{}[1]')",
                          (*m)[e], r.context(),
                          (*m)[e].ends_with("+1") ? (*m)[e].substr(0, (*m)[e].size() - 2) : (*m)[e])
                    : fmt::format("'{}' is not a place of {}", (*m)[e], r.context()));
            ok = false;
            continue;
          }
          ends[e] = it->second;
          for (const std::string& problem : outside_travel(s, who->second, it->second)) {
            t.error_at_element("move", e, problem);
            ok = false;
          }
        }
        if (ok) {
          op.move = ends;
          const auto& a = s.places[ends[0]].at;
          const auto& b = s.places[ends[1]].at;
          try {
            op.duration = engine::TimeDistribution::canonical(
                engine::Distribution::constant(representable(movers[who->second](
                    Eigen::Vector3d(a[0], a[1], a[2]), Eigen::Vector3d(b[0], b[1], b[2])))));
          } catch (const std::domain_error& e) {
            t.error("move", fmt::format("operation '{}': resource '{}' cannot make this move: {}",
                                        op.name, who->first, e.what()));
          }
        }
      }
    }
    for (const char* key : {"enters", "leaves"}) {
      if (const auto z = t.string(key, Need::optional)) {
        if (const auto it = zones.find(*z); it != zones.end()) {
          (std::string_view(key) == "enters" ? op.enters : op.leaves) = it->second;
        } else {
          t.error(key, fmt::format("'{}' is not a zone of {}", *z, r.context()));
        }
      }
    }
    if (auto e = t.integer("every", Need::optional, 1, WorkcellPlan::kMaxCycles)) {
      op.every = static_cast<std::uint32_t>(*e);
    }
    op.takes = t.boolean("takes", Need::optional).value_or(false);
    if (auto n = t.integer("items", Need::optional, 1, kMaxItemsAtOnce)) {
      op.items = static_cast<std::uint32_t>(*n);
    }
    if (auto n = t.integer("repeat", Need::optional, 1, kMaxItemsAtOnce)) {
      op.repeat = static_cast<std::uint32_t>(*n);
    }
    if (auto d = t.distribution<Dimension::time>("shift", Need::optional)) {
      if (op.repeat == 1) {
        t.error("shift", fmt::format("operation '{}' has a 'shift' between repetitions but no "
                                     "'repeat'",
                                     op.name));
      }
      op.shift = *d;
    }
    op.outcome = t.boolean("outcome", Need::optional).value_or(false);
    if (op.outcome && s.crop.kind == Crop::Kind::none) {
      t.error("outcome", fmt::format("operation '{}' decides an outcome, but {} has no "
                                     "[component.crop] to draw it from",
                                     op.name, r.context()));
    }
    if (auto n = t.integer("retries", Need::optional, 0, Limits::kRetries)) {
      op.retries = static_cast<std::uint32_t>(*n);
      if (!op.outcome) {
        t.error("retries", fmt::format("operation '{}' retries failed items, but decides no "
                                       "outcome (outcome = true)",
                                       op.name));
      } else if (s.crop.kind == Crop::Kind::seedling && op.retries > 0) {
        t.error("retries", fmt::format("operation '{}': a transplant's failures (a damaged or "
                                       "dropped seedling) cannot be retried",
                                       op.name));
      }
    }
    if (auto d = t.time("retry_time", Need::optional, ParameterReader::Bound::non_negative)) {
      op.retry_time = *d;
      if (op.retries == 0) {
        t.error("retry_time",
                fmt::format("operation '{}' has a 'retry_time' but no 'retries'", op.name));
      }
    }
    if (auto d = t.time("clearing_time", Need::optional, ParameterReader::Bound::non_negative)) {
      op.clearing_time = *d;
      if (!op.outcome) {
        t.error("clearing_time", fmt::format("operation '{}' stops to clear failed items, but "
                                             "decides no outcome (outcome = true)",
                                             op.name));
      }
    }
    op.delivers = t.boolean("delivers", Need::optional).value_or(false);
    if (const auto after = t.strings("after", Need::optional)) {
      for (std::size_t k = 0; k < after->size(); ++k) {
        std::string problem;
        if (auto w = parse_wait((*after)[k], ops, problem)) {
          op.after.push_back(*w);
        } else {
          t.error_at_element("after", k,
                             fmt::format("'after' of operation '{}': {}", op.name, problem));
        }
      }
    }
    // `[[component.operation.lag]]`: a wait that also keeps a time after the awaited end.
    for (auto& l : t.tables("lag", Need::optional)) {
      const auto after = l->string("after", Need::required);
      const auto lag = l->time("time", Need::required, ParameterReader::Bound::non_negative);
      const auto by = l->string("by", Need::optional);
      if (!after || !lag) continue;
      std::string problem;
      if (auto w = parse_wait(*after, ops, problem)) {
        w->lag = *lag;
        w->lag_by = by.value_or("lag");
        op.after.push_back(*w);
      } else {
        l->error("after", fmt::format("'after' of a lag of operation '{}': {}", op.name, problem));
      }
    }
    if (const auto h = t.strings("holds", Need::optional)) {
      for (std::size_t k = 0; k < h->size(); ++k) {
        if (!ops.contains((*h)[k])) {
          t.error_at_element("holds", k,
                             fmt::format("'holds' of operation '{}': '{}' is not an operation "
                                         "of this workcell",
                                         op.name, (*h)[k]));
        } else {
          holds[i].push_back((*h)[k]);
        }
      }
    }
    s.operations.push_back(std::move(op));
  }
  if (r.failed()) return nullptr;
  if (loops.loops.empty()) {
    // `holds = ["x"]`: the next cycle's x waits for this operation.
    for (std::size_t i = 0; i < holds.size(); ++i) {
      for (const std::string& h : holds[i]) s.operations[ops.at(h)].after.push_back({i, 1});
    }
  } else {
    std::vector<std::vector<std::size_t>> held(holds.size());
    for (std::size_t i = 0; i < holds.size(); ++i) {
      for (const std::string& h : holds[i]) held[i].push_back(ops.at(h));
    }
    // A move to a pattern's point, checked against the travel and timed as any other move.
    auto mover = [&](std::size_t resource, std::size_t from, std::size_t to) {
      for (const std::size_t place : {from, to}) {
        if (const auto problems = outside_travel(s, resource, place); !problems.empty()) {
          throw std::invalid_argument(problems.front());
        }
      }
      const auto& a = s.places[from].at;
      const auto& b = s.places[to].at;
      try {
        return representable(
            movers[resource](Eigen::Vector3d(a[0], a[1], a[2]), Eigen::Vector3d(b[0], b[1], b[2])));
      } catch (const std::domain_error& e) {
        throw std::invalid_argument(fmt::format("resource '{}' cannot make this move: {}",
                                                s.resources[resource], e.what()));
      }
    };
    try {
      s = loops.expand(s, held, mover);
    } catch (const WorkcellLoops::Error& e) {
      if (e.operation) {
        op_tables[*e.operation]->error("move", e.what());
      } else {
        loop_tables[e.loop]->error_here(fmt::format("loop of {}: {}", r.context(), e.what()));
      }
      return nullptr;
    }
  }
  // A resource whose every operation is instant, and that waits for no other resource, would
  // turn its cycle at one instant forever.
  for (std::size_t which = 0; which < s.resources.size(); ++which) {
    bool performs = false, paced = false;
    for (const auto& op : s.operations) {
      if (op.resource != which) continue;
      performs = true;
      paced = paced || op.duration.max() > 0 || op.shift.max() > 0;
      for (const auto& w : op.after) {
        paced =
            paced || w.lag > engine::Time::zero() || s.operations[w.operation].resource != which;
      }
    }
    if (performs && !paced) {
      r.error("resource", fmt::format("resource '{}' of {}: every operation it performs takes no "
                                      "time and waits for no other resource, so its cycle would "
                                      "never let time pass",
                                      s.resources[which], r.context()));
    }
  }
  if (r.failed()) return nullptr;
  try {
    (void)WorkcellPlan(s);
  } catch (const std::invalid_argument& e) {
    r.error_here(e.what());
    return nullptr;
  }
  return make_spec<Workcell>(std::move(s));
}

std::unique_ptr<LineComponent> build_workcell(const ComponentSpec& spec, LineContext& c) {
  return std::make_unique<Workcell>(c, *LineSpec::get<Workcell>(spec));
}

}  // namespace

const ComponentKind& Workcell::kind() {
  static const ComponentKind k{
      "workcell",
      "a machine described as data: its resources and the operations each performs every "
      "cycle, with the waits between them (docs/workcells.md)",
      Role::machine, &read_workcell, &build_workcell};
  return k;
}

Workcell::Workcell(LineContext& context, Spec spec)
    : CropCell(context, spec.name),
      spec_(std::move(spec)),
      plan_(spec_),
      plants_(sim_.random_stream(spec_.name + "/plants")),
      outcomes_(sim_.random_stream(spec_.name + "/" + outcome_stream(spec_.crop.kind))),
      hours_(context.calendar_of(spec_.name)) {
  if (hours_ && hours_->working_share() >= 1.0) hours_.reset();
  if (context.line != nullptr && context.attributes != nullptr) {
    if (const auto o = context.line->outcome_attributes.find(spec_.name);
        o != context.line->outcome_attributes.end()) {
      outcome_at_ = context.attributes->index_of(o->second);
    }
  }
  std::vector<std::vector<std::size_t>> waits_in(plan_.instances().size()),
      waits_out(plan_.instances().size());
  // The plan's waits that one counter stands for share a Wait (WorkcellPlan::counters): the
  // unrolled pattern of a seedling cell has 66 waits and 8 counters.
  const std::vector<std::size_t> counter = plan_.counters();
  waits_ = std::make_unique<Wait[]>(
      counter.empty() ? 0 : *std::max_element(counter.begin(), counter.end()) + 1);
  for (std::size_t a = 0; a < plan_.waits().size(); ++a) {
    const auto& w = plan_.waits()[a];
    Wait& made = waits_[counter[a]];
    made.lag = std::max(w.lag, engine::Time::zero());
    // A wait counts the awaited runs not yet used; the initial ones may be used at once.
    for (int k = 0; k < w.tokens; ++k) {
      made.tokens.give();
      if (made.lagged()) made.ready.push_back(engine::Time::zero());
    }
    waits_out[w.from].push_back(a);
    waits_in[w.to].push_back(a);
  }
  // A constant is no draw: most described cycles are moves and fixed times, and only an
  // operation with a random duration or shift has a stream (named after it, so that which
  // others have one changes none of its draws).
  auto constant = [](const engine::TimeDistribution& d) { return d.min() == d.max(); };
  durations_.resize(spec_.operations.size());  // the steps name them by their operation
  for (std::size_t o = 0; o < spec_.operations.size(); ++o) {
    const auto& op = spec_.operations[o];
    if (!constant(op.duration) || (op.repeat > 1 && !constant(op.shift))) {
      durations_[o].emplace(sim_.random_stream(spec_.name + "/" + op.name));
    }
    shift_names_.push_back(op.repeat > 1 ? op.name + " shift" : std::string());
  }
  WorkcellSteps steps;
  for (const auto& sequence : plan_.sequence()) {
    steps.emplace_back();
    for (const std::size_t v : sequence) {
      const WorkcellPlan::Instance& in = plan_.instances()[v];
      const WorkcellSpec::Operation& op = spec_.operations[in.operation];
      const bool work = !in.shift;
      const engine::TimeDistribution& duration = in.shift ? op.shift : op.duration;
      const bool constant_time = constant(duration);
      // By name: sixteen fields, neighbours of one type, that a list in order could swap.
      WorkcellStep st{
          .fixed = constant_time ? engine::Time::seconds(duration.min()) : engine::Time::zero(),
          .retry_time = op.retry_time,
          .clearing_time = op.clearing_time.value_or(engine::Time::zero()),
          .operation = static_cast<std::uint32_t>(in.operation),
          .cycle = in.cycle,
          .items = op.items,
          .waits_begin = static_cast<std::uint32_t>(wait_refs_.size()),
          .waits_end = 0,
          .raises_end = 0,
          .retries = op.retries,
          .shift = in.shift,
          .takes = work && op.takes,
          .outcome = work && op.outcome,
          .delivers = work && op.delivers,
          .constant = constant_time,
          .clears = op.clearing_time.has_value()};
      for (const std::size_t a : waits_in[v]) wait_refs_.push_back(&waits_[counter[a]]);
      st.waits_end = static_cast<std::uint32_t>(wait_refs_.size());
      for (const std::size_t a : waits_out[v]) wait_refs_.push_back(&waits_[counter[a]]);
      st.raises_end = static_cast<std::uint32_t>(wait_refs_.size());
      steps.back().push_back(st);
    }
  }
  steps_ = context.step_tables != nullptr ? context.step_tables->share(std::move(steps))
                                          : std::make_shared<const WorkcellSteps>(std::move(steps));
  for (const auto& op : spec_.operations) decides_ = decides_ || op.outcome;
  for (std::size_t r = 0; r < spec_.resources.size(); ++r) {
    resource_states_.emplace_back(machine_state_names(), MachineState::starved, sim_.now());
    resource_names_.push_back(spec_.name + "/" + spec_.resources[r]);
    const std::string& base = resource_names_.back();
    resource_states_.back().trace_as(sim_.trace(), base, sim_.now());
    // The first mode draws from the resource's streams, each further one from its own.
    modes_.emplace_back();
    const bool fails = !ideal_ && r < spec_.breakdowns.size() && !spec_.breakdowns[r].empty();
    calendar_.push_back(fails &&
                        spec_.breakdowns[r].front().clock == BreakdownSpec::Clock::calendar);
    for (std::size_t m = 0; fails && m < spec_.breakdowns[r].size(); ++m) {
      const BreakdownSpec& b = spec_.breakdowns[r][m];
      const std::string tail = m == 0 ? "" : "/" + b.mode;
      FailureMode mode{&b,
                       sim_.random_stream(base + "/failures" + tail),
                       sim_.random_stream(base + "/repairs" + tail),
                       b.repair_crew.empty() ? nullptr : context.crews.at(b.repair_crew).get(),
                       engine::Time::max(),
                       engine::Time::max()};
      mode.until_failure = b.time_to_failure.sample_time(mode.failures);
      // In calendar time the first failure is at its time to failure from the start.
      if (calendar_.back()) mode.failure_at = sim_.now() + mode.until_failure;
      modes_.back().push_back(std::move(mode));
    }
    down_until_.push_back(engine::Time::zero());
    decided_.emplace_back();
    working_.push_back(false);
    wanted_.push_back(MachineState::starved);
  }
  switch (spec_.crop.kind) {
    case Crop::Kind::kale:
      kale_.emplace(spec_.crop.kale, context.parameters.kale());
      declare_failures(KaleCalibration::kFailureKinds);
      break;
    case Crop::Kind::broccoli: {
      broccoli_.emplace(spec_.crop.ball_diameter.in(1000), context.parameters.broccoli(),
                        context.parameters.broccoli_damage(), spec_.crop.field_failure_factor);
      declare_failures(BroccoliCrop::kFailureKinds);
      static constexpr std::array<const char*, 1> quality = {"lossless"};
      declare_quality(quality);
      break;
    }
    case Crop::Kind::seedling:
      seedling_.emplace(spec_.crop.seedling, context.parameters.seedling());
      declare_failures(SeedlingCalibration::kFailureModes);
      static constexpr std::array<const char*, 1> integrity = {"integrity_pct"};
      declare_quality(integrity);
      break;
    case Crop::Kind::none:
      break;
  }
}

void Workcell::trace_failure(const std::string& who, std::size_t kind, std::uint64_t item) {
  sim_.trace()->record(sim_.now(), sim_.now(), who, std::string("failed: ") + failure_name(kind),
                       item);
}

std::uint32_t Workcell::decide(std::uint32_t retries, Verdict& verdict) {
  verdict = {};
  if (ideal_) return 1;
  if (kale_) {
    const KaleCrop::Plant plant = kale_->draw(plants_);
    for (std::uint32_t round = 0; round <= retries; ++round) {
      verdict.failure = static_cast<std::uint32_t>(
          kale_->grab(plant, outcomes_, round > 0 ? spec_.crop.retry_failure_factor : 1.0));
      if (verdict.failure == 0) return round + 1;
    }
    return retries + 1;
  }
  if (broccoli_) {
    const auto plant = broccoli_->draw(plants_);
    for (std::uint32_t round = 0; round <= retries; ++round) {
      const BroccoliCrop::Pick p = broccoli_->pick(plant, outcomes_);
      verdict = {static_cast<std::uint32_t>(p.outcome), p.damaged};
      if (verdict.failure == 0) return round + 1;
    }
    return retries + 1;
  }
  if (seedling_) verdict.failure = static_cast<std::uint32_t>(seedling_->transplant(outcomes_));
  return 1;
}

std::optional<std::vector<double>> Workcell::state_shares(engine::Time now) const {
  return resource_states_.front().shares(now);
}

std::vector<LineResult::Machine> Workcell::part_states(engine::Time now) const {
  std::vector<LineResult::Machine> out;
  for (std::size_t r = 0; r < spec_.resources.size(); ++r) {
    out.push_back({resource_names_[r], resource_states_[r].shares(now)});
  }
  return out;
}

void Workcell::reset(engine::Time now) {
  CropCell::reset(now);
  for (auto& s : resource_states_) s.reset(now);
}

std::size_t Workcell::first_due(std::size_t r) const {
  const std::vector<FailureMode>& modes = modes_[r];
  const bool calendar = calendar_[r];
  std::size_t first = 0;
  for (std::size_t m = 1; m < modes.size(); ++m) {
    const bool sooner = calendar ? modes[m].failure_at < modes[first].failure_at
                                 : modes[m].until_failure < modes[first].until_failure;
    if (sooner) first = m;
  }
  return first;
}

void Workcell::watch(std::size_t r, std::size_t m) {
  // A mode that fell due during another's repair is met at once.
  const engine::Time at = modes_[r][m].failure_at;
  sim_.schedule(std::max(at, sim_.now()), [this, r, m, at] {
    FailureMode& mode = modes_[r][m];
    // An operation in progress meets the failure itself; a later time supersedes this one.
    if (mode.failure_at != at || working_[r]) return;
    // A failure while the resource waits: down from now, whatever it waits for, and its next
    // operation starts only once it is repaired. A mode falling due during another's repair
    // lengthens it by its own repair time; each mode's next failure counts from the end of
    // its own repair time.
    const engine::Time repair = mode.spec->time_to_repair.sample_time(mode.repairs);
    const bool down = sim_.now() < down_until_[r];
    down_until_[r] = (down ? down_until_[r] : sim_.now()) + repair;
    if (!down) resource_states_[r].set(sim_.now(), MachineState::failed);
    mode.failure_at = at + repair + mode.spec->time_to_failure.sample_time(mode.failures);
    watch(r, m);
    const engine::Time back = down_until_[r];
    sim_.schedule(back, [this, r, back] {
      if (down_until_[r] == back && !working_[r]) resource_states_[r].set(sim_.now(), wanted_[r]);
    });
  });
}

void Workcell::follow_hours() {
  off_shift_ = !hours_->working(sim_.now());
  for (std::size_t r = 0; r < resource_states_.size(); ++r) {
    engine::StateTimer& timer = resource_states_[r];
    if (timer.current() == MachineState::failed) continue;
    std::size_t s = on_shift_[r];
    if (off_shift_ && (s == MachineState::starved || s == MachineState::blocked)) {
      s = MachineState::idle;
    }
    if (timer.current() != s) timer.set(sim_.now(), s);
  }
  const engine::Time next =
      off_shift_ ? hours_->next_start(sim_.now()) : hours_->next_end(sim_.now());
  sim_.schedule(next, [this] { follow_hours(); });
}

engine::Process Workcell::run() {
  if (hours_) {
    on_shift_.assign(spec_.resources.size(), MachineState::starved);
    follow_hours();
  }
  for (std::size_t r = 0; r < spec_.resources.size(); ++r) {
    for (std::size_t m = 0; calendar_[r] && m < modes_[r].size(); ++m) watch(r, m);
    processes_.push_back(perform(r));
    sim_.start(processes_.back(), resource_names_[r]);
  }
  co_return;
}

void Workcell::show(std::size_t resource, std::size_t s) {
  if (calendar_[resource]) {
    // Down in calendar time while it waited: failed until the repair's end, then what it
    // waits for.
    wanted_[resource] = s;
    if (s != MachineState::failed && sim_.now() < down_until_[resource]) return;
  }
  if (hours_) [[unlikely]] {
    on_shift_[resource] = s;
    if (off_shift_ && (s == MachineState::starved || s == MachineState::blocked)) {
      s = MachineState::idle;
    }
  }
  engine::StateTimer& timer = resource_states_[resource];
  if (timer.current() != s) timer.set(sim_.now(), s);
}

Workcell::FailureMode& Workcell::due_mode(std::size_t resource) {
  std::vector<FailureMode>& modes = modes_[resource];
  return modes[modes.size() == 1 ? 0 : first_due(resource)];
}

engine::Time Workcell::to_failure(std::size_t resource, const FailureMode& mode) const {
  return calendar_[resource] ? std::max(mode.failure_at - sim_.now(), engine::Time::zero())
                             : mode.until_failure;
}

// With several modes the first to fall due stops the operation; it resumes after the repair,
// and the next failure counts from the repair's end. In working time the clock is the work
// left to the failure; in calendar time (which takes no crew) the failure's date: one that
// fell due during another's repair is repaired at once after it, and each mode's next failure
// counts from the end of its own repair time. Returns with `left` what remains after the last
// failure that fell within it.
engine::Process Workcell::work_through_failures(std::size_t resource, engine::Time& left) {
  using engine::Time;
  const bool calendar = calendar_[resource];
  std::vector<FailureMode>& modes = modes_[resource];
  for (;;) {
    FailureMode& mode = due_mode(resource);
    const Time until = to_failure(resource, mode);
    if (left < until) co_return;
    co_await sim_.delay(until);
    left -= until;
    if (!calendar) {
      for (FailureMode& m : modes) m.until_failure -= until;
    }
    // Failed from the failure on, also while it waits for a technician of its crew.
    show(resource, MachineState::failed);
    std::optional<engine::Lease> technician;
    if (mode.technicians) technician.emplace(co_await mode.technicians->acquire());
    const Time repair = mode.spec->time_to_repair.sample_time(mode.repairs);
    co_await sim_.delay(repair);
    technician.reset();
    show(resource, MachineState::busy);
    const Time next = mode.spec->time_to_failure.sample_time(mode.failures);
    if (calendar) {
      mode.failure_at += repair + next;
      watch(resource, std::size_t(&mode - modes.data()));
    } else {
      mode.until_failure = next;
    }
  }
}

engine::Process Workcell::perform(std::size_t resource) {
  using engine::Time;
  const std::string& who = resource_names_[resource];
  // Each resource has its own row; the cell's row is its first resource's (state_shares).
  const bool calendar = calendar_[resource];
  const bool breaks = !modes_[resource].empty();
  // Its state: the plain case here, calendar failures and working hours in show().
  engine::StateTimer& timer = resource_states_[resource];
  const bool plain = !calendar && !hours_;
  auto state = [&](std::size_t s) __attribute__((always_inline)) {
    if (!plain) {
      show(resource, s);
    } else if (timer.current() != s) {
      timer.set(sim_.now(), s);
    }
  };
  std::uint32_t instant_ops = 0;
  // The outcomes an operation decided, for as many items as it handles: outside the frame,
  // whose every resume would otherwise spread over its 512 bytes' cache lines.
  Verdict* const decided = decided_[resource].data();
  // Traced as the item of each operation: the first item this resource last took; the plan
  // cycle for a resource that takes none (a conveyor's index).
  std::optional<std::uint64_t> holding;
  const std::vector<WorkcellStep>& steps = (*steps_)[resource];
  const std::uint64_t plan_cycles = plan_.cycles();
  for (std::uint64_t cycle = 0;; ++cycle) {
    for (const WorkcellStep& st : steps) {
      // Starved only for a wait that has to wait: no time passes at one that does not.
      for (std::uint32_t i = st.waits_begin; i < st.waits_end; ++i) {
        Wait& w = *wait_refs_[i];
        if (w.tokens.count() == 0) state(MachineState::starved);
        co_await w.tokens.take();
        if (w.lagged()) {
          const Time ready = w.ready.front();
          w.ready.pop_front();
          if (ready > sim_.now()) {
            state(MachineState::starved);
            co_await sim_.delay(ready - sim_.now());
          }
        }
      }
      if (st.takes) {
        for (std::uint32_t k = 0; k < st.items; ++k) {
          // The input directly: take() would set the crop cell's own timer, which a workcell
          // does not report.
          if (!in_->supplied()) state(MachineState::starved);
          const Item item = co_await in_->get();
          if (k == 0) holding = item.id;
          held_.push_back(item);
          if (arrived_.awaited()) arrived_.give();
        }
      }
      // Down while it waited: a further mode falling due meanwhile lengthens the repair.
      while (calendar && sim_.now() < down_until_[resource]) {
        co_await sim_.delay(down_until_[resource] - sim_.now());
      }
      // Outside its working hours the cell starts no operation (the one under way finished).
      if (hours_ && !hours_->working(sim_.now())) [[unlikely]] {
        state(MachineState::idle);
        co_await sim_.delay(hours_->next_start(sim_.now()) - sim_.now());
      }
      state(MachineState::busy);
      const Time t0 = sim_.now();
      Time left = draw(st);
      if (st.outcome) {
        // The items' outcomes, drawn now: the failed ones' retries lengthen the operation.
        // The slots act together, so it takes as many rounds as its most tried item.
        std::uint32_t rounds = 1;
        for (std::uint32_t k = 0; k < st.items; ++k) {
          rounds = std::max(rounds, decide(st.retries, decided[k]));
        }
        for (std::uint32_t r = 1; r < rounds; ++r) {
          left += st.retry_time + draw(st);
        }
        if (st.clears) {
          for (std::uint32_t k = 0; k < st.items; ++k) {
            if (decided[k].failure != 0) {
              left += st.clearing_time;
              break;
            }
          }
        }
      }
      if (breaks) {
        // A failure within the operation stops it for the repair (work_through_failures); in
        // working time, every mode's clock then runs on through what is left.
        if (calendar) working_[resource] = true;
        if (left >= to_failure(resource, due_mode(resource))) {
          co_await work_through_failures(resource, left);
        }
        if (!calendar) {
          for (FailureMode& m : modes_[resource]) m.until_failure -= left;
        }
      }
      // An operation of no duration (a hand-over in turn) is no kernel event; every 1024th in a
      // row still is, so that a circle of them meets the kernel's check for time standing still.
      if (left != Time::zero() || ++instant_ops == 1024) {
        instant_ops = 0;
        co_await sim_.delay(left);
      }
      if (calendar) working_[resource] = false;
      if (sim_.trace()) {
        const char* activity = st.shift ? shift_names_[st.operation].c_str()
                                        : spec_.operations[st.operation].name.c_str();
        record_trace(who, t0, activity, holding ? *holding : cycle * plan_cycles + st.cycle);
      }
      // Counted as they are delivered, good or not: an attempt, a failure and a good item are
      // one item leaving the cell, at one moment.
      if (st.outcome) {
        for (std::uint32_t k = 0; k < st.items; ++k) verdicts_.push_back(decided[k]);
      }
      if (st.delivers) {
        bool blocked = false;
        for (std::uint32_t k = 0; k < st.items; ++k) {
          // An item taken by another resource that has not taken it yet: wait for a take.
          while (held_.empty()) {
            co_await arrived_.take();
          }
          const Item item = held_.front();
          held_.pop_front();
          // Without an outcome operation every item is good.
          Verdict verdict;
          if (decides_ && !verdicts_.empty()) {
            verdict = verdicts_.front();
            verdicts_.pop_front();
          }
          count_attempt();
          // The root lumps' integrity is the crop's, at the cell's pace, for every transplant.
          if (seedling_) record_quality(0, seedling_->integrity_pct());
          // Where the item goes, and as what: one put for every kind, so that the frame holds
          // one awaiter for them all.
          Outlet* to = out_;
          Item sent = item;
          if (verdict.failure != 0) {
            count_failure(verdict.failure - 1, failed_out_ != nullptr);
            if (sim_.trace()) [[unlikely]]
              trace_failure(who, verdict.failure - 1, item.id);
            // Without a reject bin or rework station the item is scrapped where it failed.
            if (failed_out_ == nullptr) continue;
            to = failed_out_;
            sent.reworked = 1;
            if (outcome_at_) sent.attributes[*outcome_at_] = std::uint8_t(verdict.failure);
          } else {
            count_good();
            if (broccoli_) record_quality(0, verdict.damaged ? 0.0 : 1.0);
            if (outcome_at_) [[unlikely]]
              sent.attributes[*outcome_at_] = 0;
          }
          // Blocked from the first put that waits to the end of the deliveries (a reject bin
          // or rework station without room too): no time passes at a put that does not.
          if (!blocked && !to->accepts_now(sent)) {
            state(MachineState::blocked);
            blocked = true;
          }
          co_await to->put(sent);
        }
        if (blocked) state(MachineState::busy);
      }
      for (std::uint32_t i = st.waits_end; i < st.raises_end; ++i) {
        Wait& w = *wait_refs_[i];
        if (w.lagged()) w.ready.push_back(sim_.now() + w.lag);
        w.tokens.give();
      }
    }
  }
}

}  // namespace cropline::models
