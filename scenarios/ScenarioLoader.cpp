#include "scenarios/ScenarioLoader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "engine/Simulation.hpp"
#include "models/calibration/BroccoliCalibration.hpp"
#include "models/calibration/Fitted.hpp"
#include "models/calibration/KaleCalibration.hpp"
#include "models/line/LineError.hpp"
#include "models/line/LineGraph.hpp"
#include "scenarios/Quantity.hpp"
#include "scenarios/ScenarioError.hpp"
#include "scenarios/Suggestion.hpp"
#include "scenarios/TableReader.hpp"

namespace cropline::scenarios {
namespace {

using engine::Time;
using models::LineSpec;
using Need = TableReader::Need;

const std::vector<std::string> kKpis = {"throughput_per_h", "wip",          "time_in_system_s",
                                        "completed",        "scrapped",     "attempts_per_h",
                                        "good_per_h",       "success_rate", "cycle_time_s",
                                        "failures",         "quality"};

class Loader {
 public:
  Loader(std::string path, std::vector<Diagnostic>& out) : path_(std::move(path)), out_(out) {}

  void load(const toml::table& root, Scenario& s) {
    TableReader top(root, "the scenario", out_, path_);
    if (const toml::table* t = top.table("scenario", Need::required)) {
      TableReader r(*t, "[scenario]", out_, path_);
      s.name = r.string("name", Need::required).value_or("");
      s.description = r.string("description", Need::optional).value_or("");
      r.finish();
    }
    if (const toml::table* t = top.table("run", Need::required)) read_run(*t, s.run);
    if (const toml::node* n = top.node("component")) {
      if (!n->is_array_of_tables()) {
        top.error_at(*n, "'component' must be an array of tables, written [[component]]");
      } else {
        for (const toml::node& c : *n->as_array()) read_component(*c.as_table(), s.line);
      }
    } else {
      top.error_here(
          "the scenario has no [[component]] tables: a line needs at least a "
          "source, a machine and a sink");
    }
    if (const toml::node* n = top.node("transfer")) {
      if (!n->is_array_of_tables()) {
        top.error_at(*n, "'transfer' must be an array of tables, written [[transfer]]");
      } else {
        for (const toml::node& t : *n->as_array()) read_transfer(*t.as_table(), s.line);
      }
    }
    if (const toml::table* t = top.table("shifts", Need::optional)) read_shifts(*t, s.line);
    if (const toml::table* t = top.table("output", Need::optional)) read_output(*t, s);
    top.finish();
    if (out_.empty()) check_graph(s.line);
  }

 private:
  void read_run(const toml::table& t, RunSpec& run) {
    TableReader r(t, "[run]", out_, path_);
    const auto horizon = r.quantity("horizon", Dimension::time, Need::optional);
    const auto items = r.integer("items", Need::optional, 1);
    if (r.node("horizon") && r.node("items")) {
      r.error_at(*r.node("items"), "[run] takes either 'horizon' or 'items', not both");
    } else if (!r.node("horizon") && !r.node("items")) {
      r.error_here("[run] needs 'horizon' (a time such as \"8 h\") or 'items' (a count)");
    }
    if (horizon) run.horizon = Time::seconds(*horizon);
    if (items) run.items = static_cast<std::uint64_t>(*items);
    if (auto w = r.quantity("warmup", Dimension::time, Need::optional, false)) {
      run.warmup = Time::seconds(*w);
    }
    if (auto n = r.integer("replications", Need::optional, 1)) run.replications = std::uint64_t(*n);
    if (auto n = r.integer("seed", Need::optional, 0)) run.seed = static_cast<std::uint64_t>(*n);
    run.parameter_uncertainty = r.boolean("parameter_uncertainty", Need::optional).value_or(false);
    run.deterministic = r.boolean("deterministic", Need::optional).value_or(false);
    r.finish();
  }

  void read_component(const toml::table& t, LineSpec& line) {
    const std::size_t index = line.components.size() + 1;
    TableReader probe(t, fmt::format("component {}", index), out_, path_);
    const auto name = probe.string("name", Need::required);
    const auto type = probe.choice("type",
                                   {"source", "buffer", "station", "conveyor", "sink",
                                    "kale_harvester", "broccoli_picker", "seedling_transplanter"},
                                   Need::required);
    if (!name || !type) {
      // Keep the name, so that transfers to it do not report a second, misleading error.
      if (name) {
        names_.push_back(*name);
        component_at_.emplace(*name, t.source());
      }
      return;  // other keys cannot be judged without the type
    }
    TableReader r(t, fmt::format("{} '{}'", *type, *name), out_, path_);
    (void)r.node("name");
    (void)r.node("type");
    if (const auto seen = component_at_.find(*name); seen != component_at_.end()) {
      r.error_at(*t.get("name"), fmt::format("component '{}' is declared twice (first at line {})",
                                             *name, seen->second.begin.line));
    }
    component_at_.emplace(*name, t.source());
    names_.push_back(*name);
    component_sources_.push_back(t.source());

    if (*type == "source") {
      models::Source::Spec s{*name, models::Source::Mode::saturated, {}, {}, {}};
      const bool has_ia = r.node("interarrival") != nullptr;
      const bool has_schedule = r.node("schedule") != nullptr;
      const bool saturated = r.boolean("saturated", Need::optional).value_or(false);
      if (int(has_ia) + int(has_schedule) + int(saturated) != 1) {
        r.error_here(
            fmt::format("{} needs exactly one of 'interarrival', 'schedule' or "
                        "'saturated = true'",
                        r.context()));
      }
      if (has_ia) {
        s.mode = models::Source::Mode::interarrival;
        s.interarrival = r.distribution("interarrival", Dimension::time, Need::required);
      }
      if (has_schedule) {
        s.mode = models::Source::Mode::schedule;
        if (const toml::array* a = r.array("schedule", Need::required)) {
          Time last = Time::zero();
          for (const toml::node& n : *a) {
            std::string problem;
            const auto v = n.is_string()
                               ? Quantity::parse(n.as_string()->get(), Dimension::time, problem)
                               : std::nullopt;
            if (!v) {
              r.error_at(n, fmt::format("'schedule' of {} holds times such as \"2.5 s\"{}",
                                        r.context(), problem.empty() ? "" : ": " + problem));
              continue;
            }
            const Time at = Time::seconds(*v);
            if (at < last) {
              r.error_at(n,
                         fmt::format("'schedule' of {} must be in ascending order", r.context()));
            }
            last = at;
            s.schedule.push_back(at);
          }
        }
      }
      if (auto lim = r.integer("limit", Need::optional, 1)) s.limit = std::uint64_t(*lim);
      line.components.emplace_back(std::move(s));
    } else if (*type == "buffer") {
      models::Buffer::Spec b{*name, models::Buffer::unbounded};
      const toml::node* cap = r.node("capacity");
      if (cap == nullptr) {
        r.error_here(
            fmt::format("{} is missing 'capacity' (a whole number of parts, or "
                        "\"unbounded\")",
                        r.context()));
      } else if (cap->is_string() && cap->as_string()->get() == "unbounded") {
      } else if (auto c = r.integer("capacity", Need::required, 1)) {
        b.capacity = static_cast<std::size_t>(*c);
      }
      line.components.emplace_back(std::move(b));
    } else if (*type == "station") {
      models::Station::Spec m{*name, engine::Distribution::constant(1.0), 1, {}, {}};
      if (auto d = r.distribution("process_time", Dimension::time, Need::required)) {
        m.process_time = *d;
      }
      if (auto n = r.integer("servers", Need::optional, 1)) m.servers = std::size_t(*n);
      if (const toml::table* b = r.table("breakdowns", Need::optional)) {
        m.breakdowns = read_breakdowns(*b, r.context());
      }
      line.components.emplace_back(std::move(m));
    } else if (*type == "conveyor") {
      models::Conveyor::Spec c{*name, models::Conveyor::Kind::accumulating, 1, 1, 1, {}};
      const auto kind =
          r.choice("kind", {"accumulating", "non_accumulating", "indexing"}, Need::required);
      c.kind = kind == "indexing"           ? models::Conveyor::Kind::indexing
               : kind == "non_accumulating" ? models::Conveyor::Kind::non_accumulating
                                            : models::Conveyor::Kind::accumulating;
      const auto length = r.quantity("length", Dimension::length, Need::required);
      const auto pitch = r.quantity("pitch", Dimension::length, Need::required);
      if (length) c.length_m = *length;
      if (pitch) c.pitch_m = *pitch;
      if (length && pitch && *length + 1e-12 < *pitch) {
        r.error_at(*r.node("length"),
                   fmt::format("{} is shorter than its pitch: it could hold no item", r.context()));
      }
      if (kind == "indexing") {
        if (auto it = r.quantity("index_time", Dimension::time, Need::required)) {
          c.index_time = Time::seconds(*it);
        }
      } else if (auto v = r.quantity("speed", Dimension::speed, Need::required)) {
        c.speed_m_s = *v;
      }
      line.components.emplace_back(std::move(c));
    } else if (*type == "kale_harvester") {
      line.components.emplace_back(read_kale(r, *name));
    } else if (*type == "broccoli_picker") {
      line.components.emplace_back(read_broccoli(r, *name));
    } else if (*type == "seedling_transplanter") {
      line.components.emplace_back(read_seedling(r, *name));
    } else {
      line.components.emplace_back(models::Sink::Spec{*name});
    }
    r.finish();
  }

  // A problem that only a model can see (a speed outside its data) is reported at the
  // component's table.
  template <class F>
  void guarded(TableReader& r, const std::string& name, F check) {
    try {
      check();
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      // Models name their component themselves; add the context only where they do not.
      r.error_here(what.find("'" + name + "'") != std::string::npos
                       ? what
                       : fmt::format("{}: {}", r.context(), what));
    }
  }

  // Angles come in radians; the models speak degrees. Rounded, so that "120 deg/s" stays 120.
  static double degrees(double radians) {
    return std::round(radians * 180 / std::numbers::pi * 1e9) / 1e9;
  }

  models::KaleHarvester::Spec read_kale(TableReader& r, const std::string& name) {
    models::KaleHarvester::Spec k;
    k.name = name;
    k.crop = models::KaleCrop::mature_greenhouse();
    if (auto n = r.integer("grippers", Need::optional, 1)) k.grippers = std::size_t(*n);
    if (auto n = r.integer("arms", Need::optional, 1)) k.arms = std::size_t(*n);
    if (auto t = r.quantity("pipeline_index_time", Dimension::time, Need::optional, false))
      k.pipeline_index_s = *t;
    if (auto w = r.quantity("finger_speed", Dimension::angular_speed, Need::required)) {
      k.crop.finger_speed_deg_s = degrees(*w);
    }
    if (auto a = r.quantity("finger_rotation", Dimension::angle, Need::optional)) {
      k.finger_rotation_deg = degrees(*a);
    }
    if (const toml::node* s = r.node("arm_speed")) {
      if (!(s->is_string() && s->as_string()->get() == "calibrated")) {
        if (auto f = r.quantity("arm_speed", Dimension::ratio, Need::required)) {
          if (*f > 1) {
            r.error_at(*s, fmt::format("'arm_speed' of {} is a share of the arm's 300 deg/s "
                                       "and cannot exceed 100 %",
                                       r.context()));
          }
          k.speed_override = *f;
        }
      }
    }
    const auto policy = r.choice("failure_policy", {"skip", "retry"}, Need::optional);
    if (policy == "retry") k.policy = models::GripperHead::FailurePolicy::retry;
    if (auto n = r.integer("max_retries", Need::optional, 0)) k.max_retries = std::size_t(*n);
    if (const toml::array* w = r.array("inclination_weights", Need::optional)) {
      if (w->size() != 4) {
        r.error_at(*w, fmt::format("'inclination_weights' of {} needs 4 weights (30-45, 45-60, "
                                   "60-75, 75-90 deg), found {}",
                                   r.context(), w->size()));
      } else {
        for (std::size_t i = 0; i < 4; ++i) {
          const toml::node& x = (*w)[i];
          if (!(x.is_integer() || x.is_floating_point()) || x.value<double>().value_or(-1) < 0) {
            r.error_at(x, fmt::format("'inclination_weights' of {} must be non-negative numbers",
                                      r.context()));
          } else {
            k.crop.inclination_weights[i] = *x.value<double>();
          }
        }
      }
    }
    if (auto d = r.distribution("stalk_diameter", Dimension::length, Need::optional)) {
      k.crop.stalk_diameter_mm = d->scaled(1000);
    }
    if (auto m = r.distribution("mass", Dimension::mass, Need::optional))
      k.crop.mass_g = m->scaled(1000);
    k.crop.allow_extrapolation = r.boolean("allow_extrapolation", Need::optional).value_or(false);
    guarded(r, name,
            [&] { (void)models::KaleCrop(k.crop, models::fitted<models::KaleCalibration>()); });
    if (k.crop.allow_extrapolation &&
        (k.crop.finger_speed_deg_s < 20 || k.crop.finger_speed_deg_s > 100)) {
      warnings_.push_back(
          fmt::format("kale_harvester '{}': finger speed {} deg/s is outside the "
                      "measured 20..100 deg/s (extrapolated)",
                      name, k.crop.finger_speed_deg_s));
    }
    return k;
  }

  models::BroccoliPicker::Spec read_broccoli(TableReader& r, const std::string& name) {
    models::BroccoliPicker::Spec b;
    b.name = name;
    if (auto v = r.quantity("arm_speed", Dimension::speed, Need::required)) b.arm_speed_m_s = *v;
    if (r.choice("time_model", {"table", "fit"}, Need::optional) == "fit") {
      b.time_model = models::BroccoliCalibration::TimeModel::fit;
    }
    b.allow_extrapolation = r.boolean("allow_extrapolation", Need::optional).value_or(false);
    if (auto d = r.distribution("ball_diameter", Dimension::length, Need::optional)) {
      b.diameter_mm = d->scaled(1000);
    }
    guarded(r, name, [&] {
      const auto& cal = models::fitted<models::BroccoliCalibration>();
      (void)cal.cycle_time(b.arm_speed_m_s, b.time_model, b.allow_extrapolation);
      (void)models::BroccoliCrop(b.diameter_mm, cal);
      if (b.arm_speed_m_s < cal.min_speed() - 1e-12 || b.arm_speed_m_s > cal.max_speed() + 1e-12) {
        warnings_.push_back(
            fmt::format("broccoli_picker '{}': arm speed {} m/s is outside the "
                        "measured {}..{} m/s (extrapolated with the a + b/v fit)",
                        name, b.arm_speed_m_s, cal.min_speed(), cal.max_speed()));
      }
    });
    return b;
  }

  models::SeedlingTransplanter::Spec read_seedling(TableReader& r, const std::string& name) {
    models::SeedlingTransplanter::Spec s;
    s.name = name;
    if (const toml::node* n = r.node("tray_cells")) {
      if (auto c = r.integer("tray_cells", Need::required, 1)) {
        if (*c != 128 && *c != 72) {
          r.error_at(
              *n, fmt::format("'tray_cells' of {} must be 128 or 72, found {}", r.context(), *c));
        }
        s.crop.tray_cells = static_cast<int>(*c);
      }
    }
    if (auto c = r.choice("crop", {"tomato", "cucumber", "pepper"}, Need::required))
      s.crop.crop = *c;
    if (auto f = r.quantity("frequency", Dimension::frequency, Need::required)) {
      s.crop.frequency_per_min = *f * 60;
    }
    if (auto f = r.quantity("spring_force", Dimension::force, Need::optional))
      s.crop.spring_force_n = *f;
    if (auto d = r.quantity("penetration_depth", Dimension::length, Need::optional)) {
      s.crop.depth_mm = *d * 1000;
    }
    if (auto t = r.quantity("tray_index_time", Dimension::time, Need::optional, false))
      s.tray_index_s = *t;
    if (auto t = r.quantity("pot_index_time", Dimension::time, Need::optional, false))
      s.pot_index_s = *t;
    if (auto n = r.integer("destination_per_row", Need::optional, 1))
      s.destination_per_row = int(*n);
    if (auto p = r.quantity("pot_pitch", Dimension::length, Need::optional, false))
      s.pot_pitch_m = *p;
    std::vector<std::string> orders;
    for (const auto o : models::SeedlingTransplanter::kPickingOrders)
      orders.emplace_back(models::SeedlingTransplanter::order_name(o));
    if (const auto order = r.choice("picking_order", orders, Need::optional)) {
      for (const auto o : models::SeedlingTransplanter::kPickingOrders) {
        if (*order == models::SeedlingTransplanter::order_name(o)) s.picking_order = o;
      }
    }
    s.crop.allow_extrapolation = r.boolean("allow_extrapolation", Need::optional).value_or(false);
    if (auto v = r.quantity("gantry_speed", Dimension::speed, Need::optional))
      s.x.max_speed = s.y.max_speed = *v;
    if (auto a = r.quantity("gantry_acceleration", Dimension::acceleration, Need::optional)) {
      s.x.max_acceleration = s.y.max_acceleration = *a;
    }
    if (auto j = r.quantity("gantry_jerk", Dimension::jerk, Need::optional))
      s.x.max_jerk = s.y.max_jerk = *j;
    if (out_.empty()) {
      guarded(r, name, [&] {
        engine::Simulation probe;
        models::FlowStats flow;
        (void)models::SeedlingTransplanter(probe, s, flow);
      });
    }
    return s;
  }

  std::optional<models::BreakdownSpec> read_breakdowns(const toml::table& t,
                                                       const std::string& owner) {
    TableReader r(t, fmt::format("'breakdowns' of {}", owner), out_, path_);
    const auto ttf = r.distribution("time_to_failure", Dimension::time, Need::required);
    const auto ttr = r.distribution("time_to_repair", Dimension::time, Need::required);
    const auto clock = r.choice("clock", {"working", "calendar"}, Need::optional);
    const auto after = r.choice("after_repair", {"resume", "restart", "scrap"}, Need::optional);
    r.finish();
    if (!ttf || !ttr) return std::nullopt;
    models::BreakdownSpec b{*ttf, *ttr, models::BreakdownSpec::Clock::working,
                            models::BreakdownSpec::AfterRepair::resume};
    if (clock == "calendar") b.clock = models::BreakdownSpec::Clock::calendar;
    if (after == "restart") b.after_repair = models::BreakdownSpec::AfterRepair::restart;
    if (after == "scrap") b.after_repair = models::BreakdownSpec::AfterRepair::scrap;
    return b;
  }

  void read_transfer(const toml::table& t, LineSpec& line) {
    TableReader r(t, fmt::format("transfer {}", line.transfers.size() + 1), out_, path_);
    const auto from = r.string("from", Need::required);
    const auto to = r.string("to", Need::required);
    r.finish();
    transfer_sources_.push_back(t.source());
    for (const auto& [key, value] : {std::pair{"from", from}, std::pair{"to", to}}) {
      if (value && !component_at_.contains(*value)) {
        const auto guess = Suggestion::closest(*value, names_);
        r.error_at(*t.get(key),
                   fmt::format("{} names unknown component '{}'{}", r.context(), *value,
                               guess ? fmt::format("; did you mean '{}'?", *guess) : ""));
      }
    }
    line.transfers.push_back({from.value_or(""), to.value_or("")});
  }

  void read_shifts(const toml::table& t, LineSpec& line) {
    TableReader r(t, "[shifts]", out_, path_);
    const auto period = r.quantity("period", Dimension::time, Need::required);
    const toml::array* windows = r.array("windows", Need::required);
    r.finish();
    if (!period || !windows) return;
    std::vector<models::ShiftCalendar::Window> ws;
    for (const toml::node& w : *windows) {
      const toml::array* pair = w.as_array();
      std::string p1, p2;
      std::optional<double> a, b;
      if (pair && pair->size() == 2 && (*pair)[0].is_string() && (*pair)[1].is_string()) {
        a = Quantity::parse((*pair)[0].as_string()->get(), Dimension::time, p1);
        b = Quantity::parse((*pair)[1].as_string()->get(), Dimension::time, p2);
      }
      if (!a || !b) {
        r.error_at(w,
                   "each shift window is a pair of times from the start of the period, such "
                   "as [\"6 h\", \"14 h\"]");
        continue;
      }
      ws.emplace_back(Time::seconds(*a), Time::seconds(*b));
    }
    if (ws.size() != windows->size()) return;
    try {
      line.shifts = models::ShiftCalendar(Time::seconds(*period), ws);
    } catch (const std::invalid_argument& e) {
      r.error_at(*windows, fmt::format("[shifts]: {}", e.what()));
    }
  }

  void read_output(const toml::table& t, Scenario& s) {
    TableReader r(t, "[output]", out_, path_);
    if (const toml::array* k = r.array("kpis", Need::optional)) {
      for (const toml::node& n : *k) {
        const std::string v = n.is_string() ? n.as_string()->get() : "";
        if (std::find(kKpis.begin(), kKpis.end(), v) == kKpis.end()) {
          const auto guess = Suggestion::closest(v, kKpis);
          r.error_at(n, fmt::format("unknown KPI '{}' in [output]{}", v,
                                    guess ? fmt::format("; did you mean '{}'?", *guess) : ""));
        } else {
          s.kpis.push_back(v);
        }
      }
    }
    s.trace = r.boolean("trace", Need::optional).value_or(false);
    r.finish();
  }

  void check_graph(const LineSpec& line) {
    try {
      const models::LineGraph graph(line);
    } catch (const models::LineError& e) {
      toml::source_region where;
      if (e.component() && *e.component() < component_sources_.size()) {
        where = component_sources_[*e.component()];
      } else if (e.transfer() && *e.transfer() < transfer_sources_.size()) {
        where = transfer_sources_[*e.transfer()];
      } else {
        where.begin = {1, 1};
      }
      out_.push_back({path_, where.begin.line, where.begin.column, e.what()});
    }
  }

  std::string path_;
  std::vector<Diagnostic>& out_;

 public:
  std::vector<std::string> warnings_;

 private:
  std::map<std::string, toml::source_region> component_at_;
  std::vector<std::string> names_;
  std::vector<toml::source_region> component_sources_;
  std::vector<toml::source_region> transfer_sources_;
};

}  // namespace

Scenario ScenarioLoader::load_string(std::string_view text, const std::string& path) {
  std::vector<Diagnostic> out;
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    out.push_back({path, 1, 1,
                   "the scenario is empty: expected [scenario], [run], [[component]] and "
                   "[[transfer]] tables"});
    throw ScenarioError(std::move(out));
  }
  if (text.find('\0') != std::string_view::npos) {
    const auto at = text.find('\0');
    const std::string_view before = text.substr(0, at);
    const auto line =
        static_cast<std::uint32_t>(std::count(before.begin(), before.end(), '\n') + 1);
    const auto nl = before.rfind('\n');
    const auto col =
        static_cast<std::uint32_t>(at - (nl == std::string_view::npos ? 0 : nl + 1) + 1);
    out.push_back({path, line, col, "this is not a text file: it holds a NUL byte"});
    throw ScenarioError(std::move(out));
  }
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    out.push_back({path, e.source().begin.line, e.source().begin.column,
                   fmt::format("TOML syntax: {}", e.description())});
    throw ScenarioError(std::move(out));
  }
  Scenario s;
  s.path = path;
  s.text = std::string(text);
  Loader loader(path, out);
  loader.load(root, s);
  s.warnings = loader.warnings_;
  // The run-wide switch reaches every crop cell.
  for (auto& c : s.line.components) {
    std::visit(
        [&](auto& spec) {
          if constexpr (requires { spec.parameter_uncertainty; }) {
            spec.parameter_uncertainty = s.run.parameter_uncertainty;
          }
        },
        c);
  }
  if (s.run.deterministic) s.make_deterministic();
  if (!out.empty()) throw ScenarioError(std::move(out));
  return s;
}

Scenario ScenarioLoader::load_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ScenarioError({Diagnostic{path, 1, 1, "cannot open the file"}});
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return load_string(buffer.str(), path);
}

}  // namespace cropline::scenarios
