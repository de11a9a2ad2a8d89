#include "scenarios/ScenarioLoader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "models/calibration/CalibrationSet.hpp"
#include "models/calibration/CsvError.hpp"
#include "models/calibration/TrialSchema.hpp"
#include "models/line/ComponentKind.hpp"
#include "models/line/KpiVocabulary.hpp"
#include "models/line/Limits.hpp"
#include "models/line/LineError.hpp"
#include "models/line/LineGraph.hpp"
#include "scenarios/InputFile.hpp"
#include "scenarios/QuantityParser.hpp"
#include "scenarios/ScenarioError.hpp"
#include "scenarios/Suggestion.hpp"
#include "scenarios/TableReader.hpp"
#include "scenarios/TomlParameters.hpp"
#include "scenarios/TomlText.hpp"

namespace cropline::scenarios {
namespace {

using engine::Time;
using models::LineSpec;
using Need = TableReader::Need;

class Loader {
 public:
  Loader(std::string path, std::string base_dir, std::vector<Diagnostic>& out)
      : path_(std::move(path)), base_dir_(std::move(base_dir)), out_(out) {}

  void load(const toml::table& root, Scenario& s) {
    TableReader top(root, "the scenario", out_, path_);
    // A sweep where a scenario belongs would otherwise be told of every table it lacks.
    if (const auto sweep = root.find("sweep");
        sweep != root.end() && !root.contains("scenario") && !root.contains("component")) {
      top.error_at(sweep->first.source(),
                   "this file is a sweep (it has [sweep]), not a scenario: a sweep runs with "
                   "'cropline batch SWEEP --db FILE'");
      return;
    }
    if (const toml::table* t = top.table("scenario", Need::required)) {
      TableReader r(*t, "[scenario]", out_, path_);
      s.name = r.name("name", Need::required).value_or("");
      s.description = r.string("description", Need::optional).value_or("");
      r.finish();
    }
    if (const toml::table* t = top.table("run", Need::required)) read_run(*t, s.run);
    if (const toml::node* n = top.node("component")) {
      if (!n->is_array_of_tables()) {
        top.error_at(*n, "'component' must be an array of tables, written [[component]]");
      } else {
        const toml::array& all = *n->as_array();
        if (all.size() > std::size_t(models::Limits::kComponents)) {
          top.error_at(*n, fmt::format("the line has {} components; cropline takes at most {}",
                                       all.size(), models::Limits::kComponents));
        } else {
          for (const toml::node& c : all) read_component(*c.as_table(), s.line);
        }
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
    // Calendars before the crews that name them.
    if (const toml::node* n = top.node("calendar")) {
      if (!n->is_array_of_tables()) {
        top.error_at(*n, "'calendar' must be an array of tables, written [[calendar]]");
      } else {
        for (const toml::node& c : *n->as_array()) read_named_calendar(*c.as_table(), s.line);
      }
    }
    if (const toml::node* n = top.node("crew")) {
      if (!n->is_array_of_tables()) {
        top.error_at(*n, "'crew' must be an array of tables, written [[crew]]");
      } else {
        for (const toml::node& c : *n->as_array()) read_crew(*c.as_table(), s.line);
      }
    }
    if (const toml::table* t = top.table("shifts", Need::optional)) read_shifts(*t, s.line);
    if (const toml::table* t = top.table("output", Need::optional)) read_output(*t, s);
    if (const toml::table* t = top.table("calibration", Need::optional)) {
      read_calibration(*t, s.run);
    }
    top.finish();
    if (out_.empty()) check_graph(s.line);
  }

 private:
  void read_run(const toml::table& t, RunSpec& run) {
    TableReader r(t, "[run]", out_, path_);
    const auto horizon = r.quantity("horizon", Dimension::time, Need::optional);
    const auto items = r.integer("items", Need::optional, 1, models::Limits::kItems);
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
    if (!run.ends_within_the_clock()) {
      r.error_at(*r.node("horizon"),
                 "[run]: warm-up and horizon together are beyond the longest time cropline "
                 "represents (about 292 years)");
    }
    if (auto n = r.integer("replications", Need::optional, 1, models::Limits::kReplications)) {
      run.replications = std::uint64_t(*n);
    }
    if (auto n = r.integer("seed", Need::optional, 0)) run.seed = static_cast<std::uint64_t>(*n);
    run.parameter_uncertainty = r.boolean("parameter_uncertainty", Need::optional).value_or(false);
    if (auto n = r.integer("outer_draws", Need::optional, 2, models::Limits::kOuterDraws)) {
      if (!run.parameter_uncertainty) {
        r.error_at(*r.node("outer_draws"),
                   "'outer_draws' counts posterior draws: it needs parameter_uncertainty = true");
      } else if (std::uint64_t(*n) * run.replications >
                 std::uint64_t(models::Limits::kReplications)) {
        r.error_at(*r.node("outer_draws"),
                   fmt::format("{} outer draws of {} replications are {} runs; a scenario runs at "
                               "most {}",
                               *n, run.replications, std::uint64_t(*n) * run.replications,
                               models::Limits::kReplications));
      }
      run.outer_draws = std::uint64_t(*n);
    }
    if (run.parameter_uncertainty && run.replications < 2) {
      r.error_at(
          r.node("replications") ? *r.node("replications") : *r.node("parameter_uncertainty"),
          "parameter_uncertainty needs at least 2 replications at each draw, to tell the "
          "simulation's own noise from the parameters' spread");
    }
    run.deterministic = r.boolean("deterministic", Need::optional).value_or(false);
    r.finish();
  }

  void read_component(const toml::table& t, LineSpec& line) {
    const std::size_t index = line.components.size() + 1;
    TableReader probe(t, fmt::format("component {}", index), out_, path_);
    const auto name = probe.name("name", Need::required);
    std::vector<std::string> kinds;
    for (const models::ComponentKind* k : models::ComponentKinds::all()) {
      kinds.emplace_back(k->name);
    }
    const auto type = probe.choice("type", kinds, Need::required);
    if (!name || !type) {
      // Keep the name (even one refused), so that transfers to it do not report a second,
      // misleading error.
      const toml::node* raw = t.get("name");
      if (raw && raw->is_string()) {
        names_.push_back(raw->as_string()->get());
        component_at_.emplace(raw->as_string()->get(), t.source());
      }
      return;  // other keys cannot be judged without the type
    }
    TomlParameters r(t, fmt::format("{} '{}'", *type, *name), out_, path_, warnings_);
    (void)r.has("name");
    (void)r.has("type");
    if (const auto seen = component_at_.find(*name); seen != component_at_.end()) {
      r.error("name", fmt::format("component '{}' is declared twice (first at line {})", *name,
                                  seen->second.begin.line));
    }
    component_at_.emplace(*name, t.source());
    names_.push_back(*name);
    std::vector<std::string> rules(models::RouteRules::names().begin(),
                                   models::RouteRules::names().end());
    const std::optional<std::string> route =
        r.choice("route", rules, models::ParameterReader::Need::optional);
    if (route) line.routes[*name] = *models::RouteRules::parse(*route);
    if (const auto a = r.string("route_attribute", models::ParameterReader::Need::optional)) {
      line.route_attributes[*name] = *a;
    }
    std::vector<std::string> merges(models::MergeRules::names().begin(),
                                    models::MergeRules::names().end());
    if (const auto merge = r.choice("merge", merges, models::ParameterReader::Need::optional)) {
      line.merges[*name] = *models::MergeRules::parse(*merge);
    }
    if (const auto to = r.string("failed_to", models::ParameterReader::Need::optional)) {
      if (*to == "in_place") {
        line.failed_in_place.insert(*name);
      } else {
        line.failed_to[*name] = *to;
      }
    }
    if (const auto a = r.string("outcome_attribute", models::ParameterReader::Need::optional)) {
      line.outcome_attributes[*name] = *a;
    }
    if (const auto c = r.string("calendar", models::ParameterReader::Need::optional)) {
      line.component_calendars[*name] = *c;
    }
    if (auto m = r.table("maintenance", models::ParameterReader::Need::optional)) {
      using Bound = models::ParameterReader::Bound;
      const auto every = m->time("every", models::ParameterReader::Need::required, Bound::positive);
      const auto duration =
          m->time("duration", models::ParameterReader::Need::required, Bound::positive);
      const auto from =
          m->time("from", models::ParameterReader::Need::optional, Bound::non_negative);
      if (every && duration) {
        try {
          line.maintenance.emplace(*name, models::ShiftCalendar::except_every(
                                              *every, *duration, from.value_or(Time::zero())));
        } catch (const std::invalid_argument& e) {
          m->error_here(fmt::format("'maintenance' of {}: {}", r.context(), e.what()));
        }
      }
    }
    if (const auto at = r.point("position", models::ParameterReader::Need::optional)) {
      line.positions[*name] = *at;
    }
    // A component whose parameters have a problem is left out; the line is not checked then.
    if (models::ComponentSpecPtr spec = models::ComponentKinds::find(*type)->read(*name, r)) {
      line.components.push_back(std::move(spec));
      component_sources_.push_back(t.source());
    }
  }

  void read_transfer(const toml::table& t, LineSpec& line) {
    TableReader r(t, fmt::format("transfer {}", line.transfers.size() + 1), out_, path_);
    const auto from = r.string("from", Need::required);
    const auto to = r.string("to", Need::required);
    const auto weight = r.number("weight", Need::optional);
    if (weight && !(*weight > 0 && std::isfinite(*weight))) {
      r.error_at(*t.get("weight"), fmt::format("'weight' of {} must be a positive number, found {}",
                                               r.context(), *weight));
    }
    const auto priority = r.integer("priority", Need::optional, -models::Limits::kRoutePriority,
                                    models::Limits::kRoutePriority);
    const auto input_priority =
        r.integer("input_priority", Need::optional, -models::Limits::kRoutePriority,
                  models::Limits::kRoutePriority);
    std::vector<std::string> when;
    if (const toml::array* a = r.array("when", Need::optional)) {
      for (const toml::node& n : *a) {
        if (const auto* v = n.as_string()) {
          when.push_back(v->get());
        } else {
          r.error_at(n, fmt::format("'when' of {} holds values, written as strings", r.context()));
        }
      }
    }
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
    line.transfers.push_back({from.value_or(""), to.value_or(""), weight.value_or(1.0),
                              int(priority.value_or(0)), int(input_priority.value_or(0)),
                              std::move(when)});
  }

  void read_crew(const toml::table& t, LineSpec& line) {
    TableReader r(t, fmt::format("crew {}", line.crews.size() + 1), out_, path_);
    const auto name = r.name("name", Need::required);
    const auto size = r.integer("size", Need::required, 1, models::Limits::kServers);
    const auto calendar = r.string("calendar", Need::optional);
    if (calendar && !line.calendars.contains(*calendar)) {
      r.error_at(*t.get("calendar"),
                 fmt::format("crew '{}' follows calendar '{}', which is not among the "
                             "line's [[calendar]] tables",
                             name.value_or(""), *calendar));
    }
    r.finish();
    if (!name || !size) return;
    for (const LineSpec::Crew& c : line.crews) {
      if (c.name == *name) {
        r.error_at(*t.get("name"), fmt::format("crew '{}' is declared twice", *name));
        return;
      }
    }
    line.crews.push_back({*name, std::size_t(*size), calendar.value_or("")});
  }

  void read_shifts(const toml::table& t, LineSpec& line) {
    TableReader r(t, "[shifts]", out_, path_);
    line.shifts = read_calendar(r, "[shifts]");
  }

  // A [[calendar]]: working hours that components and crews name.
  void read_named_calendar(const toml::table& t, LineSpec& line) {
    TableReader r(t, fmt::format("calendar {}", line.calendars.size() + 1), out_, path_);
    const auto name = r.name("name", Need::required);
    std::optional<models::ShiftCalendar> c = read_calendar(r, "calendar");
    if (!name || !c) return;
    if (line.calendars.contains(*name)) {
      r.error_at(*t.get("name"), fmt::format("calendar '{}' is declared twice", *name));
      return;
    }
    line.calendars.emplace(*name, std::move(*c));
  }

  // `period` and `windows`, pairs of times from the start of the period.
  std::optional<models::ShiftCalendar> read_calendar(TableReader& r, std::string_view what) {
    const auto period = r.quantity("period", Dimension::time, Need::required);
    const toml::array* windows = r.array("windows", Need::required);
    r.finish();
    if (!period || !windows) return std::nullopt;
    std::vector<models::ShiftCalendar::Window> ws;
    for (const toml::node& w : *windows) {
      const toml::array* pair = w.as_array();
      std::string p1, p2;
      std::optional<double> a, b;
      if (pair && pair->size() == 2 && (*pair)[0].is_string() && (*pair)[1].is_string()) {
        a = QuantityParser::parse((*pair)[0].as_string()->get(), Dimension::time, p1);
        b = QuantityParser::parse((*pair)[1].as_string()->get(), Dimension::time, p2);
      }
      if (!a || !b) {
        r.error_at(w,
                   "each shift window is a pair of times from the start of the period, such "
                   "as [\"6 h\", \"14 h\"]");
        continue;
      }
      ws.emplace_back(Time::seconds(*a), Time::seconds(*b));
    }
    if (ws.size() != windows->size()) return std::nullopt;
    try {
      return models::ShiftCalendar(Time::seconds(*period), ws);
    } catch (const std::invalid_argument& e) {
      r.error_at(*windows, fmt::format("{}: {}", what, e.what()));
    }
    return std::nullopt;
  }

  void read_output(const toml::table& t, Scenario& s) {
    TableReader r(t, "[output]", out_, path_);
    if (const toml::array* k = r.array("kpis", Need::optional)) {
      for (const toml::node& n : *k) {
        const std::string v = n.is_string() ? n.as_string()->get() : "";
        const std::vector<std::string> known = models::KpiVocabulary::names();
        if (std::find(known.begin(), known.end(), v) == known.end()) {
          const auto guess = Suggestion::closest(v, known);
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

  // Tables of the user's own trials, each in place of the paper's table of the same name. A
  // path is relative to the scenario file's folder.
  void read_calibration(const toml::table& t, RunSpec& run) {
    TableReader r(t, "[calibration]", out_, path_);
    models::TrialData data;
    const std::size_t before = out_.size();
    for (const std::string& table : models::TrialSchema::tables()) {
      const auto file = r.string(table, Need::optional);
      if (!file) continue;
      const toml::source_region where = r.node(table)->source();
      const std::string resolved = (std::filesystem::path(base_dir_) / *file).string();
      std::string text;
      try {
        text = InputFile::read(resolved);
      } catch (const ScenarioError& e) {
        r.error_at(where, fmt::format("[calibration] {}: cannot read '{}': {}", table, resolved,
                                      e.diagnostics().front().message));
        continue;
      }
      try {
        data.replace(table, resolved, std::move(text));
      } catch (const models::CsvError& e) {
        out_.push_back({resolved, static_cast<std::uint32_t>(e.line()),
                        static_cast<std::uint32_t>(e.column()),
                        fmt::format("trials for {}: {}", table, e.what())});
      }
    }
    if (const toml::node* n = r.node("broccoli_cycle_time_by_arm_speed")) {
      r.error_at(*n,
                 "[calibration]: broccoli_cycle_time_by_arm_speed is the machine's time table, "
                 "not trials of outcomes; a machine of your own is given by its equipment's "
                 "times in its [[component]]");
    }
    r.finish();
    if (out_.size() != before || data.empty()) return;
    try {
      run.calibrations = std::make_shared<const models::CalibrationSet>(std::move(data));
    } catch (const std::exception& e) {
      r.error_here(fmt::format("[calibration]: the trials could not be fitted: {}", e.what()));
    }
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
  std::string base_dir_;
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

Scenario ScenarioLoader::load_string(std::string_view text, const std::string& path,
                                     const std::optional<std::string>& base_dir) {
  std::vector<Diagnostic> out;
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    out.push_back({path, 1, 1,
                   "the scenario is empty: expected [scenario], [run], [[component]] and "
                   "[[transfer]] tables"});
    throw ScenarioError(std::move(out));
  }
  const toml::table root = TomlText::parse(text, path);
  Scenario s;
  s.path = path;
  s.text = std::string(text);
  Loader loader(path, base_dir ? *base_dir : std::filesystem::path(path).parent_path().string(),
                out);
  loader.load(root, s);
  s.warnings = loader.warnings_;
  if (!out.empty()) throw ScenarioError(std::move(out));
  return s;
}

Scenario ScenarioLoader::load_file(const std::string& path) {
  return load_string(InputFile::read(path), path);
}

}  // namespace cropline::scenarios
