#include "experiments/Sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "engine/InputError.hpp"
#include "engine/InputUncertainty.hpp"
#include "models/calibration/AssumptionLedger.hpp"
#include "models/line/KpiVocabulary.hpp"
#include "scenarios/ReplicationPool.hpp"
#include "scenarios/ScenarioError.hpp"
#include "scenarios/ScenarioLoader.hpp"
#include "scenarios/ScenarioRunner.hpp"

namespace cropline::experiments {
namespace {

using nlohmann::json;
using scenarios::Scenario;
using scenarios::ScenarioRunner;

// The scenario's text with one key of one component set to a TOML value.
std::string with_value(const std::string& text, const std::string& component,
                       const std::string& key, const std::string& value) {
  toml::table t = toml::parse(text);
  const toml::table parsed = toml::parse("v = " + value);
  if (toml::array* cs = t["component"].as_array()) {
    for (toml::node& c : *cs) {
      toml::table* ct = c.as_table();
      if (ct && ct->get("name") && ct->get("name")->value<std::string>() == component) {
        ct->insert_or_assign(key, *parsed.get("v"));
      }
    }
  }
  std::ostringstream out;
  out << toml::toml_formatter(t);
  return out.str();
}

// The defined values of runs by index, as (run, value): a nested design's draws follow the
// run, not the position among the defined ones.
engine::InputUncertainty::ByRun defined(const std::vector<double>& v) {
  engine::InputUncertainty::ByRun out;
  for (std::size_t r = 0; r < v.size(); ++r) {
    if (!std::isnan(v[r])) out.emplace_back(r, v[r]);
  }
  return out;
}

json ci_json(const engine::ConfidenceInterval& ci) {
  return {{"mean", ci.mean},
          {"half_width", std::isfinite(ci.half_width) ? json(ci.half_width) : json()},
          {"n", ci.n}};
}

engine::ConfidenceInterval ci_of(const json& j) {
  engine::ConfidenceInterval ci;
  ci.mean = j.at("mean").get<double>();
  ci.half_width = j.at("half_width").is_null() ? std::nan("") : j.at("half_width").get<double>();
  ci.n = j.at("n").get<std::size_t>();
  return ci;
}

}  // namespace

Sensitivity Sensitivity::run(const Scenario& s, const std::string& kpi, unsigned jobs) {
  if (!models::KpiVocabulary::find(kpi)) {
    throw InputError(fmt::format("'{}' is not a KPI (docs/kpis.md)", kpi));
  }
  Sensitivity out;
  out.scenario = s.name;
  out.kpi = kpi;
  // The variants the scenario's components have, each a scenario of its own.
  std::vector<Scenario> scenarios = {s};
  std::vector<std::size_t> scenario_of;  // variant -> index into scenarios
  for (const models::Assumption& a : models::AssumptionLedger::all()) {
    for (const auto& c : s.line.components) {
      if (c->kind().name != a.kind) continue;
      for (const std::string& alt : a.alternatives) {
        Variant v{c->name(), a.key, a.default_value, alt, a.source, std::nullopt, {}, {}};
        try {
          scenarios.push_back(scenarios::ScenarioLoader::load_string(
              with_value(s.text, c->name(), a.key, alt),
              fmt::format("{} with {} = {}", s.name, a.key, alt),
              std::filesystem::path(s.path).parent_path().string()));
          scenario_of.push_back(scenarios.size() - 1);
        } catch (const scenarios::ScenarioError& e) {
          const auto& d = e.diagnostics();
          v.refused = d.empty() ? std::string(e.what()) : d.front().message;
          scenario_of.push_back(0);
        }
        out.variants.push_back(std::move(v));
      }
    }
  }
  // Every run of every scenario on one pool; replication r of each shares its streams.
  const std::uint64_t runs = s.run.runs();
  std::vector<std::vector<double>> values(scenarios.size(),
                                          std::vector<double>(runs, std::nan("")));
  scenarios::ReplicationPool(jobs).run<double>(
      scenarios.size() * runs,
      [&](std::size_t i) {
        const Scenario& sc = scenarios[i / runs];
        for (const auto& [name, v] :
             ScenarioRunner::kpi_values(sc, ScenarioRunner::run_replication(sc, i % runs))) {
          if (name == kpi) return v;
        }
        return std::nan("");
      },
      [&](std::size_t i, double&& v) { values[i / runs][i % runs] = v; });
  const std::uint64_t draws = s.run.parameter_uncertainty ? s.run.outer_draws : 0;
  const auto base = defined(values[0]);
  if (base.empty()) {
    throw InputError(fmt::format("{} has no value of {} in its runs", s.name, kpi));
  }
  out.base = engine::InputUncertainty::mean_interval(base, draws);
  std::map<std::pair<std::string, std::string>, Bar> bars;
  std::vector<std::pair<std::string, std::string>> order;
  for (std::size_t k = 0; k < out.variants.size(); ++k) {
    Variant& v = out.variants[k];
    const auto id = std::pair{v.component, v.key};
    if (!bars.contains(id)) {
      order.push_back(id);
      bars[id] = Bar{v.component, v.key, 0, 0, 0};
    }
    if (v.refused) {
      ++bars[id].refused;
      continue;
    }
    const std::vector<double>& x = values[scenario_of[k]];
    engine::InputUncertainty::ByRun d;
    for (std::uint64_t r = 0; r < runs; ++r) {
      if (!std::isnan(x[r]) && !std::isnan(values[0][r])) d.emplace_back(r, x[r] - values[0][r]);
    }
    v.level = engine::InputUncertainty::mean_interval(defined(x), draws);
    v.difference = engine::InputUncertainty::mean_interval(d, draws);
    Bar& b = bars[id];
    b.low = std::min(b.low, v.difference.mean);
    b.high = std::max(b.high, v.difference.mean);
  }
  for (const auto& id : order) out.bars.push_back(bars[id]);
  std::stable_sort(out.bars.begin(), out.bars.end(),
                   [](const Bar& a, const Bar& b) { return a.swing() > b.swing(); });
  return out;
}

json Sensitivity::json() const {
  nlohmann::json j = {{"scenario", scenario}, {"kpi", kpi}, {"base", ci_json(base)}};
  j["variants"] = nlohmann::json::array();
  for (const Variant& v : variants) {
    nlohmann::json vj = {{"component", v.component},
                         {"key", v.key},
                         {"default", v.default_value},
                         {"alternative", v.alternative},
                         {"source", v.source}};
    if (v.refused) {
      vj["refused"] = *v.refused;
    } else {
      vj["level"] = ci_json(v.level);
      vj["difference"] = ci_json(v.difference);
    }
    j["variants"].push_back(vj);
  }
  j["tornado"] = nlohmann::json::array();
  for (const Bar& b : bars) {
    j["tornado"].push_back({{"component", b.component},
                            {"key", b.key},
                            {"low", b.low},
                            {"high", b.high},
                            {"swing", b.swing()},
                            {"refused", b.refused}});
  }
  return j;
}

Sensitivity Sensitivity::from_json(const nlohmann::json& j) {
  Sensitivity s;
  s.scenario = j.at("scenario").get<std::string>();
  s.kpi = j.at("kpi").get<std::string>();
  s.base = ci_of(j.at("base"));
  for (const auto& vj : j.at("variants")) {
    Variant v{vj.at("component").get<std::string>(),
              vj.at("key").get<std::string>(),
              vj.at("default").get<std::string>(),
              vj.at("alternative").get<std::string>(),
              vj.at("source").get<std::string>(),
              std::nullopt,
              {},
              {}};
    if (vj.contains("refused")) {
      v.refused = vj.at("refused").get<std::string>();
    } else {
      v.level = ci_of(vj.at("level"));
      v.difference = ci_of(vj.at("difference"));
    }
    s.variants.push_back(std::move(v));
  }
  for (const auto& bj : j.at("tornado")) {
    s.bars.push_back({bj.at("component").get<std::string>(), bj.at("key").get<std::string>(),
                      bj.at("low").get<double>(), bj.at("high").get<double>(),
                      bj.at("refused").get<std::size_t>()});
  }
  return s;
}

std::string Sensitivity::text() const {
  std::string out = fmt::format(
      "{}: {} {:.4g} +- {:.3g}; each assumption at its alternatives, one at a time, paired by "
      "replication\n\n",
      scenario, kpi, base.mean, std::isfinite(base.half_width) ? base.half_width : 0.0);
  // Columns as wide as their longest entry: a component's name is the user's.
  std::size_t what_width = 36, alternative_width = 26;
  for (const Variant& v : variants) {
    what_width = std::max(what_width, v.component.size() + 1 + v.key.size());
    alternative_width = std::max(alternative_width, v.alternative.size());
  }
  out += fmt::format("  {:<{}} {:<{}} {:>12} {:>22}\n", "assumption", what_width, "alternative",
                     alternative_width, kpi, "difference (95 %)");
  for (const Variant& v : variants) {
    const std::string what = fmt::format("{}.{}", v.component, v.key);
    if (v.refused) {
      out += fmt::format("  {:<{}} {:<{}} refused: {}\n", what, what_width, v.alternative,
                         alternative_width, *v.refused);
      continue;
    }
    out += fmt::format("  {:<{}} {:<{}} {:>12.4g} {:>+12.4g} +- {:.3g}\n", what, what_width,
                       v.alternative, alternative_width, v.level.mean, v.difference.mean,
                       std::isfinite(v.difference.half_width) ? v.difference.half_width : 0.0);
  }
  out += "\n  tornado (widest first): ";
  for (std::size_t i = 0; i < bars.size(); ++i) {
    out += fmt::format("{}{}.{} {:+.4g}..{:+.4g}{}", i ? ", " : "", bars[i].component, bars[i].key,
                       bars[i].low, bars[i].high,
                       bars[i].refused ? fmt::format(" ({} refused)", bars[i].refused) : "");
  }
  return out + "\n";
}

}  // namespace cropline::experiments
