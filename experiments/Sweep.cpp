#include "experiments/Sweep.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "engine/RandomStream.hpp"
#include "models/calibration/CalibrationSet.hpp"
#include "models/line/KpiVocabulary.hpp"
#include "models/line/Limits.hpp"
#include "scenarios/InputFile.hpp"
#include "scenarios/QuantityParser.hpp"
#include "scenarios/ScenarioError.hpp"
#include "scenarios/ScenarioLoader.hpp"
#include "scenarios/Suggestion.hpp"
#include "scenarios/TableReader.hpp"
#include "scenarios/TomlText.hpp"

namespace cropline::experiments {
namespace {

using scenarios::Diagnostic;
using scenarios::ScenarioError;
using scenarios::ScenarioLoader;
using scenarios::Suggestion;
using scenarios::TableReader;

using Need = TableReader::Need;
namespace fs = std::filesystem;

std::string read_file(const std::string& path) {
  return scenarios::InputFile::read(path);
}

struct Parameter {
  std::string path;
  toml::array values;  // as written, to be copied into the scenario
  std::vector<std::string> shown;
  toml::source_region where;
};

// Replaces the node at a dotted path ("run.horizon", "component.harvester.finger_speed").
// Returns an error sentence, empty on success.
std::string assign(toml::table& root, const std::string& path, const toml::node& value) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  toml::table* t = &root;
  std::size_t i = 0;
  if (parts.size() >= 3 && parts[0] == "component") {
    toml::array* comps = root["component"].as_array();
    toml::table* found = nullptr;
    std::vector<std::string> names;
    if (comps) {
      for (toml::node& c : *comps) {
        toml::table* ct = c.as_table();
        if (!ct) continue;
        const auto n = (*ct)["name"].value<std::string>();
        if (n) names.push_back(*n);
        if (n == parts[1]) found = ct;
      }
    }
    if (!found) {
      const auto guess = Suggestion::closest(parts[1], names);
      return fmt::format("the base scenario has no component '{}'{}", parts[1],
                         guess ? fmt::format("; did you mean '{}'?", *guess) : "");
    }
    t = found;
    i = 2;
  }
  for (; i + 1 < parts.size(); ++i) {
    toml::table* next = (*t)[parts[i]].as_table();
    if (!next)
      return fmt::format("'{}' in '{}' is not a table of the base scenario", parts[i], path);
    t = next;
  }
  // A key the base does not have is allowed (an optional key): the scenario loader judges it.
  // A value may replace a value or an inline table (a distribution), never a section such as
  // [run] or a list of tables such as [[component]].
  if (const toml::node* old = t->get(parts.back())) {
    if (old->is_array_of_tables() || (old->is_table() && !value.is_table())) {
      return fmt::format("'{}' names {} of the base scenario, not a value", path,
                         old->is_table() ? "a table" : "a list of tables");
    }
  }
  value.visit([&](const auto& v) { t->insert_or_assign(parts.back(), v); });
  return {};
}

// A number written as text, finite, and nothing else (std::stod would take "nan", "inf" and
// hexadecimal).
std::optional<double> finite_number(std::string_view text) {
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

// How many values from, from + step, ... up to `to` a range has, counted before any is made;
// nullopt (reported) beyond the limit, or when the step is too small to advance from `from`.
std::optional<std::size_t> range_count(double from, double to, double step, TableReader& where) {
  const double n = std::floor((to - from) / step + 1e-9) + 1;
  if (!(from + step > from) || !(n <= double(Sweep::kMaxValues))) {
    where.error_here(fmt::format("'range' would give {} values; a parameter takes at most {}",
                                 from + step > from ? fmt::format("{:.3g}", n) : "endless",
                                 Sweep::kMaxValues));
    return std::nullopt;
  }
  return static_cast<std::size_t>(n);
}

std::string shown_of(const toml::node& v) {
  if (v.is_string()) return v.as_string()->get();
  if (v.is_integer()) return std::to_string(v.as_integer()->get());
  if (v.is_floating_point()) return fmt::format("{}", v.as_floating_point()->get());
  if (v.is_boolean()) return v.as_boolean()->get() ? "true" : "false";
  std::ostringstream s;
  s << toml::toml_formatter(v);
  return s.str();
}

}  // namespace

std::string Sweep::hash_text(const std::string& text) {
  return fmt::format("{:016x}", engine::RandomStream::hash_name(text));
}

Sweep Sweep::load_file(const std::string& path) {
  return load_string(read_file(path), path, fs::path(path).parent_path().string());
}

Sweep Sweep::load_string(const std::string& text, const std::string& path,
                         const std::string& base_dir) {
  std::vector<Diagnostic> out;
  const toml::table root = scenarios::TomlText::parse(text, path);
  Sweep sweep;
  sweep.path = path;
  sweep.text = text;
  TableReader top(root, "the sweep", out, path);
  // A scenario where a sweep belongs would otherwise be told of every table it lacks.
  if (!root.contains("sweep") && !root.contains("study")) {
    for (const char* key : {"scenario", "component"}) {
      if (const auto it = root.find(key); it != root.end()) {
        top.error_at(
            it->first.source(),
            fmt::format("this file is a scenario (it has {}), not a sweep: run it with "
                        "'cropline run', or name it as the base of a sweep's [[study]]",
                        key == std::string_view("scenario") ? "[scenario]" : "[[component]]"));
        throw ScenarioError(std::move(out));
      }
    }
  }
  if (const toml::table* t = top.table("sweep", Need::required)) {
    TableReader r(*t, "[sweep]", out, path);
    sweep.name = r.name("name", Need::required).value_or("");
    if (auto s = r.integer("seed", Need::optional, 0)) sweep.seed = std::uint64_t(*s);
    if (auto n = r.integer("replications", Need::optional, 1, models::Limits::kReplications)) {
      sweep.replications = std::uint64_t(*n);
    }
    if (const toml::table* st = r.table("stop", Need::optional)) {
      TableReader sr(*st, "'stop' of [sweep]", out, path);
      StoppingRule rule;
      rule.kpi = sr.string("kpi", Need::required).value_or("");
      if (sr.node("kpi") && !rule.kpi.empty() && !models::KpiVocabulary::find(rule.kpi)) {
        const auto guess = Suggestion::closest(rule.kpi, models::KpiVocabulary::names());
        sr.error_at(*sr.node("kpi"),
                    fmt::format("unknown KPI '{}' in 'stop' of [sweep]{}", rule.kpi,
                                guess ? fmt::format("; did you mean '{}'?", *guess) : ""));
      }
      rule.half_width = sr.number("half_width", Need::required).value_or(0);
      rule.max_replications = std::uint64_t(
          sr.integer("max_replications", Need::required, 2, models::Limits::kReplications)
              .value_or(2));
      if (!(rule.half_width > 0)) sr.error_here("'half_width' of 'stop' must be positive");
      sr.finish();
      sweep.stop = rule;
    }
    r.finish();
  }
  const toml::node* studies = top.node("study");
  if (!studies || !studies->is_array_of_tables()) {
    top.error_here("the sweep needs [[study]] tables, each naming a base scenario");
  }
  top.finish();
  if (!out.empty()) throw ScenarioError(std::move(out));

  std::size_t study_index = 0;
  double total_points = 0;
  double nested_runs = 0;  // the runs posterior draws add beyond one per replication
  double total_text = 0;   // bytes of the points' scenario texts
  for (const toml::node& sn : *studies->as_array()) {
    const toml::table& st = *sn.as_table();
    TableReader r(st, fmt::format("study {}", study_index + 1), out, path);
    const auto base = r.string("base", Need::required);
    const std::string study_name = r.name("name", Need::optional).value_or(base.value_or(""));
    std::vector<Parameter> params;
    if (const toml::node* pn = r.node("parameter")) {
      if (!pn->is_array_of_tables()) {
        r.error_at(*pn, "'parameter' must be an array of tables, written [[study.parameter]]");
      } else {
        for (const toml::node& p : *pn->as_array()) {
          TableReader pr(*p.as_table(), fmt::format("a parameter of study {}", study_index + 1),
                         out, path);
          Parameter param;
          param.path = pr.string("path", Need::required).value_or("");
          param.where = p.source();
          const toml::array* values = pr.array("values", Need::optional);
          const toml::table* range = pr.table("range", Need::optional);
          if (bool(values) == bool(range)) {
            pr.error_here("a parameter needs either 'values' (a list) or 'range' (from, to, step)");
          } else if (values) {
            param.values = *values;
            for (const toml::node& v : *values) param.shown.push_back(shown_of(v));
            if (values->empty()) pr.error_at(*values, "'values' of a parameter must not be empty");
          } else {
            TableReader rr(*range, "'range' of a parameter", out, path);
            const toml::node* from = rr.node("from");
            const toml::node* to = rr.node("to");
            const toml::node* step = rr.node("step");
            rr.finish();
            if (!from || !to || !step) {
              rr.error_here("'range' needs 'from', 'to' and 'step'");
            } else if (from->is_string()) {
              // Quantities: the unit of 'from' for all three.
              const std::string f = from->as_string()->get();
              const auto space = f.find(' ');
              const std::string unit = space == std::string::npos ? "" : f.substr(space + 1);
              auto number_of = [&](const toml::node& n) -> std::optional<double> {
                if (!n.is_string()) return std::nullopt;
                const std::string s = n.as_string()->get();
                if (s.size() < unit.size() ||
                    s.compare(s.size() - unit.size(), unit.size(), unit) != 0) {
                  return std::nullopt;
                }
                return finite_number(s.substr(0, s.size() - unit.size()));
              };
              const auto a = number_of(*from), b = number_of(*to), c = number_of(*step);
              if (!a || !b || !c || !(*c > 0) || *b < *a) {
                rr.error_here(
                    fmt::format("'range' needs finite numbers with from <= to and a positive "
                                "step, all in the unit of 'from' ('{}')",
                                unit));
              } else if (const auto n = range_count(*a, *b, *c, rr)) {
                for (std::size_t i = 0; i < *n; ++i) {
                  const double x = *a + static_cast<double>(i) * *c;
                  const std::string v = fmt::format("{} {}", std::round(x * 1e9) / 1e9, unit);
                  param.values.push_back(v);
                  param.shown.push_back(v);
                }
              }
            } else {
              const auto a = from->value<double>(), b = to->value<double>(),
                         c = step->value<double>();
              const bool ints = from->is_integer() && to->is_integer() && step->is_integer();
              const bool finite =
                  a && b && c && std::isfinite(*a) && std::isfinite(*b) && std::isfinite(*c);
              if (!finite || !(*c > 0) || *b < *a) {
                rr.error_here("'range' needs finite numbers with from <= to and a positive step");
              } else if (const auto n = range_count(*a, *b, *c, rr)) {
                for (std::size_t i = 0; i < *n; ++i) {
                  const double x = *a + static_cast<double>(i) * *c;
                  if (ints) {
                    param.values.push_back(static_cast<std::int64_t>(std::llround(x)));
                    param.shown.push_back(std::to_string(std::llround(x)));
                  } else {
                    param.values.push_back(x);
                    param.shown.push_back(fmt::format("{}", x));
                  }
                }
              }
            }
          }
          // The value the report measures the others against (default: the first).
          if (const toml::node* b = pr.node("baseline"); b && !param.shown.empty()) {
            const std::string shown = shown_of(*b);
            if (std::find(param.shown.begin(), param.shown.end(), shown) == param.shown.end()) {
              std::string all;
              for (const std::string& v : param.shown) all += (all.empty() ? "" : ", ") + v;
              if (all.size() > 200) all = all.substr(0, 200) + "...";
              pr.error_at(*b, fmt::format("'baseline' {} is not one of the parameter's values ({})",
                                          shown, all));
            } else {
              sweep.baselines[study_name][param.path] = shown;
            }
          }
          pr.finish();
          params.push_back(std::move(param));
        }
      }
    }
    r.finish();
    if (!base || !out.empty()) {
      ++study_index;
      continue;
    }
    const std::string base_path = (fs::path(base_dir) / *base).string();
    toml::table base_table;
    std::string base_text;
    // A base that cannot be read is the sweep's error, at its 'base'; one that is read but
    // wrong is reported in its own file.
    try {
      base_text = read_file(base_path);
    } catch (const ScenarioError& e) {
      const toml::source_position at = st.get("base")->source().begin;
      out.push_back({path, at.line, at.column,
                     fmt::format("'base' of study {}: cannot read '{}': {}", study_index + 1,
                                 base_path, e.diagnostics().front().message)});
      ++study_index;
      continue;
    }
    try {
      (void)ScenarioLoader::load_string(base_text, base_path);  // the base itself must be valid
      base_table = toml::parse(base_text, base_path);
    } catch (const ScenarioError& e) {
      for (const Diagnostic& d : e.diagnostics()) out.push_back(d);
      ++study_index;
      continue;
    }
    // Counted before anything is expanded: a sweep of 10^9 points is refused at once.
    double count = 1;
    for (const Parameter& p : params) count *= static_cast<double>(p.values.size());
    total_points += count;
    const double most = static_cast<double>(
        std::max(sweep.replications, sweep.stop ? sweep.stop->max_replications : 0));
    if (total_points > double(kMaxPoints) || total_points * most > double(kMaxRuns)) {
      out.push_back({path, st.source().begin.line, st.source().begin.column,
                     fmt::format("the sweep has {:.0f} points and up to {:.0f} runs so far; a "
                                 "sweep takes at most {} points and {} runs",
                                 total_points, total_points * most, kMaxPoints, kMaxRuns)});
      break;
    }
    // Cartesian product, the last parameter varying fastest.
    std::vector<std::size_t> at(params.size(), 0);
    bool first_of_study = true;
    for (bool more = true; more;) {
      toml::table t = base_table;
      SweepPoint point;
      point.study = study_index;
      point.study_name = study_name;
      bool ok = true;
      for (std::size_t k = 0; k < params.size(); ++k) {
        const std::string problem = assign(t, params[k].path, params[k].values[at[k]]);
        if (!problem.empty()) {
          out.push_back({path, params[k].where.begin.line, params[k].where.begin.column,
                         fmt::format("parameter '{}': {}", params[k].path, problem)});
          ok = false;
          break;
        }
        point.values[params[k].path] = params[k].shown[at[k]];
      }
      if (!ok) break;
      // The seed is part of the point; the replication count is not (a batch that adds
      // replications to a stored point reuses those it has).
      t["run"].as_table()->insert_or_assign("seed", static_cast<std::int64_t>(sweep.seed));
      std::ostringstream text_out;
      text_out << toml::toml_formatter(t);
      point.resolved_text = text_out.str();
      // The study's first point says what all of its points will hold, before they are made.
      const double text_expected = total_text + static_cast<double>(point.resolved_text.size()) *
                                                    (first_of_study ? count : 1);
      if (text_expected > double(kMaxText)) {
        out.push_back({path, st.source().begin.line, st.source().begin.column,
                       fmt::format("the sweep's points would hold {:.0f} MiB of scenario text, "
                                   "{:.1f} KiB a point; a sweep holds at most {} MiB: fewer "
                                   "points, or a smaller base scenario",
                                   text_expected / double(1 << 20),
                                   static_cast<double>(point.resolved_text.size()) / 1024.0,
                                   kMaxText >> 20)});
        break;
      }
      total_text += static_cast<double>(point.resolved_text.size());
      first_of_study = false;
      std::string label = study_name;
      for (const auto& [k, v] : point.values) label += fmt::format(" {}={}", k, v);
      try {
        point.scenario = ScenarioLoader::load_string(point.resolved_text, label,
                                                     fs::path(base_path).parent_path().string());
        // Two studies may produce the same scenario: each keeps a point of its own. The
        // user's trial data are part of what the point is.
        const auto& cal = point.scenario.run.calibrations;
        point.hash = hash_text(study_name + "\n" + point.resolved_text +
                               (cal ? cal->data().fingerprint() : std::string()));
        point.scenario.run.replications = sweep.replications;
        // A point under parameter uncertainty runs its replications at every posterior draw.
        nested_runs += static_cast<double>(point.scenario.run.runs(std::max(
                           sweep.replications, sweep.stop ? sweep.stop->max_replications : 0))) -
                       static_cast<double>(std::max(sweep.replications,
                                                    sweep.stop ? sweep.stop->max_replications : 0));
      } catch (const ScenarioError& e) {
        for (const Diagnostic& d : e.diagnostics()) {
          out.push_back({path, params.empty() ? 1 : params.front().where.begin.line, 1,
                         fmt::format("point '{}': {}", label, d.message)});
        }
        break;
      }
      if (total_points * most + nested_runs > double(kMaxRuns)) {
        out.push_back({path, st.source().begin.line, st.source().begin.column,
                       fmt::format("the sweep has up to {:.0f} runs so far, counting each "
                                   "replication at every posterior draw; a sweep takes at most {}",
                                   total_points * most + nested_runs, kMaxRuns)});
        break;
      }
      sweep.points.push_back(std::move(point));
      // Next combination.
      more = false;
      for (std::size_t k = params.size(); k-- > 0;) {
        if (++at[k] < params[k].values.size()) {
          more = true;
          break;
        }
        at[k] = 0;
      }
    }
    ++study_index;
  }
  if (!out.empty()) throw ScenarioError(std::move(out));
  return sweep;
}

}  // namespace cropline::experiments
