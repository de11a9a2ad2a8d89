#include "models/line/KpiVocabulary.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace cropline::models {
namespace {

using Scope = KpiDefinition::Scope;
using Kind = KpiDefinition::Kind;

constexpr std::array<KpiDefinition, 19> kKpis = {{
    {kpi::throughput_per_h, "items/h",
     "items that reached a sink, per hour of the observation window (after the warm-up)",
     Scope::every_line, Kind::level},
    {kpi::wip, "items", "time-average number of items in the line (work in process)",
     Scope::every_line, Kind::level},
    {kpi::time_in_system_s, "s", "mean time from entering the line to reaching a sink",
     Scope::every_line, Kind::level},
    {kpi::completed, "items", "items that reached a sink in the observation window",
     Scope::every_line, Kind::level},
    {kpi::scrapped, "items",
     "items scrapped: by a station after a breakdown, by a crop cell where an item fails (unless "
     "its failed_to sends them on), or received by a reject bin (a sink with scrap = true)",
     Scope::every_line, Kind::level},
    {kpi::units_per_h, "units/h",
     "units inside the items that reached a sink, per hour, for a line that packs or unpacks "
     "(a plug tray of 128 seedlings is one item and 128 units); left out of other lines, where "
     "it equals throughput_per_h",
     Scope::every_line, Kind::level},
    {kpi::reworked, "items",
     "items that reached a sink (not a reject bin) after failing once and being reworked where "
     "a failed_to sent them, for a line that sends failed items on; good first time, reworked "
     "and scrapped items add up to what entered, less what is still on the line",
     Scope::every_line, Kind::level},
    {kpi::failed_to, "items",
     "failed items sent to each destination over the window (failed_to.<name>: a reject bin, a "
     "rework station; failed_to.in_place: plants left in their holes for a later pass), for a "
     "line that sends failed items on",
     Scope::every_line, Kind::level, true},
    {kpi::attempts_per_h, "attempts/h",
     "grasps, picks or transplants attempted by the crop cells, per hour: 3600 over "
     "cycle_time_s",
     Scope::crop_cells, Kind::level},
    {kpi::good_per_h, "items/h",
     "attempts that succeeded, per hour: attempts_per_h times success_rate; differs from "
     "throughput_per_h, items counted at the sink over the whole window, by the items still on "
     "the way when it closes and by the window's part-cycles at its ends",
     Scope::crop_cells, Kind::level},
    {kpi::success_rate, "share", "good items over attempts", Scope::crop_cells, Kind::share},
    {kpi::cycle_time_s, "s",
     "the time per attempt: the least-squares slope of the attempts' times against their "
     "count (exact for evenly spaced attempts; for a fixed cycle of several attempts, such as "
     "staggered arms, within O(1/n^2) of it for n attempts, where the span over the attempts "
     "errs by O(1/n))",
     Scope::crop_cells, Kind::level},
    {kpi::failures, "share of attempts",
     "attempts that failed in each way (failures.<kind>: not_grasped, stalk_stuck, only_leaves "
     "for kale; not_picked, cut_too_low, refused_too_wide for broccoli; pickup_failure, "
     "soil_lump_breakage, "
     "seedling_damage, discharge_failure for seedlings)",
     Scope::crop_cells, Kind::share, true},
    {kpi::quality, "share or %",
     "mean quality outcome of the good items (quality.<outcome>: lossless for broccoli, a "
     "share; integrity_pct for seedlings, root-lump integrity in %)",
     Scope::crop_cells, Kind::level, true},
    {kpi::buffer, "items or share",
     "what each buffer and conveyor held over the window (buffer.<name>.mean_content: "
     "time-average items; "
     ".max_content: the most it held; .full_share: share of the time it was full, when the "
     "machine feeding it blocks; .empty_share: share of the time it was empty, when the "
     "machines it feeds starve; a conveyor's items are those aboard, from loading to the "
     "hand-over at its end)",
     Scope::every_line, Kind::level, true},
    {kpi::crew, "share",
     "each crew's utilisation (crew.<name>.utilisation: the time-average share of its people "
     "at work, running a station's operation or repairing it)",
     Scope::every_line, Kind::share, true},
    {kpi::items, "items",
     "items each source made and each sink received over the window (items.<name>), so that "
     "a line with several sources or sinks shows each",
     Scope::every_line, Kind::level, true},
    {kpi::item_class, "items",
     "items that reached a sink (not a reject bin) with each value of each attribute "
     "(class.<attribute>.<value>: class.grade.A), for a line whose sources or stations give "
     "their items attributes",
     Scope::every_line, Kind::level, true},
    {kpi::resolution, "as the KPI",
     "how finely the window resolves a KPI fitted to the attempts' times "
     "(resolution.cycle_time_s, .attempts_per_h, .good_per_h): the slope's standard error, "
     "carried to the rates; each of those KPIs' intervals is widened by twice its mean, so "
     "that a fixed cycle, whose replications all agree, still has an interval that holds the "
     "exact value",
     Scope::crop_cells, Kind::level, true},
}};

}  // namespace

std::pair<double, double> KpiVocabulary::range(std::string_view name) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const KpiDefinition* k = find(name);
  if (k == nullptr) return {-inf, inf};
  if (name.ends_with("_pct")) return {0.0, 100.0};
  if (k->kind == Kind::share || name.ends_with("_share") || k->name == kpi::quality) {
    return {0.0, 1.0};
  }
  return {0.0, inf};
}

std::span<const KpiDefinition> KpiVocabulary::all() {
  return kKpis;
}

const KpiDefinition* KpiVocabulary::find(std::string_view name) {
  for (const KpiDefinition& k : kKpis) {
    if (k.name == name) return &k;
    if (k.family && member(name, k.name)) return &k;
  }
  return nullptr;
}

std::vector<std::string> KpiVocabulary::names() {
  std::vector<std::string> out;
  for (const KpiDefinition& k : kKpis) out.emplace_back(k.name);
  return out;
}

std::optional<std::string_view> KpiVocabulary::member(std::string_view name,
                                                      std::string_view family) {
  if (name.size() > family.size() + 1 && name.substr(0, family.size()) == family &&
      name[family.size()] == '.') {
    return name.substr(family.size() + 1);
  }
  return std::nullopt;
}

std::vector<std::pair<std::string, double>> KpiVocabulary::values(
    const LineResult& r, const std::vector<std::string>& wanted) {
  std::vector<std::pair<std::string, double>> out;
  const bool crop = r.attempts + r.failures.size() > 0;
  const double attempts = double(r.attempts);
  // The time per attempt fitted to the attempts' times, which converges to a fixed cycle's as
  // O(1/n^2); with fewer than two instants, the window over the attempts.
  const double cycle = r.time_per_attempt_s > 0 ? r.time_per_attempt_s
                                                : (attempts > 0 ? r.window_s / attempts : 0.0);
  auto per_attempt = [&](double n) { return attempts > 0 ? n / attempts : 0.0; };
  auto asked = [&](std::string_view name) {
    return wanted.empty() || std::find(wanted.begin(), wanted.end(), name) != wanted.end();
  };
  for (const KpiDefinition& k : kKpis) {
    if (k.scope == Scope::crop_cells && !crop) continue;
    // The resolutions go with the KPIs they widen.
    if (k.name == kpi::resolution ? !asked(kpi::resolution) && !asked(kpi::cycle_time_s) &&
                                        !asked(kpi::attempts_per_h) && !asked(kpi::good_per_h)
                                  : !asked(k.name)) {
      continue;
    }
    // A KPI without a value in this run (the time in system when no item reached a sink, the
    // quality of good items when there were none) is left out of the run, not stored as NaN.
    auto add = [&](std::string_view name, double v) {
      if (!std::isnan(v)) out.emplace_back(std::string(name), v);
    };
    if (k.name == kpi::throughput_per_h) add(k.name, r.throughput_per_h);
    if (k.name == kpi::wip) add(k.name, r.wip);
    if (k.name == kpi::time_in_system_s) add(k.name, r.time_in_system_s);
    if (k.name == kpi::completed) add(k.name, double(r.completed));
    if (k.name == kpi::scrapped) add(k.name, double(r.scrapped));
    if (k.name == kpi::units_per_h && r.units_per_h) add(k.name, *r.units_per_h);
    if (k.name == kpi::reworked && r.reworked) add(k.name, double(*r.reworked));
    if (k.name == kpi::failed_to) {
      for (const auto& [to, n] : r.failed_to) add(fmt::format("{}.{}", k.name, to), double(n));
    }
    if (k.name == kpi::attempts_per_h) add(k.name, cycle > 0 ? 3600 / cycle : 0.0);
    if (k.name == kpi::good_per_h) {
      add(k.name, cycle > 0 ? 3600 / cycle * per_attempt(double(r.good)) : 0.0);
    }
    if (k.name == kpi::success_rate) add(k.name, per_attempt(double(r.good)));
    if (k.name == kpi::cycle_time_s) add(k.name, cycle);
    if (k.name == kpi::failures) {
      for (const auto& [kind, count] : r.failures) {
        add(fmt::format("{}.{}", k.name, kind), per_attempt(double(count)));
      }
    }
    if (k.name == kpi::quality) {
      for (const auto& [name, mean] : r.quality) add(fmt::format("{}.{}", k.name, name), mean);
    }
    if (k.name == kpi::buffer) {
      for (const auto& [name, c] : r.buffers) {
        add(fmt::format("{}.{}.mean_content", k.name, name), c.mean);
        add(fmt::format("{}.{}.max_content", k.name, name), c.max);
        add(fmt::format("{}.{}.full_share", k.name, name), c.full_share);
        add(fmt::format("{}.{}.empty_share", k.name, name), c.empty_share);
      }
    }
    if (k.name == kpi::items) {
      for (const auto& [name, n] : r.counts) add(fmt::format("{}.{}", k.name, name), double(n));
    }
    if (k.name == kpi::item_class) {
      for (const auto& [name, n] : r.classes) add(fmt::format("{}.{}", k.name, name), double(n));
    }
    if (k.name == kpi::crew) {
      for (const auto& [name, used] : r.crews) {
        add(fmt::format("{}.{}.utilisation", k.name, name), used);
      }
    }
    if (k.name == kpi::resolution && r.time_per_attempt_s > 0) {
      // d(3600 / c) = 3600 / c^2 dc.
      const double se = r.time_per_attempt_se_s;
      const double rate_se = 3600 * se / (cycle * cycle);
      add(fmt::format("{}.{}", k.name, kpi::cycle_time_s), se);
      add(fmt::format("{}.{}", k.name, kpi::attempts_per_h), rate_se);
      add(fmt::format("{}.{}", k.name, kpi::good_per_h), rate_se * per_attempt(double(r.good)));
    }
  }
  return out;
}

engine::ConfidenceInterval KpiVocabulary::resolved(
    engine::ConfidenceInterval ci, const std::string& name,
    const std::map<std::string, std::vector<std::pair<std::uint64_t, double>>>& by_name) {
  const auto it = by_name.find(fmt::format("{}.{}", kpi::resolution, name));
  if (it == by_name.end()) return ci;
  std::vector<double> resolutions;
  for (const auto& [run, v] : it->second) resolutions.push_back(v);
  return resolved(ci, resolutions);
}

engine::ConfidenceInterval KpiVocabulary::resolved(engine::ConfidenceInterval ci,
                                                   std::span<const double> resolutions) {
  if (resolutions.empty()) return ci;
  double sum = 0;
  for (double r : resolutions) sum += r;
  ci.half_width += 2 * sum / double(resolutions.size());
  return ci;
}

std::string KpiVocabulary::markdown() {
  std::string out =
      "# KPIs\n\n"
      "Every KPI of a run is computed over its observation window (after the warm-up); over\n"
      "replications each is reported as the mean with its 95 % Student t interval, clipped to\n"
      "what the KPI can be (a share to [0, 1], a percentage to [0, 100], every KPI to at least\n"
      "0). Under parameter uncertainty the interval is over the posterior draws' means, and each\n"
      "KPI also carries its uncertainty interval (docs/uncertainty.md). This page is generated\n"
      "from the KPI vocabulary (`models/line/KpiVocabulary.cpp`); a test keeps it equal to\n"
      "that declaration.\n\n"
      "| KPI | unit | reported by | meaning |\n|---|---|---|---|\n";
  for (const KpiDefinition& k : kKpis) {
    out += fmt::format("| `{}{}` | {} | {} | {} |\n", k.name, k.family ? ".<name>" : "", k.unit,
                       k.scope == Scope::every_line ? "every line" : "lines with crop cells",
                       k.description);
  }
  return out;
}

}  // namespace cropline::models
