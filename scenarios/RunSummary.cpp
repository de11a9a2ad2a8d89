#include "scenarios/RunSummary.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace cropline::scenarios {
namespace {

nlohmann::json interval(const engine::ConfidenceInterval& ci,
                        const std::optional<KpiUncertainty>& u = std::nullopt) {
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
  if (u) {
    nlohmann::json& uj = j["uncertainty"];
    uj["interval95"] = {u->low, u->high};
    uj["half_width"] = u->half_width();
    uj["ends_se"] = {u->low_se, u->high_se};
    uj["parameter_share"] = u->parameter_share;
    uj["noise_share"] = 1 - u->parameter_share;
    uj["groups"] = nlohmann::json::object();
    for (const KpiUncertainty::Group& g : u->groups) {
      uj["groups"][g.name] = {{"share", g.share},
                              {"half_width_if_repeated", g.half_width_if_repeated}};
    }
  }
  return j;
}

// mean +- half-width, or mean [low, high] where the interval is clipped to the KPI's range.
std::string cell(const engine::ConfidenceInterval& ci, int decimals) {
  if (std::isnan(ci.half_width)) return fmt::format("{:.{}f}", ci.mean, decimals);
  if (ci.clipped()) {
    return fmt::format("{:.{}f} [{:.{}f}, {:.{}f}]", ci.mean, decimals, ci.lower(), decimals,
                       ci.upper(), decimals);
  }
  return fmt::format("{:.{}f} +- {:.{}f}", ci.mean, decimals, ci.half_width, decimals);
}

// ", each 8 h after a warm-up of 5 min", where the window is known.
std::string each(const std::string& window) {
  return window.empty() ? std::string() : ", each " + window;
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
  if (outer_draws > 0) {
    j["outer_draws"] = outer_draws;
    j["replications_per_draw"] = replications / outer_draws;
  }
  j["seed"] = seed;
  j["events"] = events;
  j["kpis"] = nlohmann::json::object();
  for (const Kpi& k : kpis) {
    const auto dot = k.name.find('.');
    if (dot == std::string::npos) {
      j["kpis"][k.name] = interval(k.ci, k.uncertainty);
    } else {
      j["kpis"][k.name.substr(0, dot)][k.name.substr(dot + 1)] = interval(k.ci, k.uncertainty);
    }
  }
  j["warnings"] = warnings;
  for (const auto& [table, file] : trials)
    j["trials"].push_back({{"table", table}, {"file", file}});
  if (target) j["target"] = target->json();
  j["warmup"] = warmup ? warmup->check_json() : nlohmann::json(nullptr);
  j["machines"] = nlohmann::json::object();
  for (const Machine& m : machines) {
    nlohmann::json& mj = j["machines"][m.name];
    for (const Kpi& s : m.states) mj[s.name] = interval(s.ci);
  }
  return j;
}

std::string RunSummary::to_table() const {
  std::string out;
  if (outer_draws == 0) {
    out = fmt::format("{}: {} replications{}, seed {}, 95 % confidence intervals\n\n", scenario,
                      replications, each(window), seed);
  } else {
    out = fmt::format(
        "{}: {} runs{}, {} at each of {} posterior draws of the calibrated parameters, seed {}\n"
        "  the mean with its 95 % Monte Carlo interval (narrows with more runs); the 95 %\n"
        "  uncertainty interval of the long-run value given the calibration data (does not);\n"
        "  the share of a run's variance that comes from the parameters\n\n",
        scenario, replications, each(window), replications / outer_draws, outer_draws, seed);
  }
  if (target) out += target->text("", replications);

  for (const std::string& w : warnings) out += "  WARNING: " + w + "\n";
  for (const auto& [table, file] : trials) {
    out += fmt::format("  calibrated from your trials: {} <- {}\n", table, file);
  }
  std::size_t kpi_width = 34;  // a KPI named after a user's sink can be longer
  for (const Kpi& k : kpis) kpi_width = std::max(kpi_width, k.name.size());
  for (const Kpi& k : kpis) {
    // The means in one column; after each, its half-width or its clipped ends.
    const std::string c = cell(k.ci, 4);
    const auto space = c.find(' ');
    out += fmt::format("  {:<{}} {:>15}{}", k.name, kpi_width, c.substr(0, space),
                       space == std::string::npos ? "" : c.substr(space));
    if (k.uncertainty) {
      out += fmt::format("   [{:.4f}, {:.4f}] {:>5.1f} %", k.uncertainty->low, k.uncertainty->high,
                         100 * k.uncertainty->parameter_share);
    }
    out += '\n';
  }
  // Which trial would narrow the forecast of good items most: good_per_h's groups.
  for (const Kpi& k : kpis) {
    if (k.name != "good_per_h" || !k.uncertainty || k.uncertainty->groups.empty()) continue;
    out += fmt::format(
        "\n  good_per_h's uncertainty (half-width {:.4g}) by parameter group: its share, and the\n"
        "  half-width were that group's experiment repeated\n",
        k.uncertainty->half_width());
    for (const KpiUncertainty::Group& g : k.uncertainty->groups) {
      out += fmt::format("    {:<28} {:>5.1f} %   {:.4g}\n", g.name, 100 * g.share,
                         g.half_width_if_repeated);
    }
  }
  if (!machines.empty()) {
    // Each column as wide as its widest entry, so that a cell's parts ("workcell/tray
    // conveyor") and a clipped share ("99.9 [99.0, 100.0] %") keep the columns.
    const std::size_t states = machines.front().states.size();
    std::vector<std::vector<std::string>> cells;
    std::size_t name_width = 14;
    std::vector<std::size_t> width(states, 15);
    for (const Machine& m : machines) {
      name_width = std::max(name_width, m.name.size());
      std::vector<std::string>& row = cells.emplace_back();
      for (std::size_t i = 0; i < m.states.size() && i < states; ++i) {
        engine::ConfidenceInterval pct = m.states[i].ci;
        pct.mean *= 100;
        pct.half_width *= 100;
        pct.lowest *= 100;
        pct.highest *= 100;
        row.push_back(cell(pct, 1));
        width[i] = std::max(width[i], row.back().size());
      }
    }
    out += fmt::format("\n  {:<{}}", "machine", name_width);
    for (std::size_t i = 0; i < states; ++i) {
      out += fmt::format(" {:>{}}", machines.front().states[i].name, width[i] + 2);
    }
    out += '\n';
    for (std::size_t r = 0; r < machines.size(); ++r) {
      out += fmt::format("  {:<{}}", machines[r].name, name_width);
      for (std::size_t i = 0; i < cells[r].size(); ++i) {
        out += fmt::format(" {:>{}} %", cells[r][i], width[i]);
      }
      out += '\n';
    }
  }
  return out;
}

}  // namespace cropline::scenarios
