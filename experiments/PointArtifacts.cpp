#include "experiments/PointArtifacts.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <vector>

#include "experiments/Sensitivity.hpp"
#include <nlohmann/json.hpp>

#include "engine/InputError.hpp"
#include "engine/Trace.hpp"
#include "models/line/ComponentKind.hpp"
#include "scenarios/ReplayWindow.hpp"
#include "scenarios/ScenarioRunner.hpp"
#include "scheduling/LineSchedule.hpp"

namespace cropline::experiments {
namespace {

using nlohmann::json;

json components(const scenarios::Scenario& s) {
  json out = json::array();
  for (const auto& c : s.line.components) {
    out.push_back({{"name", c->name()},
                   {"kind", c->kind().name},
                   {"role", models::role_name(c->kind().role)}});
  }
  return out;
}

json schedule(const scenarios::Scenario& s) {
  try {
    return scheduling::LineSchedule::of(s.line).json(s.name);
  } catch (const InputError& e) {
    return {{"refused", e.what()}};
  }
}

// The trace of a window for a replay beside the cycle's Gantt chart: every record in it, and
// of the time before it what still shows in it (each machine's last state, each buffer's
// last level, each mover's last move), with the names and activities as tables.
json replay_of(const scenarios::Scenario& s, const std::vector<engine::TraceRecord>& all,
               double from, double to) {
  scenarios::ReplayWindow window(s.line, engine::Time::seconds(from), engine::Time::seconds(to));
  std::vector<engine::TraceRecord> kept;
  for (const auto& r : all) {
    if (window.take(r)) kept.push_back(r);
  }
  for (const auto& r : window.before()) kept.push_back(r);
  std::map<std::string, std::size_t> names, activities;
  json records = json::array();
  for (const engine::TraceRecord& r : kept) {
    const auto n = names.emplace(r.resource, names.size()).first->second;
    const auto a = activities.emplace(r.activity, activities.size()).first->second;
    records.push_back({r.start.to_seconds(), r.end.to_seconds(), n, a, r.item});
  }
  json n = json::array(), a = json::array();
  n.get_ref<json::array_t&>().resize(names.size());
  a.get_ref<json::array_t&>().resize(activities.size());
  for (const auto& [name, k] : names) n[k] = name;
  for (const auto& [act, k] : activities) a[k] = act;
  return {{"from", from}, {"to", to}, {"names", n}, {"activities", a}, {"records", records}};
}

// The second cycle of the first activity traced: from its second start to its third. The run
// is replication 0 of the point itself, from time zero, long enough for three cycles. With
// `replay`, also the trace of that cycle for a replay (replay_of).
json cycle(const scenarios::Scenario& point, double cycle_hint_s, json* replay = nullptr) {
  scenarios::Scenario s = point;
  s.run.warmup = engine::Time::zero();
  s.run.items.reset();
  s.run.horizon = engine::Time::seconds(std::max(120.0, 4 * cycle_hint_s));
  // The machines' activities only: not the instants of a replay (states, levels, items out)
  // nor the items riding belts.
  std::set<std::string> belts;
  for (const auto& c : s.line.components) {
    if (c->kind().role == models::Role::conveyor) belts.insert(c->name());
  }
  std::vector<engine::TraceRecord> records, all;
  const auto instant = [](const std::string& a) {
    return a.starts_with("state ") || a.starts_with("failed: ") || a == "level" || a == "out";
  };
  engine::Trace trace([&](const engine::TraceRecord& r) {
    if (!instant(r.activity) && !belts.contains(r.resource)) records.push_back(r);
    if (replay) all.push_back(r);
  });
  (void)scenarios::ScenarioRunner::run_replication(s, 0, &trace);
  json out = {{"rows", json::array()}};
  if (records.empty()) return out;
  const std::string first = records.front().activity;
  const std::string who = records.front().resource;
  std::vector<double> starts;
  for (const auto& r : records) {
    if (r.activity == first && r.resource == who) starts.push_back(r.start.to_seconds());
  }
  if (starts.size() < 3) return out;
  out["from_s"] = starts[1];
  out["length_s"] = starts[2] - starts[1];
  for (const auto& r : records) {
    const double from = r.start.to_seconds(), to = r.end.to_seconds();
    if (from + 1e-9 < starts[1] || from >= starts[2] - 1e-9) continue;
    out["rows"].push_back({{"resource", r.resource},
                           {"activity", r.activity},
                           {"start", from - starts[1]},
                           // Cut at the cycle's end: a station's random process time
                           // can run past it.
                           {"end", std::min(to, starts[2]) - starts[1]},
                           {"item", r.item}});
  }
  if (replay) *replay = replay_of(s, all, starts[1], starts[2]);
  return out;
}

// Under parameter uncertainty, each parameter group's variance of each KPI's long-run value,
// from the point's design with that group alone drawn: {kpi: {group: variance}}.
json uncertainty(const scenarios::Scenario& s) {
  json out = json::object();
  for (const auto& [kpi, groups] : scenarios::ScenarioRunner::weigh_groups(s, 1)) {
    for (const auto& [group, variance] : groups) out[kpi][group] = variance;
  }
  return out;
}

}  // namespace

std::map<std::string, std::string> PointArtifacts::compute(const SweepPoint& point,
                                                           bool first_of_study) {
  const json sched = schedule(point.scenario);
  double hint = 0;
  if (sched.contains("cells")) {
    for (const auto& c : sched["cells"]) hint = std::max(hint, c.value("cycle_time_s", 0.0));
  }
  json replay;
  const json traced = cycle(point.scenario, hint, first_of_study ? &replay : nullptr);
  std::map<std::string, std::string> out = {{"components", components(point.scenario).dump()},
                                            {"schedule", sched.dump()},
                                            {"cycle", traced.dump()}};
  if (first_of_study && !replay.is_null()) out["replay"] = replay.dump();
  if (point.scenario.run.parameter_uncertainty) {
    out["uncertainty"] = uncertainty(point.scenario).dump();
  }
  if (first_of_study) {
    const bool crops = !scenarios::ScenarioRunner::parameter_groups(point.scenario).empty();
    out["sensitivity"] =
        Sensitivity::run(point.scenario, crops ? "good_per_h" : "throughput_per_h", 1)
            .json()
            .dump();
  }
  return out;
}

}  // namespace cropline::experiments
