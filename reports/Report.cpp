#include "reports/Report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <vector>

#include "experiments/Sensitivity.hpp"
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/ConfidenceInterval.hpp"
#include "engine/InputError.hpp"
#include "engine/InputUncertainty.hpp"
#include "models/line/KpiVocabulary.hpp"
#include "reports/Animation.hpp"
#include "reports/Markup.hpp"
#include "reports/ReportAssets.hpp"
#include "reports/ResultStore.hpp"
#include "reports/StateColours.hpp"
#include "reports/TornadoSvg.hpp"
#include "scenarios/KpiUncertainty.hpp"
#include "scenarios/ScenarioLoader.hpp"

namespace cropline::reports {
namespace {

using nlohmann::json;
namespace kpi = models::kpi;

// Every chart is a Vega-Lite specification of this version.
constexpr const char* kVegaLiteSchema = "https://vega.github.io/schema/vega-lite/v6.json";

json vega_lite(json spec) {
  spec["$schema"] = kVegaLiteSchema;
  return spec;
}

std::string key(std::string_view name) {
  return std::string(name);
}

struct Point {
  std::int64_t id;
  std::string study, hash, name, text;
  std::int64_t outer_draws;  // 0 without parameter uncertainty
  json swept;
  std::map<std::string, json> kpis;  // name -> {mean, lo, hi, hw, n}
  std::map<std::string, json> artifacts;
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

// A swept value as a number when it reads as one ("2.8 m/s", "15 /min", "60"), so that axes
// and facets run 5, 10, 30, 60 and not 10, 30, 5, 60.
std::optional<double> leading_number(const std::string& v) {
  const char* begin = v.c_str();
  char* end = nullptr;
  const double x = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(x)) return std::nullopt;
  return x;
}

// Values in numeric order when every one is a number, else in the order given (the sweep's).
std::vector<std::string> in_value_order(std::vector<std::string> values) {
  if (std::all_of(values.begin(), values.end(),
                  [](const std::string& v) { return leading_number(v).has_value(); })) {
    std::stable_sort(values.begin(), values.end(), [](const std::string& a, const std::string& b) {
      return *leading_number(a) < *leading_number(b);
    });
  }
  return values;
}

std::string swept_value(const Point& p, const std::string& param) {
  return p.swept.value(param, json("")).get<std::string>();
}

// The distinct values of `param` over `points`, in value order.
std::vector<std::string> values_of(const std::vector<const Point*>& points,
                                   const std::string& param) {
  std::vector<std::string> seen;
  for (const Point* p : points) {
    const std::string v = swept_value(*p, param);
    if (std::find(seen.begin(), seen.end(), v) == seen.end()) seen.push_back(v);
  }
  return in_value_order(std::move(seen));
}

// The labels of the other parameters' combinations, ordered by those values in turn.
std::vector<std::string> others_in_order(const std::vector<const Point*>& points,
                                         const std::vector<std::string>& others) {
  std::vector<const Point*> sorted = points;
  std::vector<std::vector<std::string>> orders;
  for (const std::string& o : others) orders.push_back(values_of(points, o));
  const auto rank = [&](const Point* p) {
    std::vector<std::size_t> r;
    for (std::size_t i = 0; i < others.size(); ++i) {
      const auto& order = orders[i];
      r.push_back(static_cast<std::size_t>(
          std::find(order.begin(), order.end(), swept_value(*p, others[i])) - order.begin()));
    }
    return r;
  };
  std::stable_sort(sorted.begin(), sorted.end(),
                   [&](const Point* a, const Point* b) { return rank(a) < rank(b); });
  std::vector<std::string> labels;
  const std::set<std::string> other_set(others.begin(), others.end());
  for (const Point* p : sorted) {
    const std::string l = label_of(*p, other_set);
    if (std::find(labels.begin(), labels.end(), l) == labels.end()) labels.push_back(l);
  }
  return labels;
}

// A layered chart of `rows`, in columns by the other parameters' values ("others") when
// there is more than one combination of them.
json layered(json title, const json& rows, const json& layer,
             const std::vector<std::string>& facets) {
  json spec = vega_lite({{"title", std::move(title)}, {"data", {{"values", rows}}}});
  if (facets.size() > 1) {
    spec["facet"] = {
        {"column",
         {{"field", "others"}, {"type", "nominal"}, {"title", nullptr}, {"sort", facets}}}};
    spec["spec"] = {{"layer", layer}, {"width", 180}, {"height", 180}};
  } else {
    spec["layer"] = layer;
    spec["width"] = 360;
    spec["height"] = 220;
  }
  return spec;
}

// Means with their 95 % intervals against a swept parameter, one colour per KPI. The y axis
// starts where the data do (an effect of a few per cent is invisible on an axis from zero),
// and the subtitle says so.
json error_bar_chart(const std::string& title, const json& rows, const std::string& x_title,
                     const std::vector<std::string>& x_order,
                     const std::vector<std::string>& facet_order) {
  json layer = json::array();
  layer.push_back(
      {{"mark", {{"type", "errorbar"}, {"ticks", true}}},
       {"encoding",
        {{"x", {{"field", "x"}, {"type", "ordinal"}, {"sort", x_order}, {"title", x_title}}},
         {"y",
          {{"field", "lo"},
           {"type", "quantitative"},
           {"title", "per hour"},
           {"scale", {{"zero", false}}}}},
         {"y2", {{"field", "hi"}}},
         {"color", {{"field", "kpi"}, {"type", "nominal"}}}}}});
  layer.push_back(
      {{"mark", {{"type", "point"}, {"filled", true}, {"size", 60}, {"tooltip", true}}},
       {"encoding",
        {{"x", {{"field", "x"}, {"type", "ordinal"}, {"sort", x_order}}},
         {"y", {{"field", "mean"}, {"type", "quantitative"}}},
         {"color", {{"field", "kpi"}, {"type", "nominal"}, {"title", "KPI"}}},
         {"tooltip",
          json::array({{{"field", "kpi"}},
                       {{"field", "x"}, {"title", x_title}},
                       {{"field", "others"}, {"title", "other values"}},
                       {{"field", "mean"}, {"format", ".1f"}},
                       {{"field", "lo"}, {"title", "95 % low"}, {"format", ".1f"}},
                       {{"field", "hi"}, {"title", "95 % high"}, {"format", ".1f"}}})}}}});
  return layered({{"text", title}, {"subtitle", "the y axis does not start at zero"}}, rows, layer,
                 facet_order);
}

// A batch as the report sees it: points grouped by study, each study's points in the numeric
// order of its swept values, with the parameters each study varies (those that take more than
// one value, in sweep order) and each parameter's baseline (its first value in the sweep).
struct Batch {
  std::vector<Point> points;  // as stored
  std::vector<std::string> studies;
  std::map<std::string, std::vector<const Point*>> by_study;
  std::vector<const Point*> ordered;  // study by study, in value order
  std::map<std::string, std::vector<std::string>> varying;
  std::map<std::string, std::map<std::string, std::string>> baseline;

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

// The batch's points with their KPIs, grouped by study, with the parameters each study varies
// and their baselines (those the sweep names, else the first values).
Batch load_batch(ResultStore& store, const ResultStore::Batch& stored) {
  Batch batch;
  std::vector<Point>& points = batch.points;
  const json named = json::parse(stored.baselines);
  for (ResultStore::Point& p : store.points(stored.id)) {
    Point q{p.id, p.study, p.hash, p.name, p.text, p.outer_draws, json::parse(p.swept_values),
            {},   {}};
    for (const auto& [name, k] : p.kpis) {
      q.kpis[name] = {
          {"n", k.n}, {"mean", k.mean}, {"lo", k.low}, {"hi", k.high}, {"hw", k.half_width}};
      if (k.uncertainty_low && k.uncertainty_high && k.parameter_share) {
        q.kpis[name]["ulo"] = *k.uncertainty_low;
        q.kpis[name]["uhi"] = *k.uncertainty_high;
        q.kpis[name]["share"] = *k.parameter_share;
      }
    }
    for (const auto& [kind, content] : p.artifacts) q.artifacts[kind] = json::parse(content);
    points.push_back(std::move(q));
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
    auto& ps_sorted = by_study[s];
    std::vector<std::vector<std::string>> orders;
    for (const std::string& param : varying[s]) {
      batch.baseline[s][param] = swept_value(*ps_sorted.front(), param);
      if (named.contains(s) && named[s].contains(param)) {
        batch.baseline[s][param] = named[s][param].get<std::string>();
      }
      orders.push_back(values_of(ps_sorted, param));
    }
    const auto rank = [&](const Point* p) {
      std::vector<std::size_t> r;
      for (std::size_t i = 0; i < orders.size(); ++i) {
        const auto& o = orders[i];
        r.push_back(static_cast<std::size_t>(
            std::find(o.begin(), o.end(), swept_value(*p, varying[s][i])) - o.begin()));
      }
      return r;
    };
    std::stable_sort(ps_sorted.begin(), ps_sorted.end(),
                     [&](const Point* x, const Point* y) { return rank(x) < rank(y); });
    batch.ordered.insert(batch.ordered.end(), ps_sorted.begin(), ps_sorted.end());
  }

  return batch;
}

// What a study's charts of one KPI show: good items per hour where every point has them (a
// line with crop cells), else the line's throughput.
std::string measure_of(const std::vector<const Point*>& points) {
  return std::all_of(points.begin(), points.end(),
                     [](const Point* p) { return p->kpis.contains(key(kpi::good_per_h)); })
             ? key(kpi::good_per_h)
             : key(kpi::throughput_per_h);
}

// Good items per hour (or the line's throughput) over a study's first two swept parameters,
// the interval on hover; further parameters facet it.
std::string heat_map(const Batch& b, const std::string& study, Charts& charts) {
  const auto& params = b.varying_of(study);
  const auto& points = b.by_study.at(study);
  const std::string& px = params[0];
  const std::string& py = params[1];
  const std::vector<std::string> rest(params.begin() + 2, params.end());
  const std::set<std::string> rest_set(rest.begin(), rest.end());
  const std::string measure = measure_of(points);
  json rows = json::array();
  for (const Point* p : points) {
    const auto it = p->kpis.find(measure);
    if (it == p->kpis.end()) continue;
    rows.push_back({{"x", swept_value(*p, px)},
                    {"y", swept_value(*p, py)},
                    {"others", label_of(*p, rest_set)},
                    {"mean", it->second["mean"]},
                    {"lo", it->second["lo"]},
                    {"hi", it->second["hi"]}});
  }
  const std::string sx = px.substr(px.rfind('.') + 1), sy = py.substr(py.rfind('.') + 1);
  const json layer = json::array(
      {{{"mark", {{"type", "rect"}, {"tooltip", true}}},
        {"encoding",
         {{"color", {{"field", "mean"}, {"type", "quantitative"}, {"title", measure}}},
          {"tooltip",
           json::array({{{"field", "x"}, {"title", sx}},
                        {{"field", "y"}, {"title", sy}},
                        {{"field", "mean"}, {"format", ".1f"}},
                        {{"field", "lo"}, {"title", "95 % low"}, {"format", ".1f"}},
                        {{"field", "hi"}, {"title", "95 % high"}, {"format", ".1f"}}})}}}},
       {{"mark", {{"type", "text"}, {"fontSize", 10}}},
        {"encoding", {{"text", {{"field", "mean"}, {"format", ".0f"}}}}}}});
  json inner = {
      {"layer", layer},
      {"width", 60.0 * static_cast<double>(values_of(points, px).size())},
      {"height", 30.0 * static_cast<double>(values_of(points, py).size())},
      {"encoding",
       {{"x",
         {{"field", "x"}, {"type", "ordinal"}, {"title", sx}, {"sort", values_of(points, px)}}},
        {"y",
         {{"field", "y"}, {"type", "ordinal"}, {"title", sy}, {"sort", values_of(points, py)}}}}}};
  json spec = vega_lite({{"title", fmt::format("{}: {} over {} and {}", study, measure, sx, sy)},
                         {"data", {{"values", rows}}}});
  const auto facets = others_in_order(points, rest);
  if (facets.size() > 1) {
    spec["facet"] = {
        {"column",
         {{"field", "others"}, {"type", "nominal"}, {"title", nullptr}, {"sort", facets}}}};
    spec["spec"] = inner;
  } else {
    for (auto& [k, v] : inner.items()) spec[k] = v;
  }
  return charts.add(spec);
}

// The line's output against each swept parameter: what leaves the line (throughput) and the
// good items among it, in the parameter's numeric order; and, for a study that varies two
// parameters, a heat map of good items over both.
std::string sweep_section(const Batch& b, Charts& charts) {
  std::string out;
  out += "<h2>Throughput and good items per hour against each swept parameter</h2>\n";
  for (const auto& s : b.studies) {
    const auto& params = b.varying_of(s);
    const auto& points = b.by_study.at(s);
    for (const std::string& param : params) {
      json rows = json::array();
      std::vector<std::string> other(params.begin(), params.end());
      other.erase(std::find(other.begin(), other.end(), param));
      const std::set<std::string> other_set(other.begin(), other.end());
      for (const Point* p : points) {
        for (const std::string_view name : {kpi::throughput_per_h, kpi::good_per_h}) {
          const auto it = p->kpis.find(std::string(name));
          if (it == p->kpis.end()) continue;
          const json& k = it->second;
          rows.push_back({{"x", swept_value(*p, param)},
                          {"others", label_of(*p, other_set)},
                          {"kpi", std::string(name)},
                          {"mean", k["mean"]},
                          {"lo", k["lo"]},
                          {"hi", k["hi"]}});
        }
      }
      const std::string short_param = param.substr(param.rfind('.') + 1);
      out += charts.add(error_bar_chart(fmt::format("{}: against {}", s, short_param), rows,
                                        short_param, values_of(points, param),
                                        others_in_order(points, other)));
    }
    if (params.size() >= 2) out += heat_map(b, s, charts);
  }
  return out;
}

// Each point's difference from its study's baseline (the parameter's first value in the
// sweep, the other parameters held), paired by replication: points share their random numbers
// replication by replication, so the difference is far more precise than either level. A
// chart per swept parameter, and a sentence saying which values are distinguishable.
std::string differences_section(ResultStore& store, const Batch& b, Charts& charts) {
  std::string out;
  for (const auto& s : b.studies) {
    const auto& params = b.varying_of(s);
    const auto& points = b.by_study.at(s);
    const std::string measure = measure_of(points);
    std::map<std::int64_t, std::map<std::uint64_t, double>> runs;
    const auto runs_of = [&](const Point& p) -> const std::map<std::uint64_t, double>& {
      auto it = runs.find(p.id);
      if (it == runs.end()) it = runs.emplace(p.id, store.run_values(p.id, measure)).first;
      return it->second;
    };
    for (const std::string& param : params) {
      const std::string& baseline = b.baseline.at(s).at(param);
      std::vector<std::string> other(params.begin(), params.end());
      other.erase(std::find(other.begin(), other.end(), param));
      const std::set<std::string> other_set(other.begin(), other.end());
      const std::string short_param = param.substr(param.rfind('.') + 1);
      // Each point's paired differences from its baseline point, first, so that the level of
      // each interval can follow from how many the chart shows.
      struct Pair {
        const Point* point;
        engine::InputUncertainty::ByRun d;
      };
      std::vector<Pair> pairs;
      for (const Point* p : points) {
        if (swept_value(*p, param) == baseline) continue;
        const auto base = std::find_if(points.begin(), points.end(), [&](const Point* q) {
          if (swept_value(*q, param) != baseline) return false;
          return std::all_of(other.begin(), other.end(), [&](const std::string& o) {
            return swept_value(*q, o) == swept_value(*p, o);
          });
        });
        if (base == points.end()) continue;
        const auto& xs = runs_of(*p);
        const auto& bs = runs_of(**base);
        engine::InputUncertainty::ByRun d;
        for (const auto& [rep, x] : xs) {
          if (const auto it = bs.find(rep); it != bs.end()) d.emplace_back(rep, x - it->second);
        }
        if (d.size() >= 2) pairs.push_back({p, std::move(d)});
      }
      // A chart of m differences reads m verdicts: each interval at 1 - 0.05 / m (Bonferroni)
      // so that they hold together at 95 %, as `cropline compare` reads a family.
      const double level = engine::ConfidenceInterval::bonferroni_level(pairs.size());
      const std::string percent = fmt::format("{:.4g} %", 100 * level);
      json rows = json::array();
      std::vector<std::string> apart, alike;
      for (const Pair& pair : pairs) {
        const Point* p = pair.point;
        // Under parameter uncertainty pairs at one posterior draw share its parameters: the
        // interval is over the draws' mean differences.
        const auto ci = engine::InputUncertainty::mean_interval(
            pair.d, static_cast<std::uint64_t>(p->outer_draws), level);
        const bool distinct = !ci.contains(0.0);
        const std::string where = label_of(*p, other_set);
        const std::string what =
            fmt::format("{}{} ({:+.1f} &plusmn; {:.1f})", escape_markup(swept_value(*p, param)),
                        other.empty() ? "" : " at " + escape_markup(where), ci.mean, ci.half_width);
        (distinct ? apart : alike).push_back(what);
        rows.push_back({{"x", swept_value(*p, param)},
                        {"others", where},
                        {"mean", ci.mean},
                        {"lo", ci.lower()},
                        {"hi", ci.upper()},
                        {"pairs", pair.d.size()},
                        {"verdict", distinct ? "distinguishable" : "not distinguishable"}});
      }
      if (rows.empty()) continue;
      std::vector<std::string> order = values_of(points, param);
      order.erase(std::find(order.begin(), order.end(), baseline));
      const auto facets = others_in_order(points, other);
      const json layer = json::array(
          {{{"mark", {{"type", "rule"}, {"strokeDash", {4, 4}}, {"color", "#888"}}},
            {"encoding", {{"y", {{"datum", 0}}}}}},
           {{"mark", {{"type", "errorbar"}, {"ticks", true}}},
            {"encoding",
             {{"x", {{"field", "x"}, {"type", "ordinal"}, {"sort", order}, {"title", short_param}}},
              {"y",
               {{"field", "lo"},
                {"type", "quantitative"},
                {"title", fmt::format("{} minus baseline", measure)}}},
              {"y2", {{"field", "hi"}}}}}},
           {{"mark", {{"type", "point"}, {"filled", true}, {"size", 60}, {"tooltip", true}}},
            {"encoding",
             {{"x", {{"field", "x"}, {"type", "ordinal"}, {"sort", order}}},
              {"y", {{"field", "mean"}, {"type", "quantitative"}}},
              {"color",
               {{"field", "verdict"},
                {"type", "nominal"},
                {"title", nullptr},
                {"scale",
                 {{"domain", {"distinguishable", "not distinguishable"}},
                  {"range", {"#1f77b4", "#aaaaaa"}}}}}},
              {"tooltip",
               json::array({{{"field", "x"}, {"title", short_param}},
                            {{"field", "others"}, {"title", "other values"}},
                            {{"field", "mean"}, {"title", "difference"}, {"format", "+.2f"}},
                            {{"field", "lo"}, {"title", percent + " low"}, {"format", "+.2f"}},
                            {{"field", "hi"}, {"title", percent + " high"}, {"format", "+.2f"}},
                            {{"field", "pairs"}, {"title", "paired runs"}}})}}}}});
      const json spec =
          layered({{"text", fmt::format("{}: {} against {} {}", s, measure, short_param, baseline)},
                   {"subtitle",
                    rows.size() == 1
                        ? std::string("paired by replication, mean with its 95 % interval")
                        : fmt::format("paired by replication, mean with its {} interval, so that "
                                      "the {} hold together at 95 %",
                                      percent, rows.size())}},
                  rows, layer, facets);
      out += fmt::format(
          "<p class=\"verdict\"><b>{}, {}</b> against {} {}, in {} per point paired by "
          "replication: distinguishable from it: {}; not distinguishable: {}.</p>\n",
          escape_markup(s), escape_markup(short_param), escape_markup(short_param),
          escape_markup(baseline), measure,
          apart.empty() ? "none" : fmt::format("{}", fmt::join(apart, ", ")),
          alike.empty() ? "none" : fmt::format("{}", fmt::join(alike, ", ")));
      out += charts.add(spec);
    }
  }
  if (out.empty()) return "";
  return "<h2>Differences from a baseline</h2>\n<p>Each point against its study's baseline "
         "value of a parameter (the one the sweep names, else the first), with the other "
         "parameters held. The points share their random numbers "
         "replication by replication (common random numbers), so the paired difference is much "
         "more precise than the two levels' intervals suggest; a value is distinguishable from "
         "the baseline when the interval of the difference excludes zero. A chart of m "
         "differences gives each its interval at 1 - 0.05 / m (Bonferroni), so that the chart's "
         "verdicts hold together at 95 %.</p>\n" +
         out;
}

// The stored trace of a study's first cycle replayed beside its Gantt chart: the layout from
// the point's stored scenario, the motion from the stored trace. Empty when the store holds
// no replay or its scenario no longer reads.
std::string replay_of(const Point& p, std::size_t index) {
  const auto it = p.artifacts.find("replay");
  if (it == p.artifacts.end()) return "";
  json data;
  try {
    data = Animation::line_data(scenarios::ScenarioLoader::load_string(p.text, p.name).line);
  } catch (const InputError&) {
    return "";
  }
  for (const char* key : {"from", "to", "names", "activities", "records"}) {
    data[key] = it->second[key];
  }
  data["title"] = p.name;
  return fmt::format(
      "<div class=\"replay\" data-replay=\"{0}\"></div>\n"
      "<script type=\"application/json\" id=\"replay-data-{0}\">{1}</script>\n",
      index, script_json(data));
}

// A Gantt chart of one cycle of each study's first point, as the batch traced it, with its
// replay beside it.
std::string cycle_section(const Batch& b, Charts& charts) {
  std::string out;
  out += "<h2>One cycle of each cell</h2>\n";
  out +=
      "<p>Each study's first point, one cycle as the batch traced it: the Gantt chart of its "
      "activities, and beside it the same cycle replayed (press play). <code>cropline "
      "animate SCENARIO -o FILE.html</code> replays a whole run.</p>\n";
  std::size_t replays = 0;
  for (const auto& s : b.studies) {
    const Point& p = *b.by_study.at(s).front();
    const auto it = p.artifacts.find("cycle");
    if (it == p.artifacts.end()) {
      out += fmt::format(
          "<p class=\"note\">{}: no traced cycle in this store (written before "
          "batches stored them).</p>\n",
          escape_markup(s));
      continue;
    }
    const json& cycle = it->second;
    if (cycle["rows"].empty() || !cycle.contains("length_s")) continue;
    std::set<std::string> params(b.varying_of(s).begin(), b.varying_of(s).end());
    const double length = cycle["length_s"].get<double>();
    // The whole cycle: what is left of it after the last activity is the wait for the pace
    // (a paced cell idles until its next slot), drawn as a bar of its own.
    json rows = cycle["rows"];
    double last = 0;
    for (const json& r : rows) last = std::max(last, r["end"].get<double>());
    if (length - last > 1e-6) {
      rows.push_back({{"resource", rows.front().value("resource", json(""))},
                      {"activity", "wait for the pace"},
                      {"start", last},
                      {"end", length},
                      {"item", rows.front().value("item", json(nullptr))}});
    }
    json spec = vega_lite(
        {{"title", fmt::format("{} ({}): one cycle, {:.2f} s", s, label_of(p, params), length)},
         {"data", {{"values", rows}}},
         {"mark", {{"type", "bar"}, {"tooltip", true}}},
         {"width", 520},
         {"encoding",
          {{"y", {{"field", "activity"}, {"type", "nominal"}, {"sort", nullptr}}},
           {"x",
            {{"field", "start"},
             {"type", "quantitative"},
             {"title", "s into the cycle"},
             {"scale", {{"domain", {0, length}}}}}},
           {"x2", {{"field", "end"}}},
           {"color", {{"field", "activity"}, {"type", "nominal"}, {"legend", nullptr}}},
           {"tooltip", json::array({{{"field", "resource"}},
                                    {{"field", "activity"}},
                                    {{"field", "start"}, {"format", ".3f"}},
                                    {{"field", "end"}, {"format", ".3f"}},
                                    {{"field", "item"}}})}}}});
    out += "<div class=\"cycle-pair\" id=\"cycle-" + std::to_string(replays) + "\">" +
           charts.add(spec) + replay_of(p, replays) + "</div>\n";
    ++replays;
  }
  return out;
}

// Machine state shares per point, over its runs.
std::string machine_section(ResultStore& store, const Batch& b, Charts& charts) {
  std::string out;
  out += "<h2>Machine states</h2>\n";
  {
    for (const auto& s : b.studies) {
      std::set<std::string> params(b.varying_of(s).begin(), b.varying_of(s).end());
      json rows = json::array();
      for (const Point* p : b.by_study.at(s)) {
        for (const auto& m : store.machine_shares(p->id)) {
          rows.push_back({{"point", label_of(*p, params)},
                          {"machine", m.machine},
                          {"state", m.state},
                          {"share", m.share}});
        }
      }
      json spec = vega_lite(
          {{"title", fmt::format("{}: share of time in each state", s)},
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
                 {"scale",
                  {{"domain", {"busy", "blocked", "starved", "failed", "idle"}},
                   {"range", StateColours::kColours}}}}},
               {"tooltip", json::array({{{"field", "point"}},
                                        {{"field", "state"}},
                                        {{"field", "share"}, {"format", ".1%"}}})}}}}}});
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
        if (const auto kind = models::KpiVocabulary::member(name, kpi::failures)) {
          share[std::string(*kind)] += k["mean"].get<double>() / double(b.by_study.at(s).size());
        }
      }
    }
    if (share.empty()) continue;
    json rows = json::array();
    for (const auto& [kind, v] : share) rows.push_back({{"kind", kind}, {"share", v}});
    json spec = vega_lite(
        {{"title", fmt::format("{}: failures by kind (share of attempts, mean over points)", s)},
         {"data", {{"values", rows}}},
         {"width", 360},
         {"mark", {{"type", "bar"}, {"tooltip", true}}},
         {"encoding",
          {{"x", {{"field", "kind"}, {"type", "nominal"}, {"sort", "-y"}, {"title", nullptr}}},
           {"y", {{"field", "share"}, {"type", "quantitative"}, {"axis", {{"format", ".1%"}}}}},
           {"tooltip",
            json::array({{{"field", "kind"}}, {{"field", "share"}, {"format", ".2%"}}})}}}});
    out += charts.add(spec);
  }
  return out;
}

// The calibrations the batch used, against the papers' data.
// The calibrated models the batch used (a sweep of seedlings only shows the seedling model),
// beside the papers' numbers. Rates are drawn as points on axes that do not start at zero; a
// bar would have to.
std::string calibration_section(const std::string& stored, const Batch& b, Charts& charts) {
  // The stored text is the resolved scenario as TOML, which quotes with either mark.
  const auto used = [&](std::string_view type) {
    const std::string single = fmt::format("'{}'", type), dbl = fmt::format("\"{}\"", type);
    return std::any_of(b.points.begin(), b.points.end(), [&](const Point& p) {
      return p.text.find(single) != std::string::npos || p.text.find(dbl) != std::string::npos;
    });
  };
  const bool kale = used("kale_harvester"), broccoli = used("broccoli_picker"),
             seedling = used("seedling_transplanter");
  if (!kale && !broccoli && !seedling) return "";
  std::string out;
  out += "<h2>Calibration against the papers</h2>\n";
  if (stored.empty()) {
    return out +
           "<p class=\"note\">This store does not hold the calibration its batch used "
           "(it was written before batches stored it).</p>\n";
  }
  const json cal = json::parse(stored);
  if (kale) {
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
    out += charts.add(vega_lite(
        {{"title", "Kale: grab success by factor level, paper and model"},
         {"data", {{"values", rows}}},
         {"facet", {{"column", {{"field", "factor"}, {"type", "nominal"}}}}},
         {"resolve", {{"scale", {{"x", "independent"}}}}},
         {"spec",
          {{"width", 200},
           {"layer",
            json::array(
                {{{"transform", json::array({{{"filter", "datum.series == 'published'"}}})},
                  {"mark", {{"type", "errorbar"}, {"ticks", true}, {"color", "#999"}}},
                  {"encoding",
                   {{"x", {{"field", "level"}, {"type", "nominal"}, {"sort", nullptr}}},
                    {"y", {{"field", "low"}, {"type", "quantitative"}}},
                    {"y2", {{"field", "high"}}}}}},
                 {{"mark", {{"type", "point"}, {"filled", true}, {"size", 70}, {"tooltip", true}}},
                  {"encoding",
                   {{"x", {{"field", "level"}, {"type", "nominal"}, {"sort", nullptr}}},
                    {"xOffset", {{"field", "series"}}},
                    {"y",
                     {{"field", "rate"},
                      {"type", "quantitative"},
                      {"scale", {{"zero", false}}},
                      {"axis", {{"format", "%"}}}}},
                    {"color", {{"field", "series"}, {"type", "nominal"}}},
                    {"tooltip",
                     json::array(
                         {{{"field", "level"}},
                          {{"field", "series"}},
                          {{"field", "rate"}, {"format", ".2%"}},
                          {{"field", "low"}, {"title", "paper 95 % low"}, {"format", ".1%"}},
                          {{"field", "high"},
                           {"title", "paper 95 % high"},
                           {"format", ".1%"}}})}}}}})}}}}));
    out += "<p class=\"note\">Grey bars: the binomial 95 % interval of each published rate.</p>\n";
  }
  if (broccoli) {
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
    out += charts.add(vega_lite({{"title", "Broccoli: time per head by arm speed"},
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
                                   {"color", {{"field", "series"}, {"type", "nominal"}}}}}}));
  }
  if (seedling) {
    json rows = json::array();
    for (const auto& p : cal["seedling"]["performance"]) {
      const std::string tc =
          fmt::format("{}-cell {}", p["tray_cells"].get<int>(), p["crop"].get<std::string>());
      rows.push_back(
          {{"tray", tc}, {"series", "Table 6"}, {"success", p["published_success_pct"]}});
      rows.push_back(
          {{"tray", tc}, {"series", "model at 15 /min"}, {"success", p["model_success_pct"]}});
    }
    out += charts.add(vega_lite(
        {{"title", "Seedlings: transplanting success by tray and crop"},
         {"data", {{"values", rows}}},
         {"width", 420},
         {"mark", {{"type", "point"}, {"filled", true}, {"size", 70}, {"tooltip", true}}},
         {"encoding",
          {{"x", {{"field", "tray"}, {"type", "nominal"}, {"sort", nullptr}, {"title", nullptr}}},
           {"xOffset", {{"field", "series"}}},
           {"y",
            {{"field", "success"},
             {"type", "quantitative"},
             {"title", "success (%)"},
             {"scale", {{"zero", false}}}}},
           {"color", {{"field", "series"}, {"type", "nominal"}}}}}}));
  }
  return out;
}

// The KPI table: every point's KPIs with their 95 % half-widths; a column that no point has
// is left out.
std::string kpi_table(const Batch& b) {
  const std::vector<std::string> all = {key(kpi::throughput_per_h), key(kpi::attempts_per_h),
                                        key(kpi::good_per_h),       key(kpi::success_rate),
                                        key(kpi::cycle_time_s),     key(kpi::wip),
                                        key(kpi::time_in_system_s)};
  std::vector<std::string> columns;
  for (const std::string& c : all) {
    if (std::any_of(b.points.begin(), b.points.end(),
                    [&](const Point& p) { return p.kpis.contains(c); })) {
      columns.push_back(c);
    }
  }
  std::string table = "<table><thead><tr><th>study</th><th>point</th><th>runs</th>";
  for (const auto& c : columns) table += "<th>" + c + "</th>";
  table += "</tr></thead><tbody>\n";
  for (const Point* pp : b.ordered) {
    const Point& p = *pp;
    std::set<std::string> params(b.varying_of(p.study).begin(), b.varying_of(p.study).end());
    const std::string runs = key(kpi::throughput_per_h);
    // A nested point's intervals are over its posterior draws.
    const int n = p.kpis.contains(runs) ? p.kpis.at(runs)["n"].get<int>() : 0;
    table += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td>", escape_markup(p.study),
                         escape_markup(label_of(p, params)),
                         p.outer_draws > 0 ? fmt::format("{} draws", n) : std::to_string(n));
    for (const auto& c : columns) {
      if (!p.kpis.contains(c)) {
        table += "<td></td>";
        continue;
      }
      const json& k = p.kpis.at(c);
      const int digits = c == kpi::success_rate ? 4 : 1;
      table += fmt::format("<td>{:.{}f} &plusmn; {:.{}f}", k["mean"].get<double>(), digits,
                           k["hw"].get<double>(), digits);
      if (k.contains("ulo")) {
        table += fmt::format("<br><span class=\"uncertainty\">[{:.{}f}, {:.{}f}]</span>",
                             k["ulo"].get<double>(), digits, k["uhi"].get<double>(), digits);
      }
      table += "</td>";
    }
    table += "</tr>\n";
  }
  table += "</tbody></table>\n";
  return table;
}

// What the calibration data leave unknown, for each point run under parameter uncertainty:
// each KPI's uncertainty interval and parameter share, and for the first of good_per_h and
// success_rate each parameter group's part and what repeating its experiment would give.
std::string uncertainty_section(const Batch& b) {
  std::string rows;
  for (const Point* pp : b.ordered) {
    const Point& p = *pp;
    std::string measure;
    for (const std::string_view m : {kpi::good_per_h, kpi::success_rate, kpi::throughput_per_h}) {
      if (p.kpis.contains(key(m)) && p.kpis.at(key(m)).contains("ulo")) {
        measure = key(m);
        break;
      }
    }
    if (measure.empty()) continue;
    const json& k = p.kpis.at(measure);
    scenarios::KpiUncertainty u;
    u.low = k["ulo"].get<double>();
    u.high = k["uhi"].get<double>();
    u.parameter_share = k["share"].get<double>();
    if (const auto a = p.artifacts.find("uncertainty");
        a != p.artifacts.end() && a->second.contains(measure)) {
      std::vector<std::pair<std::string, double>> variances;
      for (auto it = a->second[measure].begin(); it != a->second[measure].end(); ++it) {
        variances.emplace_back(it.key(), it.value().get<double>());
      }
      u.attribute(variances);
    }
    std::string groups;
    for (const auto& g : u.groups) {
      groups += fmt::format("{} {:.0f} % (&plusmn;{:.3g} if repeated)<br>", escape_markup(g.name),
                            100 * g.share, g.half_width_if_repeated);
    }
    std::set<std::string> params(b.varying_of(p.study).begin(), b.varying_of(p.study).end());
    rows += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.4g} &plusmn; "
        "{:.3g}</td><td>[{:.4g}, "
        "{:.4g}]</td><td>{:.0f} %</td><td>{}</td></tr>\n",
        escape_markup(p.study), escape_markup(label_of(p, params)), p.outer_draws, measure,
        k["mean"].get<double>(), k["hw"].get<double>(), u.low, u.high, 100 * u.parameter_share,
        groups.empty() ? "not stored" : groups);
  }
  if (rows.empty()) return "";
  return "<h2>What the calibration data leave unknown</h2>\n<p>Points run under parameter "
         "uncertainty: each replication at every one of the posterior draws of the calibrated "
         "parameters. The mean carries its Monte Carlo interval, which narrows with more runs; "
         "the uncertainty interval is where the long-run value lies given the trials the "
         "calibration rests on, and does not narrow with more runs (docs/uncertainty.md). The "
         "parameter share is the part of a run's variance that comes from the parameters; each "
         "group's share is of that part, with the uncertainty half-width were the group's "
         "experiment repeated.</p>\n<table><thead><tr><th>study</th><th>point</th><th>draws</th>"
         "<th>KPI</th><th>mean</th><th>uncertainty</th><th>from parameters</th><th>by "
         "group</th></tr></thead><tbody>\n" +
         rows + "</tbody></table>\n";
}

// The named assumptions the batch's lines rest on, and for each study the tornado of its
// first point: each assumption at its alternatives, as the batch stored it.
std::string assumptions_section(const Batch& b, const std::string& calibration) {
  std::string tornadoes;
  for (const auto& s : b.studies) {
    const Point* first = b.by_study.at(s).empty() ? nullptr : b.by_study.at(s).front();
    for (const Point& p : b.points) {
      if (p.study == s && p.artifacts.contains("sensitivity")) first = &p;
    }
    if (!first || !first->artifacts.contains("sensitivity")) continue;
    const auto study = experiments::Sensitivity::from_json(first->artifacts.at("sensitivity"));
    if (study.bars.empty()) continue;
    std::set<std::string> params(b.varying_of(s).begin(), b.varying_of(s).end());
    tornadoes +=
        fmt::format("<h3>{} ({})</h3>\n<div class=\"tornado\">{}</div>\n", escape_markup(s),
                    escape_markup(label_of(*first, params)), TornadoSvg::render(study));
  }
  std::string ledger;
  if (!calibration.empty()) {
    const json c = json::parse(calibration);
    if (c.contains("assumptions")) {
      for (const auto& a : c["assumptions"]["overridable"]) {
        std::string alts;
        for (const auto& v : a["alternatives"]) {
          alts += (alts.empty() ? "" : ", ") + escape_markup(v.get<std::string>());
        }
        ledger += fmt::format(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"why\">{}</td></tr>\n",
            escape_markup(a["kind"].get<std::string>()), escape_markup(a["key"].get<std::string>()),
            escape_markup(a["default"].get<std::string>()), alts,
            escape_markup(a["source"].get<std::string>()));
      }
      for (const auto& f : c["assumptions"]["fixed"]) {
        ledger +=
            fmt::format("<tr><td colspan=\"4\">without a key</td><td class=\"why\">{}</td></tr>\n",
                        escape_markup(f.get<std::string>()));
      }
    }
  }
  if (ledger.empty() && tornadoes.empty()) return "";
  std::string out =
      "<h2>Assumptions</h2>\n<p>Every number the models use that no paper gives, with its "
      "default and the alternatives that bound it (a scenario key of the component kind); "
      "<code>cropline sensitivity</code> runs each alternative, one at a time, with common "
      "random numbers.</p>\n";
  if (!ledger.empty()) {
    out +=
        "<table class=\"ledger\"><thead><tr><th>kind</th><th>key</th><th>default</th>"
        "<th>alternatives</th><th>why</th></tr></thead><tbody>\n" +
        ledger + "</tbody></table>\n";
  }
  return out + tornadoes;
}

// What the stopping rule did: how many points reached the target half-width, and which ran to
// the maximum without reaching it.
std::string stopping_section(const Batch& b) {
  std::size_t reached = 0, ruled = 0;
  std::string missed;
  json rule;
  for (const Point* pp : b.ordered) {
    const auto it = pp->artifacts.find("stopping");
    if (it == pp->artifacts.end()) continue;
    const json& s = it->second;
    rule = s;
    ++ruled;
    if (s["reached"].get<bool>()) {
      ++reached;
      continue;
    }
    std::set<std::string> params(b.varying_of(pp->study).begin(), b.varying_of(pp->study).end());
    missed += fmt::format("<li>{} ({}): {} runs, half-width {}</li>\n", escape_markup(pp->study),
                          escape_markup(label_of(*pp, params)), s["runs"].get<std::uint64_t>(),
                          s["half_width"].is_null()
                              ? std::string("undefined")
                              : fmt::format("{:.4g}", s["half_width"].get<double>()));
  }
  if (ruled == 0) return "";
  std::string out = fmt::format(
      "<h2>Stopping rule</h2>\n<p>Replications were added until the 95 % half-width of "
      "<code>{}</code> was at most {:.4g}, up to {} runs a point: {} of {} points reached it.",
      escape_markup(rule["kpi"].get<std::string>()), rule["target_half_width"].get<double>(),
      rule["max_replications"].get<std::uint64_t>(), reached, ruled);
  if (missed.empty()) return out + "</p>\n";
  return out + " These stopped at the maximum without reaching it:</p>\n<ul class=\"missed\">\n" +
         missed + "</ul>\n";
}

// What each buffer held, per point: time-average content with its interval, the largest
// content over the runs' means, and the share of time full (when its feeder blocks).
std::string buffer_section(const Batch& b) {
  const std::string prefix = key(kpi::buffer) + ".";
  std::string rows;
  for (const Point* pp : b.ordered) {
    const Point& p = *pp;
    std::set<std::string> params(b.varying_of(p.study).begin(), b.varying_of(p.study).end());
    for (const auto& [name, k] : p.kpis) {
      const std::string suffix = ".mean_content";
      if (name.rfind(prefix, 0) != 0 || name.size() <= prefix.size() + suffix.size() ||
          name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
        continue;
      }
      const std::string buffer =
          name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
      const auto stat = [&](const char* what) -> const json* {
        const auto it = p.kpis.find(prefix + buffer + what);
        return it == p.kpis.end() ? nullptr : &it->second;
      };
      const json* max = stat(".max_content");
      const json* full = stat(".full_share");
      rows += fmt::format(
          "<tr><td>{}</td><td>{}</td><td>{}</td><td>{:.2f} &plusmn; {:.2f}</td><td>{}</td>"
          "<td>{}</td></tr>\n",
          escape_markup(p.study), escape_markup(label_of(p, params)), escape_markup(buffer),
          k["mean"].get<double>(), k["hw"].get<double>(),
          max ? fmt::format("{:.1f}", (*max)["mean"].get<double>()) : "",
          full ? fmt::format("{:.1f} &plusmn; {:.1f} %", 100 * (*full)["mean"].get<double>(),
                             100 * (*full)["hw"].get<double>())
               : "");
    }
  }
  if (rows.empty()) return "";
  return "<h2>Buffers and conveyors</h2>\n<p>What each buffer and conveyor held over the "
         "observation window (a conveyor: the items aboard, from loading to the hand-over at its "
         "end): its time-average content (mean over runs &plusmn; 95 % half-width), its largest "
         "content (mean over runs), and the share of the time it was full, when the machine "
         "feeding it is blocked.</p>\n<table><thead><tr><th>study</th><th>point</th><th>buffer "
         "or conveyor</th>"
         "<th>mean content</th><th>max content</th><th>time full</th></tr></thead><tbody>\n" +
         rows + "</tbody></table>\n";
}

// The ideal cycle of each point's cells (event graph, every attempt succeeding, as the batch
// scheduled it) beside what the simulation made of it: the gap is what failures, retries and
// blocking cost. Empty when no point has a fixed cycle.
std::string ideal_section(const Batch& b) {
  std::string ideal =
      "<table><thead><tr><th>study</th><th>point</th><th>ideal per h</th><th>bottleneck</th>"
      "<th>attempts per h</th><th>good per h</th><th>lost to retries and waits</th>"
      "<th>lost to failures</th></tr></thead><tbody>\n";
  std::size_t ideal_rows = 0;
  const std::string good_key = key(kpi::good_per_h), attempts_key = key(kpi::attempts_per_h);
  for (const Point* pp : b.ordered) {
    const Point& p = *pp;
    if (!p.kpis.contains(good_key) || !p.kpis.contains(attempts_key)) continue;
    const auto it = p.artifacts.find("schedule");
    if (it == p.artifacts.end() || !it->second.contains("cells")) continue;
    double per_h = 0;
    std::vector<std::string> who;
    for (const json& c : it->second["cells"]) {
      per_h += c["items_per_h"].get<double>();
      for (const json& r : c["bottleneck"]) who.push_back(r.get<std::string>());
    }
    const double attempts = p.kpis.at(attempts_key)["mean"].get<double>();
    const double good = p.kpis.at(good_key)["mean"].get<double>();
    std::set<std::string> params(b.varying_of(p.study).begin(), b.varying_of(p.study).end());
    ideal += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{:.1f}</td><td>{}</td><td>{:.1f}</td><td>{:.1f} &plusmn; "
        "{:.1f}</td><td>{:.1f} ({:.1f} %)</td><td>{:.1f} ({:.1f} %)</td></tr>\n",
        escape_markup(p.study), escape_markup(label_of(p, params)), per_h,
        escape_markup(fmt::format("{}", fmt::join(who, ", "))), attempts, good,
        p.kpis.at(good_key)["hw"].get<double>(), per_h - attempts, 100 * (per_h - attempts) / per_h,
        attempts - good, 100 * (attempts - good) / per_h);
    ++ideal_rows;
  }
  ideal += "</tbody></table>\n";

  if (ideal_rows == 0) return "";
  return "<h2>The ideal cycle against the simulation</h2>\n<p>Ideal: the cells' event graphs "
         "with every attempt succeeding (<code>cropline schedule</code>), as the batch scheduled "
         "them. Time lost to retries and waits is the ideal rate less the attempts made "
         "(negative where failed grabs spare an arm its wait for the belt); failures are "
         "attempts that gave no good item. Shares are of the ideal rate.</p>\n" +
         ideal;
}

// Every KPI's definition and unit, from the one vocabulary (docs/kpis.md is the same text).
std::string glossary_section() {
  std::string out =
      "<h2>KPI glossary</h2>\n<table><thead><tr><th>KPI</th><th>unit</th><th>what it is</th>"
      "</tr></thead><tbody>\n";
  for (const models::KpiDefinition& d : models::KpiVocabulary::all()) {
    out += fmt::format("<tr><td><code>{}{}</code></td><td>{}</td><td>{}</td></tr>\n",
                       escape_markup(d.name), d.family ? ".&lt;kind&gt;" : "",
                       escape_markup(d.unit), escape_markup(d.description));
  }
  return out + "</tbody></table>\n";
}

// Replaces each {{name}} of the page template once, in one pass, so that nothing substituted
// (a script that happens to hold braces) is read as a placeholder.
std::string fill(std::string_view page, const std::map<std::string, std::string>& values) {
  std::string out;
  std::size_t at = 0;
  for (;;) {
    const std::size_t open = page.find("{{", at);
    if (open == std::string_view::npos) break;
    const std::size_t close = page.find("}}", open);
    out += page.substr(at, open - at);
    out += values.at(std::string(page.substr(open + 2, close - open - 2)));
    at = close + 2;
  }
  out += page.substr(at);
  return out;
}

}  // namespace

std::string Report::html(const std::string& db_path, std::optional<std::int64_t> batch_id) {
  ResultStore store(db_path, ResultStore::Access::read);
  const ResultStore::Batch batch = store.batch(batch_id);
  const Batch b = load_batch(store, batch);
  Charts charts;
  std::string sections = sweep_section(b, charts);
  sections += differences_section(store, b, charts);
  sections += cycle_section(b, charts);
  sections += machine_section(store, b, charts);
  sections += failure_section(b, charts);
  sections += calibration_section(batch.calibration, b, charts);
  sections += assumptions_section(b, batch.calibration);
  sections += glossary_section();

  std::string body;
  body += fmt::format("<h1>cropline report: {}</h1>\n", escape_markup(batch.name));
  body += fmt::format(
      "<p>Batch {} of <code>{}</code>: {} points, {} replications each, master seed {}. "
      "Started {}, finished {}. cropline {}; charts by {}.</p>\n",
      batch.id, escape_markup(db_path), b.points.size(), batch.replications, batch.seed,
      escape_markup(batch.started), escape_markup(batch.finished.value_or("not finished")),
      escape_markup(batch.software_version), ReportAssets::versions());
  body += "<details><summary>The sweep</summary><pre>" + escape_markup(batch.sweep_text) +
          "</pre></details>\n";
  body += "<div id=\"errors\"></div>\n";
  const bool nested = std::any_of(b.points.begin(), b.points.end(),
                                  [](const Point& p) { return p.outer_draws > 0; });
  body += std::string("<h2>KPIs per point (mean &plusmn; 95 % half-width)</h2>\n") +
          (nested ? "<p>Under each mean of a point run under parameter uncertainty, the 95 % "
                    "uncertainty interval given the calibration data.</p>\n"
                  : "") +
          kpi_table(b);
  body += uncertainty_section(b);
  body += ideal_section(b);
  body += stopping_section(b);
  body += buffer_section(b);
  body += sections;
  return fill(ReportAssets::page(),
              {{"title", escape_markup(batch.name)},
               {"style", std::string(ReportAssets::style())},
               {"body", body},
               {"vega", std::string(ReportAssets::vega())},
               {"vega_lite", std::string(ReportAssets::vega_lite())},
               {"vega_embed", std::string(ReportAssets::vega_embed())},
               {"specs", script_json(charts.specs)},
               {"script", std::string(ReportAssets::script())},
               {"replay_style", std::string(ReportAssets::replay_style())},
               {"replay_script", std::string(ReportAssets::replay_script())}});
}

}  // namespace cropline::reports
