#include "scenarios/RunSummary.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace cropline::scenarios {
namespace {

nlohmann::json interval(const engine::ConfidenceInterval& ci) {
  nlohmann::json j;
  j["mean"] = ci.mean;
  if (std::isnan(ci.half_width)) {
    j["ci95"] = nullptr;
    j["half_width"] = nullptr;
  } else {
    j["ci95"] = {ci.lower(), ci.upper()};
    j["half_width"] = ci.half_width;
  }
  j["n"] = ci.n;
  return j;
}

std::string cell(const engine::ConfidenceInterval& ci, int decimals) {
  if (std::isnan(ci.half_width)) return fmt::format("{:.{}f}", ci.mean, decimals);
  return fmt::format("{:.{}f} +- {:.{}f}", ci.mean, decimals, ci.half_width, decimals);
}

}  // namespace

const engine::ConfidenceInterval& RunSummary::kpi(const std::string& name) const {
  for (const Kpi& k : kpis) {
    if (k.name == name) return k.ci;
  }
  throw std::out_of_range(fmt::format("no KPI named '{}'", name));
}

nlohmann::json RunSummary::to_json() const {
  nlohmann::json j;
  j["scenario"] = scenario;
  j["replications"] = replications;
  j["seed"] = seed;
  j["events"] = events;
  j["kpis"] = nlohmann::json::object();
  for (const Kpi& k : kpis) {
    const auto dot = k.name.find('.');
    if (dot == std::string::npos) {
      j["kpis"][k.name] = interval(k.ci);
    } else {
      j["kpis"][k.name.substr(0, dot)][k.name.substr(dot + 1)] = interval(k.ci);
    }
  }
  j["warnings"] = warnings;
  j["machines"] = nlohmann::json::object();
  for (const Machine& m : machines) {
    nlohmann::json& mj = j["machines"][m.name];
    for (const Kpi& s : m.states) mj[s.name] = interval(s.ci);
  }
  return j;
}

std::string RunSummary::to_table() const {
  std::string out = fmt::format("{}: {} replications, seed {}, 95 % confidence intervals\n\n",
                                scenario, replications, seed);
  for (const std::string& w : warnings) out += "  WARNING: " + w + "\n";
  for (const Kpi& k : kpis) out += fmt::format("  {:<34} {:>24}\n", k.name, cell(k.ci, 4));
  if (!machines.empty()) {
    out += fmt::format("\n  {:<14}", "machine");
    for (const Kpi& s : machines.front().states) out += fmt::format(" {:>17}", s.name);
    out += '\n';
    for (const Machine& m : machines) {
      out += fmt::format("  {:<14}", m.name);
      for (const Kpi& s : m.states) {
        engine::ConfidenceInterval pct = s.ci;
        pct.mean *= 100;
        pct.half_width *= 100;
        out += fmt::format(" {:>15} %", cell(pct, 1));
      }
      out += '\n';
    }
  }
  return out;
}

}  // namespace cropline::scenarios
