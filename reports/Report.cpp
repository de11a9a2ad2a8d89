#include "reports/Report.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>
#include <vector>

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/InputError.hpp"
#include "engine/Trace.hpp"
#include "models/calibration/CalibrationReport.hpp"
#include "reports/Markup.hpp"
#include "reports/ReportAssets.hpp"
#include "scenarios/ScenarioLoader.hpp"
#include "scenarios/ScenarioRunner.hpp"
#include "scheduling/ScheduleBuilder.hpp"
#include "scheduling/SchedulingError.hpp"

namespace cropline::reports {
namespace {

using nlohmann::json;

// JSON inside <script>: no "</" may close the element early.
std::string script_json(const json& j) {
  std::string s = j.dump();
  for (std::size_t at = 0; (at = s.find("</", at)) != std::string::npos; at += 3)
    s.replace(at, 2, "<\\/");
  return s;
}

struct Point {
  std::int64_t id;
  std::string study, hash, name, text;
  json swept;
  std::map<std::string, json> kpis;  // name -> {mean, lo, hi, hw, n}
};

std::string label_of(const Point& p, const std::set<std::string>& varying) {
  std::string out;
  for (auto it = p.swept.begin(); it != p.swept.end(); ++it) {
    if (!varying.contains(it.key())) continue;
    if (!out.empty()) out += ", ";
    const std::string key = it.key().substr(it.key().rfind('.') + 1);
    out += key + " " + it.value().get<std::string>();
  }
  return out.empty() ? "reference" : out;
}

json error_bar_chart(const std::string& title, const json& rows, const std::string& x_title,
                     bool facet) {
  json layer = json::array();
  layer.push_back(
      {{"mark", {{"type", "errorbar"}, {"ticks", true}}},
       {"encoding",
        {{"x", {{"field", "x"}, {"type", "ordinal"}, {"sort", nullptr}, {"title", x_title}}},
         {"y", {{"field", "lo"}, {"type", "quantitative"}, {"title", "per hour"}}},
         {"y2", {{"field", "hi"}}},
         {"color", {{"field", "kpi"}, {"type", "nominal"}}}}}});
  layer.push_back(
      {{"mark", {{"type", "point"}, {"filled", true}, {"size", 60}, {"tooltip", true}}},
       {"encoding",
        {{"x", {{"field", "x"}, {"type", "ordinal"}, {"sort", nullptr}}},
         {"y", {{"field", "mean"}, {"type", "quantitative"}}},
         {"color", {{"field", "kpi"}, {"type", "nominal"}, {"title", "KPI"}}},
         {"tooltip",
          json::array({{{"field", "kpi"}},
                       {{"field", "x"}, {"title", x_title}},
                       {{"field", "others"}, {"title", "other values"}},
                       {{"field", "mean"}, {"format", ".1f"}},
                       {{"field", "lo"}, {"title", "95 % low"}, {"format", ".1f"}},
                       {{"field", "hi"}, {"title", "95 % high"}, {"format", ".1f"}}})}}}});
  json spec = {{"$schema", "https://vega.github.io/schema/vega-lite/v6.json"},
               {"title", title},
               {"data", {{"values", rows}}}};
  if (facet) {
    spec["facet"] = {
        {"column",
         {{"field", "others"}, {"type", "nominal"}, {"title", nullptr}, {"sort", nullptr}}}};
    spec["spec"] = {{"layer", layer}, {"width", 180}, {"height", 180}};
  } else {
    spec["layer"] = layer;
    spec["width"] = 360;
    spec["height"] = 220;
  }
  return spec;
}

// A batch as the report sees it: points in order, grouped by study, with the parameters each
// study varies (those that take more than one value), in sweep order.
struct Batch {
  std::vector<Point> points;
  std::vector<std::string> studies;
  std::map<std::string, std::vector<const Point*>> by_study;
  std::map<std::string, std::vector<std::string>> varying;

  const std::vector<std::string>& varying_of(const std::string& study) const {
    static const std::vector<std::string> none;
    const auto it = varying.find(study);
    return it == varying.end() ? none : it->second;
  }
};

// The page's charts: each spec by id, and the placeholder the page puts where it goes.
struct Charts {
  json specs = json::object();

  std::string add(const json& spec) {
    const std::string id = fmt::format("chart{}", specs.size());
    specs[id] = spec;
    return fmt::format("<div class=\"chart\" id=\"{}\"></div>\n", id);
  }
};

// The batch's points with their KPIs, grouped by study, with the parameters each study varies.
Batch load_batch(SQLite::Database& db, std::int64_t batch_id) {
  Batch batch;
  std::vector<Point>& points = batch.points;
  {
    SQLite::Statement q(
        db,
        "SELECT s.id, s.study, s.hash, s.name, s.swept_values, s.text FROM scenarios s "
        "JOIN batch_scenarios b ON b.scenario_id = s.id WHERE b.batch_id = ? ORDER BY s.id");
    q.bind(1, batch_id);
    while (q.executeStep()) {
      points.push_back({q.getColumn(0).getInt64(),
                        q.getColumn(1).getString(),
                        q.getColumn(2).getString(),
                        q.getColumn(3).getString(),
                        q.getColumn(5).getString(),
                        json::parse(q.getColumn(4).getString()),
                        {}});
    }
    SQLite::Statement k(
        db,
        "SELECT name, n, mean, ci_low, ci_high, half_width FROM point_kpis WHERE scenario_id = ?");
    for (Point& p : points) {
      k.bind(1, p.id);
      while (k.executeStep()) {
        p.kpis[k.getColumn(0).getString()] = {
            {"n", k.getColumn(1).getInt64()},
            {"mean", k.getColumn(2).getDouble()},
            {"lo",
             k.getColumn(3).isNull() ? k.getColumn(2).getDouble() : k.getColumn(3).getDouble()},
            {"hi",
             k.getColumn(4).isNull() ? k.getColumn(2).getDouble() : k.getColumn(4).getDouble()},
            {"hw", k.getColumn(5).isNull() ? 0.0 : k.getColumn(5).getDouble()}};
      }
      k.reset();
    }
  }

  std::vector<std::string>& studies = batch.studies;
  auto& by_study = batch.by_study;
  auto& varying = batch.varying;
  // Studies in order of appearance, with the parameters that take more than one value.
  for (const Point& p : points) {
    if (!by_study.contains(p.study)) studies.push_back(p.study);
    by_study[p.study].push_back(&p);
  }
  for (const auto& s : studies) {
    const auto& ps = by_study[s];
    for (auto it = ps.front()->swept.begin(); it != ps.front()->swept.end(); ++it) {
      std::set<std::string> values;
      for (const Point* p : ps)
        values.insert(p->swept.value(it.key(), json("")).get<std::string>());
      if (values.size() > 1) varying[s].push_back(it.key());
    }
  }

  return batch;
}

// KPIs against each swept parameter.
std::string sweep_section(const Batch& b, Charts& charts) {
  std::string out;
  out += "<h2>Throughput and good items per hour against each swept parameter</h2>\n";
  for (const auto& s : b.studies) {
    const auto& params = b.varying_of(s);
    for (const std::string& param : params) {
      json rows = json::array();
      std::set<std::string> others_seen;
      for (const Point* p : b.by_study.at(s)) {
        std::set<std::string> other(params.begin(), params.end());
        other.erase(param);
        const std::string others = label_of(*p, other);
        others_seen.insert(others);
        for (const char* kpi : {"attempts_per_h", "good_per_h", "throughput_per_h"}) {
          if (!p->kpis.contains(kpi)) continue;
          if (std::string(kpi) == "throughput_per_h" && p->kpis.contains("good_per_h")) continue;
          const json& k = p->kpis.at(kpi);
          rows.push_back({{"x", p->swept.value(param, json("")).get<std::string>()},
                          {"others", others},
                          {"kpi", kpi},
                          {"mean", k["mean"]},
                          {"lo", k["lo"]},
                          {"hi", k["hi"]}});
        }
      }
      const std::string short_param = param.substr(param.rfind('.') + 1);
      out += charts.add(error_bar_chart(fmt::format("{}: against {}", s, short_param), rows,
                                        short_param, others_seen.size() > 1));
    }
  }
  return out;
}

// A Gantt chart of one cycle of each study's first point, from a traced run.
std::string cycle_section(const Batch& b, Charts& charts) {
  std::string out;
  out += "<h2>One cycle of each cell</h2>\n";
  for (const auto& s : b.studies) {
    scenarios::Scenario sc =
        scenarios::ScenarioLoader::load_string(b.by_study.at(s).front()->text, s);
    sc.run.horizon = engine::Time::seconds(120);
    sc.run.items.reset();
    sc.run.warmup = engine::Time::zero();
    engine::Trace trace;
    (void)scenarios::ScenarioRunner::run_replication(sc, 0, &trace);
    if (trace.records().empty()) continue;
    // The second cycle: from the second start of the first activity to the third.
    const std::string first = trace.records().front().activity;
    std::vector<double> starts;
    for (const auto& r : trace.records()) {
      if (r.activity == first) starts.push_back(r.start.to_seconds());
    }
    if (starts.size() < 3) continue;
    json rows = json::array();
    for (const auto& r : trace.records()) {
      const double from = r.start.to_seconds(), to = r.end.to_seconds();
      if (from + 1e-9 < starts[1] || from >= starts[2] - 1e-9) continue;
      rows.push_back({{"activity", r.activity},
                      {"start", from - starts[1]},
                      {"end", to - starts[1]},
                      {"duration", to - from},
                      {"item", r.item}});
    }
    json spec = {
        {"$schema", "https://vega.github.io/schema/vega-lite/v6.json"},
        {"title", fmt::format("{}: one cycle, {:.2f} s", s, starts[2] - starts[1])},
        {"data", {{"values", rows}}},
        {"mark", {{"type", "bar"}, {"tooltip", true}}},
        {"width", 520},
        {"encoding",
         {{"y", {{"field", "activity"}, {"type", "nominal"}, {"sort", nullptr}}},
          {"x", {{"field", "start"}, {"type", "quantitative"}, {"title", "s into the cycle"}}},
          {"x2", {{"field", "end"}}},
          {"color", {{"field", "activity"}, {"type", "nominal"}, {"legend", nullptr}}},
          {"tooltip", json::array({{{"field", "activity"}},
                                   {{"field", "start"}, {"format", ".3f"}},
                                   {{"field", "duration"}, {"format", ".3f"}},
                                   {{"field", "item"}}})}}}};
    out += charts.add(spec);
  }
  return out;
}

// Machine state shares per point, over its runs.
std::string machine_section(SQLite::Database& db, const Batch& b, Charts& charts) {
  std::string out;
  out += "<h2>Machine states</h2>\n";
  {
    SQLite::Statement q(db,
                        "SELECT m.machine, m.state, AVG(m.share) FROM machine_states m JOIN runs r "
                        "ON r.id = m.run_id WHERE r.scenario_id = ? GROUP BY m.machine, m.state");
    for (const auto& s : b.studies) {
      std::set<std::string> params(b.varying_of(s).begin(), b.varying_of(s).end());
      json rows = json::array();
      for (const Point* p : b.by_study.at(s)) {
        q.bind(1, p->id);
        while (q.executeStep()) {
          rows.push_back({{"point", label_of(*p, params)},
                          {"machine", q.getColumn(0).getString()},
                          {"state", q.getColumn(1).getString()},
                          {"share", q.getColumn(2).getDouble()}});
        }
        q.reset();
      }
      json spec = {
          {"$schema", "https://vega.github.io/schema/vega-lite/v6.json"},
          {"title", fmt::format("{}: share of time in each state", s)},
          {"data", {{"values", rows}}},
          {"facet", {{"column", {{"field", "machine"}, {"type", "nominal"}}}}},
          {"spec",
           {{"width", 220},
            {"mark", {{"type", "bar"}, {"tooltip", true}}},
            {"encoding",
             {{"x",
               {{"field", "point"}, {"type", "nominal"}, {"sort", nullptr}, {"title", nullptr}}},
              {"y",
               {{"field", "share"},
                {"type", "quantitative"},
                {"stack", "zero"},
                {"axis", {{"format", "%"}}}}},
              {"color",
               {{"field", "state"},
                {"type", "nominal"},
                {"scale", {{"domain", {"busy", "blocked", "starved", "failed", "idle"}}}}}},
              {"tooltip", json::array({{{"field", "point"}},
                                       {{"field", "state"}},
                                       {{"field", "share"}, {"format", ".1%"}}})}}}}}};
      out += charts.add(spec);
    }
  }
  return out;
}

// Failure Pareto per study, over its points.
std::string failure_section(const Batch& b, Charts& charts) {
  std::string out;
  out += "<h2>Failures</h2>\n";
  for (const auto& s : b.studies) {
    std::map<std::string, double> share;
    for (const Point* p : b.by_study.at(s)) {
      for (const auto& [name, k] : p->kpis) {
        if (name.rfind("failures.", 0) == 0)
          share[name.substr(9)] += k["mean"].get<double>() / double(b.by_study.at(s).size());
      }
    }
    if (share.empty()) continue;
    json rows = json::array();
    for (const auto& [kind, v] : share) rows.push_back({{"kind", kind}, {"share", v}});
    json spec = {
        {"$schema", "https://vega.github.io/schema/vega-lite/v6.json"},
        {"title", fmt::format("{}: failures by kind (share of attempts, mean over points)", s)},
        {"data", {{"values", rows}}},
        {"width", 360},
        {"mark", {{"type", "bar"}, {"tooltip", true}}},
        {"encoding",
         {{"x", {{"field", "kind"}, {"type", "nominal"}, {"sort", "-y"}, {"title", nullptr}}},
          {"y", {{"field", "share"}, {"type", "quantitative"}, {"axis", {{"format", ".1%"}}}}},
          {"tooltip",
           json::array({{{"field", "kind"}}, {{"field", "share"}, {"format", ".2%"}}})}}}};
    out += charts.add(spec);
  }
  return out;
}

// The calibrations against the papers' data.
std::string calibration_section(Charts& charts) {
  std::string out;
  out += "<h2>Calibration against the papers</h2>\n";
  const json cal = models::CalibrationReport::json();
  {
    json rows = json::array();
    for (const auto& m : cal["kale"]["marginals"]) {
      for (const auto& [series, key] :
           {std::pair{"published", "published"}, std::pair{"fitted", "fitted"}}) {
        rows.push_back({{"factor", m["factor"]},
                        {"level", m["level"]},
                        {"series", series},
                        {"rate", m[key]},
                        {"low", m["binomial_ci95"][0]},
                        {"high", m["binomial_ci95"][1]}});
      }
    }
    out += charts.add(
        {{"$schema", "https://vega.github.io/schema/vega-lite/v6.json"},
         {"title", "Kale: grab success by factor level, paper and model"},
         {"data", {{"values", rows}}},
         {"facet", {{"column", {{"field", "factor"}, {"type", "nominal"}}}}},
         {"resolve", {{"scale", {{"x", "independent"}}}}},
         {"spec",
          {{"width", 200},
           {"mark", {{"type", "bar"}, {"tooltip", true}}},
           {"encoding",
            {{"x", {{"field", "level"}, {"type", "nominal"}, {"sort", nullptr}}},
             {"xOffset", {{"field", "series"}}},
             {"y",
              {{"field", "rate"},
               {"type", "quantitative"},
               {"scale", {{"domain", {0.6, 1.0}}}},
               {"axis", {{"format", "%"}}}}},
             {"color", {{"field", "series"}, {"type", "nominal"}}},
             {"tooltip",
              json::array(
                  {{{"field", "level"}},
                   {{"field", "series"}},
                   {{"field", "rate"}, {"format", ".2%"}},
                   {{"field", "low"}, {"title", "paper 95 % low"}, {"format", ".1%"}},
                   {{"field", "high"}, {"title", "paper 95 % high"}, {"format", ".1%"}}})}}}}}});
  }
  {
    json rows = json::array();
    for (const auto& r : cal["broccoli"]["timing"]) {
      rows.push_back(
          {{"speed", r["speed_m_s"]}, {"series", "Table 4"}, {"total", r["published_total_s"]}});
      rows.push_back(
          {{"speed", r["speed_m_s"]}, {"series", "fit a + b/v"}, {"total", r["fitted_total_s"]}});
      rows.push_back({{"speed", r["speed_m_s"]},
                      {"series", "leave one out"},
                      {"total", r["leave_one_out_s"]}});
    }
    out += charts.add({{"$schema", "https://vega.github.io/schema/vega-lite/v6.json"},
                       {"title", "Broccoli: time per head by arm speed"},
                       {"data", {{"values", rows}}},
                       {"width", 360},
                       {"mark", {{"type", "line"}, {"point", true}, {"tooltip", true}}},
                       {"encoding",
                        {{"x",
                          {{"field", "speed"},
                           {"type", "quantitative"},
                           {"title", "arm speed (m/s)"},
                           {"scale", {{"zero", false}}}}},
                         {"y",
                          {{"field", "total"},
                           {"type", "quantitative"},
                           {"title", "s per head"},
                           {"scale", {{"zero", false}}}}},
                         {"color", {{"field", "series"}, {"type", "nominal"}}}}}});
  }
  {
    json rows = json::array();
    for (const auto& p : cal["seedling"]["performance"]) {
      const std::string tc =
          fmt::format("{}-cell {}", p["tray_cells"].get<int>(), p["crop"].get<std::string>());
      rows.push_back(
          {{"tray", tc}, {"series", "Table 6"}, {"success", p["published_success_pct"]}});
      rows.push_back(
          {{"tray", tc}, {"series", "model at 15 /min"}, {"success", p["model_success_pct"]}});
    }
    out += charts.add(
        {{"$schema", "https://vega.github.io/schema/vega-lite/v6.json"},
         {"title", "Seedlings: transplanting success by tray and crop"},
         {"data", {{"values", rows}}},
         {"width", 420},
         {"mark", {{"type", "bar"}, {"tooltip", true}}},
         {"encoding",
          {{"x", {{"field", "tray"}, {"type", "nominal"}, {"sort", nullptr}, {"title", nullptr}}},
           {"xOffset", {{"field", "series"}}},
           {"y",
            {{"field", "success"},
             {"type", "quantitative"},
             {"title", "success (%)"},
             {"scale", {{"domain", {85, 100}}}}}},
           {"color", {{"field", "series"}, {"type", "nominal"}}}}}});
  }
  return out;
}

// The KPI table: every point's KPIs with their 95 % half-widths.
std::string kpi_table(const Batch& b) {
  std::string table = "<table><thead><tr><th>study</th><th>point</th><th>runs</th>";
  const std::vector<std::string> columns = {"throughput_per_h", "attempts_per_h", "good_per_h",
                                            "success_rate", "cycle_time_s"};
  for (const auto& c : columns) table += "<th>" + c + "</th>";
  table += "</tr></thead><tbody>\n";
  for (const Point& p : b.points) {
    std::set<std::string> params(b.varying_of(p.study).begin(), b.varying_of(p.study).end());
    table += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{}</td>", escape_markup(p.study),
        escape_markup(label_of(p, params)),
        p.kpis.contains("throughput_per_h") ? p.kpis.at("throughput_per_h")["n"].get<int>() : 0);
    for (const auto& c : columns) {
      // Where a cell counts attempts, its good items are the throughput: show them once.
      if (c == "throughput_per_h" && p.kpis.contains("good_per_h")) {
        table += "<td></td>";
        continue;
      }
      if (!p.kpis.contains(c)) {
        table += "<td></td>";
        continue;
      }
      const json& k = p.kpis.at(c);
      const int digits = c == "success_rate" ? 4 : 1;
      table += fmt::format("<td>{:.{}f} &plusmn; {:.{}f}</td>", k["mean"].get<double>(), digits,
                           k["hw"].get<double>(), digits);
    }
    table += "</tr>\n";
  }
  table += "</tbody></table>\n";

  return table;
}

// The ideal cycle of each point's cells (event graph, every attempt succeeding) beside what
// the simulation made of it: the gap is what failures, retries and blocking cost. Empty when
// no point has a fixed cycle.
std::string ideal_section(const Batch& b) {
  std::string ideal =
      "<table><thead><tr><th>study</th><th>point</th><th>ideal per h</th><th>bottleneck</th>"
      "<th>attempts per h</th><th>good per h</th><th>lost to retries and waits</th>"
      "<th>lost to failures</th></tr></thead><tbody>\n";
  std::size_t ideal_rows = 0;
  for (const Point& p : b.points) {
    if (!p.kpis.contains("good_per_h") || !p.kpis.contains("attempts_per_h")) continue;
    std::vector<scheduling::CellSchedule> cells;
    try {
      cells = scheduling::ScheduleBuilder::build(
          scenarios::ScenarioLoader::load_string(p.text, p.study).line);
    } catch (const scheduling::SchedulingError&) {
      continue;  // no fixed cycle to compare with
    }
    double per_h = 0;
    std::vector<std::string> who;
    for (const auto& c : cells) {
      per_h += c.items_per_hour();
      for (const std::string& r : c.bottleneck()) who.push_back(r);
    }
    const double attempts = p.kpis.at("attempts_per_h")["mean"].get<double>();
    const double good = p.kpis.at("good_per_h")["mean"].get<double>();
    std::set<std::string> params(b.varying_of(p.study).begin(), b.varying_of(p.study).end());
    ideal += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{:.1f}</td><td>{}</td><td>{:.1f}</td><td>{:.1f} &plusmn; "
        "{:.1f}</td><td>{:.1f} ({:.1f} %)</td><td>{:.1f} ({:.1f} %)</td></tr>\n",
        escape_markup(p.study), escape_markup(label_of(p, params)), per_h,
        escape_markup(fmt::format("{}", fmt::join(who, ", "))), attempts, good,
        p.kpis.at("good_per_h")["hw"].get<double>(), per_h - attempts,
        100 * (per_h - attempts) / per_h, attempts - good, 100 * (attempts - good) / per_h);
    ++ideal_rows;
  }
  ideal += "</tbody></table>\n";

  if (ideal_rows == 0) return "";
  return "<h2>The ideal cycle against the simulation</h2>\n<p>Ideal: the cells' event graphs "
         "with every attempt succeeding (<code>cropline schedule</code>). Time lost to retries "
         "and waits is the ideal rate less the attempts made (negative where failed grabs spare "
         "an arm its wait for the belt); failures are attempts that gave no good item. Shares "
         "are of the ideal rate.</p>\n" +
         ideal;
}

}  // namespace

std::string Report::html(const std::string& db_path, std::optional<std::int64_t> batch_id) {
  SQLite::Database db(db_path, SQLite::OPEN_READONLY);
  if (!batch_id) {
    SQLite::Statement q(db, "SELECT MAX(id) FROM batches");
    if (!q.executeStep() || q.getColumn(0).isNull()) {
      throw InputError(fmt::format("{} holds no batch", db_path));
    }
    batch_id = q.getColumn(0).getInt64();
  }
  SQLite::Statement bq(db,
                       "SELECT name, sweep_text, seed, replications, started, finished, "
                       "software_version FROM batches WHERE id = ?");
  bq.bind(1, *batch_id);
  if (!bq.executeStep()) throw InputError(fmt::format("{} has no batch {}", db_path, *batch_id));
  const std::string batch_name = bq.getColumn(0).getString();
  const std::string sweep_text = bq.getColumn(1).getString();
  const std::int64_t seed = bq.getColumn(2).getInt64();
  const std::int64_t reps = bq.getColumn(3).getInt64();
  const std::string started = bq.getColumn(4).getString();
  const std::string finished =
      bq.getColumn(5).isNull() ? "not finished" : bq.getColumn(5).getString();
  const std::string version = bq.getColumn(6).getString();

  const Batch b = load_batch(db, *batch_id);
  Charts charts;
  std::string sections = sweep_section(b, charts);
  sections += cycle_section(b, charts);
  sections += machine_section(db, b, charts);
  sections += failure_section(b, charts);
  sections += calibration_section(charts);

  std::string out;
  out += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  out += fmt::format("<title>cropline report: {}</title>\n", escape_markup(batch_name));
  out += R"css(<style>
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1200px; color: #222; }
h1 { font-size: 1.6em; } h2 { font-size: 1.2em; margin-top: 2em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; font-size: 0.85em; } td, th { padding: 2px 8px; border-bottom: 1px solid #eee; text-align: right; }
td:first-child, td:nth-child(2), th:first-child, th:nth-child(2) { text-align: left; }
.chart { margin: 1em 0; } pre { background: #f6f6f6; padding: 1em; overflow-x: auto; font-size: 0.8em; }
#errors { color: #b00; white-space: pre-wrap; }
</style>
)css";
  out += "</head><body>\n";
  out += fmt::format("<h1>cropline report: {}</h1>\n", escape_markup(batch_name));
  out += fmt::format(
      "<p>Batch {} of <code>{}</code>: {} points, {} replications each, master seed {}. "
      "Started {}, finished {}. cropline {}; charts by {}.</p>\n",
      *batch_id, escape_markup(db_path), b.points.size(), reps, seed, escape_markup(started),
      escape_markup(finished), escape_markup(version), ReportAssets::versions());
  out += "<details><summary>The sweep</summary><pre>" + escape_markup(sweep_text) +
         "</pre></details>\n";
  out += "<div id=\"errors\"></div>\n";
  out += "<h2>KPIs per point (mean &plusmn; 95 % half-width)</h2>\n" + kpi_table(b);
  out += ideal_section(b);
  out += sections;
  out += "<script>" + std::string(ReportAssets::vega()) + "</script>\n";
  out += "<script>" + std::string(ReportAssets::vega_lite()) + "</script>\n";
  out += "<script>" + std::string(ReportAssets::vega_embed()) + "</script>\n";
  out += "<script>\nconst specs = " + script_json(charts.specs) + ";\n";
  out += R"js(const errors = [];
function report(e) { errors.push(String(e)); document.body.dataset.errors = errors.length;
  document.getElementById('errors').textContent = errors.join('\n'); }
window.addEventListener('error', (e) => report(e.message));
Promise.all(Object.entries(specs).map(([id, spec]) =>
  vegaEmbed('#' + id, spec, {actions: false, renderer: 'svg'})))
  .then(() => { document.body.dataset.charts = Object.keys(specs).length; })
  .catch(report);
</script>
</body></html>
)js";
  return out;
}

}  // namespace cropline::reports
