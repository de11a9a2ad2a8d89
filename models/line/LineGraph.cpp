#include "models/line/LineGraph.hpp"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <map>

#include <boost/graph/breadth_first_search.hpp>
#include <boost/graph/reverse_graph.hpp>
#include <boost/graph/topological_sort.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "models/cells/Workcell.hpp"
#include "models/equipment/Conveyor.hpp"
#include "models/equipment/Station.hpp"
#include "models/line/LineError.hpp"
#include "models/presets/BroccoliPicker.hpp"
#include "models/presets/KaleHarvester.hpp"
#include "models/presets/Presets.hpp"
#include "models/presets/SeedlingTransplanter.hpp"

namespace cropline::models {
namespace {

template <class G>
std::vector<bool> reachable_from(const G& g, const std::vector<std::size_t>& starts) {
  std::vector<bool> seen(boost::num_vertices(g), false);
  std::vector<std::size_t> stack(starts);
  for (const std::size_t s : starts) seen[s] = true;
  while (!stack.empty()) {
    const std::size_t v = stack.back();
    stack.pop_back();
    for (auto [it, end] = boost::adjacent_vertices(v, g); it != end; ++it) {
      if (!seen[*it]) {
        seen[*it] = true;
        stack.push_back(*it);
      }
    }
  }
  return seen;
}

}  // namespace

LineGraph::LineGraph(const LineSpec& spec)
    : spec_(spec), attributes_(spec), graph_(spec.components.size()) {
  const auto& comps = spec.components;
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < comps.size(); ++i) {
    const std::string& name = comps[i]->name();
    if (name.empty()) throw LineError(fmt::format("component {} has no name", i + 1), i, {});
    if (!index.emplace(name, i).second) {
      throw LineError(fmt::format("component '{}' is declared twice", name), i, {});
    }
  }
  if (comps.empty()) throw LineError("the line has no components", {}, {});

  for (std::size_t t = 0; t < spec.transfers.size(); ++t) {
    const auto& tr = spec.transfers[t];
    const auto from = index.find(tr.from), to = index.find(tr.to);
    if (from == index.end()) {
      throw LineError(fmt::format("transfer from unknown component '{}'", tr.from), {}, t);
    }
    if (to == index.end()) {
      throw LineError(fmt::format("transfer to unknown component '{}'", tr.to), {}, t);
    }
    if (from->second == to->second) {
      throw LineError(fmt::format("component '{}' transfers to itself", tr.from), {}, t);
    }
    const Role kind_from = comps[from->second]->kind().role;
    const Role kind_to = comps[to->second]->kind().role;
    if (kind_from == Role::sink) {
      throw LineError(fmt::format("sink '{}' cannot pass items on", tr.from), {}, t);
    }
    if (kind_to == Role::source) {
      throw LineError(fmt::format("source '{}' cannot receive items", tr.to), {}, t);
    }
    if (kind_from == Role::buffer && kind_to == Role::buffer) {
      throw LineError(
          fmt::format("buffer '{}' feeds buffer '{}': put a machine between them", tr.from, tr.to),
          {}, t);
    }
    if (kind_from == Role::buffer && kind_to == Role::sink) {
      throw LineError(
          fmt::format("buffer '{}' feeds sink '{}' directly: nothing would take items off it",
                      tr.from, tr.to),
          {}, t);
    }
    boost::add_edge(from->second, to->second, t, graph_);
  }
  // A crop cell's failed items, as edges after the transfers: they count for reaching a sink
  // and for loops, not as a way out a route rule chooses.
  std::size_t edge = spec.transfers.size();
  for (const std::string& from : spec.failed_in_place) {
    const std::size_t f = index.at(from);
    if (!Presets::workcell_of(comps[f])) {
      throw LineError(fmt::format("{} '{}' leaves its failed items in place, but only a crop "
                                  "cell's failed plant stays where it grew",
                                  LineSpec::kind_of(comps[f]), from),
                      f, {});
    }
  }
  for (const auto& [from, to] : spec.failed_to) {
    const std::size_t f = index.at(from);
    const auto t = index.find(to);
    const auto* station = LineSpec::get<Station>(comps[f]);
    const bool scraps = station && station->breakdowns &&
                        station->breakdowns->after_repair == BreakdownSpec::AfterRepair::scrap;
    if (!Presets::workcell_of(comps[f]) && !scraps) {
      throw LineError(fmt::format("{} '{}' has 'failed_to', but only a crop cell (a workcell "
                                  "with a crop, or a paper's machine) or a station whose "
                                  "breakdowns scrap the part (after_repair = \"scrap\") fails "
                                  "items",
                                  LineSpec::kind_of(comps[f]), from),
                      f, {});
    }
    if (t == index.end()) {
      throw LineError(fmt::format("{} '{}' sends its failed items to '{}', which is not "
                                  "a component of the line",
                                  LineSpec::kind_of(comps[f]), from, to),
                      f, {});
    }
    if (t->second == f || comps[t->second]->kind().role == Role::source) {
      throw LineError(
          fmt::format("{} '{}' cannot send its failed items to {} '{}'",
                      LineSpec::kind_of(comps[f]), from, LineSpec::kind_of(comps[t->second]), to),
          f, {});
    }
    boost::add_edge(f, t->second, edge++, graph_);
  }

  std::vector<std::size_t> sources, sinks;
  for (std::size_t i = 0; i < comps.size(); ++i) {
    const std::string& name = comps[i]->name();
    const auto outs = transfers_out(i), ins = boost::in_degree(i, graph_);
    const Role k = comps[i]->kind().role;
    if (k == Role::source) sources.push_back(i);
    if (k == Role::sink) sinks.push_back(i);
    if (k != Role::sink && outs == 0) {
      throw LineError(
          fmt::format("{} '{}' sends its items nowhere", LineSpec::kind_of(comps[i]), name), i, {});
    }
    const auto route = spec.routes.find(name);
    if (k == Role::buffer && route != spec.routes.end()) {
      throw LineError(fmt::format("buffer '{}' has a route rule: the machines a buffer feeds "
                                  "take its items as they come free; give the rule to the "
                                  "component that feeds it",
                                  name),
                      i, {});
    }
    if (k != Role::sink && k != Role::buffer && outs > 1 && route == spec.routes.end()) {
      throw LineError(
          fmt::format("{} '{}' has {} transfers out: give it a route rule ({}) to say how it "
                      "chooses, or put a buffer after it that the next machines share",
                      LineSpec::kind_of(comps[i]), name, outs,
                      fmt::join(RouteRules::names(), ", ")),
          i, {});
    }
    if (route != spec.routes.end() && outs < 2) {
      throw LineError(fmt::format("{} '{}' has a route rule but {} transfer out: a route chooses "
                                  "between several",
                                  LineSpec::kind_of(comps[i]), name, outs),
                      i, {});
    }
    if (const auto merge = spec.merges.find(name); merge != spec.merges.end()) {
      if (ins < 2) {
        throw LineError(fmt::format("{} '{}' has a merge rule but {} transfer in: a merge "
                                    "chooses between several senders",
                                    LineSpec::kind_of(comps[i]), name, ins),
                        i, {});
      }
      if (k == Role::sink) {
        throw LineError(fmt::format("sink '{}' has a merge rule, but a sink takes every item at "
                                    "once and never has senders waiting to choose between",
                                    name),
                        i, {});
      }
    }
    if (k != Role::source && ins == 0) {
      throw LineError(fmt::format("{} '{}' receives no items", LineSpec::kind_of(comps[i]), name),
                      i, {});
    }
    for (auto [it, end] = boost::out_edges(i, graph_); k == Role::source && it != end; ++it) {
      const std::size_t next = boost::target(*it, graph_);
      if (comps[i]->endless() && comps[next]->unbounded()) {
        throw LineError(fmt::format("saturated source '{}' feeds unbounded buffer '{}', which "
                                    "would fill without end",
                                    name, comps[next]->name()),
                        i, {});
      }
    }
  }
  for (std::size_t i = 0; i < comps.size(); ++i) {
    if (boost::in_degree(i, graph_) < 2) continue;
    for (auto [it, end] = boost::in_edges(i, graph_); it != end; ++it) {
      const std::size_t from = boost::source(*it, graph_);
      if (comps[from]->kind().role == Role::buffer && comps[i]->kind().role != Role::buffer) {
        throw LineError(fmt::format("{} '{}' is fed by buffer '{}' and by other components: "
                                    "route them all through the buffer",
                                    LineSpec::kind_of(comps[i]), LineSpec::name_of(comps[i]),
                                    LineSpec::name_of(comps[from])),
                        i, {});
      }
    }
  }
  if (sources.empty()) throw LineError("the line has no source", {}, {});
  if (sinks.empty()) throw LineError("the line has no sink", {}, {});

  const std::vector<bool> fed = reachable_from(graph_, sources);
  const std::vector<bool> drains = reachable_from(boost::make_reverse_graph(graph_), sinks);
  for (std::size_t i = 0; i < comps.size(); ++i) {
    if (!fed[i]) {
      throw LineError(fmt::format("{} '{}' is not reachable from any source",
                                  LineSpec::kind_of(comps[i]), LineSpec::name_of(comps[i])),
                      i, {});
    }
    if (!drains[i]) {
      throw LineError(fmt::format("{} '{}' does not lead to any sink", LineSpec::kind_of(comps[i]),
                                  LineSpec::name_of(comps[i])),
                      i, {});
    }
  }

  check_routes();
  check_loops();
  check_crews();
  check_calendars();

  try {
    std::vector<std::size_t> reversed;
    boost::topological_sort(graph_, std::back_inserter(reversed));
    order_.assign(reversed.rbegin(), reversed.rend());
  } catch (const boost::not_a_dag&) {
    order_.clear();  // loops are allowed (a recirculating conveyor); no flow order then
  }
}

void LineGraph::check_calendars() const {
  for (std::size_t i = 0; i < spec_.components.size(); ++i) {
    const std::string& name = spec_.components[i]->name();
    const Role role = spec_.components[i]->kind().role;
    const auto named = spec_.component_calendars.find(name);
    const bool planned = spec_.maintenance.contains(name);
    if ((named != spec_.component_calendars.end() || planned) &&
        (role == Role::buffer || role == Role::sink)) {
      throw LineError(fmt::format("{} '{}' has a {}, but only sources, machines and conveyors "
                                  "work to one",
                                  LineSpec::kind_of(spec_.components[i]), name,
                                  planned ? "maintenance plan" : "calendar"),
                      i, {});
    }
    if (named != spec_.component_calendars.end() && !spec_.calendars.contains(named->second)) {
      throw LineError(fmt::format("{} '{}' follows calendar '{}', which is not among the line's "
                                  "[[calendar]] tables",
                                  LineSpec::kind_of(spec_.components[i]), name, named->second),
                      i, {});
    }
    try {
      (void)spec_.calendar_of(name, spec_.shifts);
    } catch (const std::invalid_argument& e) {
      throw LineError(fmt::format("{} '{}': its calendar and its maintenance: {}",
                                  LineSpec::kind_of(spec_.components[i]), name, e.what()),
                      i, {});
    }
  }
  for (const LineSpec::Crew& crew : spec_.crews) {
    if (!crew.calendar.empty() && !spec_.calendars.contains(crew.calendar)) {
      throw LineError(fmt::format("crew '{}' follows calendar '{}', which is not among the "
                                  "line's [[calendar]] tables",
                                  crew.name, crew.calendar),
                      {}, {});
    }
  }
}

void LineGraph::check_crews() const {
  auto declared = [&](const std::string& crew) {
    return std::any_of(spec_.crews.begin(), spec_.crews.end(),
                       [&](const LineSpec::Crew& c) { return c.name == crew; });
  };
  for (std::size_t i = 0; i < spec_.components.size(); ++i) {
    // The parts of cells that fail, as the messages name them.
    std::vector<std::pair<std::string, const std::vector<BreakdownSpec>*>> parts;
    const ComponentSpec& component = *spec_.components[i];
    if (const auto* w = LineSpec::get<Workcell>(spec_.components[i])) {
      for (std::size_t r = 0; r < w->breakdowns.size(); ++r) {
        parts.emplace_back(fmt::format("resource '{}' of workcell '{}'", w->resources[r], w->name),
                           &w->breakdowns[r]);
      }
    } else if (const auto* k = LineSpec::get<KaleHarvester>(spec_.components[i])) {
      parts.emplace_back(fmt::format("{} '{}' (its arms)", component.kind().name, k->name),
                         &k->arm_breakdowns);
    } else if (const auto* b = LineSpec::get<BroccoliPicker>(spec_.components[i])) {
      parts.emplace_back(fmt::format("{} '{}' (its arm)", component.kind().name, b->name),
                         &b->arm_breakdowns);
    } else if (const auto* t = LineSpec::get<SeedlingTransplanter>(spec_.components[i])) {
      parts.emplace_back(fmt::format("{} '{}' (its gantry)", component.kind().name, t->name),
                         &t->gantry_breakdowns);
    }
    for (const auto& [part, modes] : parts) {
      for (const BreakdownSpec& b : *modes) {
        if (!b.repair_crew.empty() && !declared(b.repair_crew)) {
          throw LineError(fmt::format("{} names crew '{}', which is not among the line's "
                                      "[[crew]] tables",
                                      part, b.repair_crew),
                          i, {});
        }
      }
    }
    if (const auto* c = LineSpec::get<Conveyor>(spec_.components[i])) {
      std::vector<const BreakdownSpec*> modes;
      if (c->breakdowns) modes.push_back(&*c->breakdowns);
      for (const BreakdownSpec& b : c->failure_modes) modes.push_back(&b);
      for (const BreakdownSpec* b : modes) {
        if (!b->repair_crew.empty() && !declared(b->repair_crew)) {
          throw LineError(fmt::format("conveyor '{}' names crew '{}', which is not among the "
                                      "line's [[crew]] tables",
                                      c->name, b->repair_crew),
                          i, {});
        }
      }
    }
    const auto* s = LineSpec::get<Station>(spec_.components[i]);
    if (s == nullptr) continue;
    std::vector<const std::string*> crews = {&s->operator_crew,
                                             s->breakdowns ? &s->breakdowns->repair_crew : nullptr};
    for (const BreakdownSpec& b : s->failure_modes) crews.push_back(&b.repair_crew);
    if (s->setup) {
      crews.push_back(&s->setup->crew);
      if (!s->setup->on_change.empty() && !attributes_.index_of(s->setup->on_change)) {
        throw LineError(fmt::format("station '{}' sets up on a change of attribute '{}', which "
                                    "no source, station or crop cell of the line gives its items",
                                    s->name, s->setup->on_change),
                        i, {});
      }
    }
    for (const std::string* crew : crews) {
      if (crew != nullptr && !crew->empty() && !declared(*crew)) {
        throw LineError(fmt::format("station '{}' names crew '{}', which is not among the "
                                    "line's [[crew]] tables",
                                    s->name, *crew),
                        i, {});
      }
    }
  }
}

std::vector<std::size_t> LineGraph::destinations_by_value(std::size_t component) const {
  const std::string& name = spec_.components[component]->name();
  const std::size_t a = *attributes_.index_of(spec_.route_attributes.at(name));
  const std::vector<std::string>& values = attributes_.all()[a].values;
  const std::vector<Out> outs = downstreams(component);
  std::vector<std::optional<std::size_t>> to(values.size());
  std::optional<std::size_t> rest;
  for (std::size_t o = 0; o < outs.size(); ++o) {
    const LineSpec::Transfer& tr = spec_.transfers[outs[o].transfer];
    if (tr.when.empty()) {
      if (rest) {
        throw LineError(fmt::format("the transfers from '{}' to '{}' and to '{}' both take the "
                                    "values no other transfer names; give one of them 'when'",
                                    name, spec_.transfers[outs[*rest].transfer].to, tr.to),
                        {}, outs[o].transfer);
      }
      rest = o;
    }
    for (const std::string& v : tr.when) {
      const auto it = std::find(values.begin(), values.end(), v);
      if (it == values.end()) {
        throw LineError(
            fmt::format("the transfer from '{}' to '{}' names value '{}', which "
                        "attribute '{}' does not have (it has {})",
                        name, tr.to, v, attributes_.all()[a].name, fmt::join(values, ", ")),
            {}, outs[o].transfer);
      }
      auto& slot = to[std::size_t(it - values.begin())];
      if (slot) {
        throw LineError(fmt::format("value '{}' of attribute '{}' is named by the transfers "
                                    "from '{}' to '{}' and to '{}'",
                                    v, attributes_.all()[a].name, name,
                                    spec_.transfers[outs[*slot].transfer].to, tr.to),
                        {}, outs[o].transfer);
      }
      slot = o;
    }
  }
  std::vector<std::size_t> out;
  for (std::size_t v = 0; v < values.size(); ++v) {
    if (!to[v] && !rest) {
      throw LineError(fmt::format("{} '{}' routes by attribute '{}', but no transfer takes "
                                  "value '{}'; name it in a 'when', or leave one transfer "
                                  "without 'when' for the rest",
                                  LineSpec::kind_of(spec_.components[component]), name,
                                  attributes_.all()[a].name, values[v]),
                      component, {});
    }
    out.push_back(to[v] ? *to[v] : *rest);
  }
  return out;
}

void LineGraph::check_routes() const {
  for (const auto& [name, attribute] : spec_.route_attributes) {
    const std::size_t i = index_of(name);
    const auto route = spec_.routes.find(name);
    if (route == spec_.routes.end() || route->second != RouteRule::attribute) {
      throw LineError(fmt::format("{} '{}' has a 'route_attribute', which only route = "
                                  "\"attribute\" uses",
                                  LineSpec::kind_of(spec_.components[i]), name),
                      i, {});
    }
    if (!attributes_.index_of(attribute)) {
      throw LineError(fmt::format("{} '{}' routes by attribute '{}', which no source or station "
                                  "of the line gives its items",
                                  LineSpec::kind_of(spec_.components[i]), name, attribute),
                      i, {});
    }
    (void)destinations_by_value(i);
  }
  for (const auto& [name, rule] : spec_.routes) {
    if (rule == RouteRule::attribute && !spec_.route_attributes.contains(name)) {
      const std::size_t i = index_of(name);
      throw LineError(fmt::format("{} '{}' routes by attribute: name the attribute with "
                                  "'route_attribute'",
                                  LineSpec::kind_of(spec_.components[i]), name),
                      i, {});
    }
  }
  for (std::size_t t = 0; t < spec_.transfers.size(); ++t) {
    const LineSpec::Transfer& tr = spec_.transfers[t];
    if (!tr.when.empty() && !spec_.route_attributes.contains(tr.from)) {
      throw LineError(fmt::format("the transfer from '{}' to '{}' has 'when', which only a "
                                  "route by attribute uses",
                                  tr.from, tr.to),
                      {}, t);
    }
    const auto route = spec_.routes.find(tr.from);
    const bool by_weight = route != spec_.routes.end() && route->second == RouteRule::probability;
    const bool by_priority = route != spec_.routes.end() && route->second == RouteRule::priority;
    if (tr.weight != 1.0 && !by_weight) {
      throw LineError(fmt::format("the transfer from '{}' to '{}' has a weight, which only a "
                                  "route by probability uses",
                                  tr.from, tr.to),
                      {}, t);
    }
    if (tr.priority != 0 && !by_priority) {
      throw LineError(fmt::format("the transfer from '{}' to '{}' has a priority, which only a "
                                  "route by priority uses",
                                  tr.from, tr.to),
                      {}, t);
    }
    const auto merge = spec_.merges.find(tr.to);
    if (tr.input_priority != 0 &&
        (merge == spec_.merges.end() || merge->second != MergeRule::priority)) {
      throw LineError(fmt::format("the transfer from '{}' to '{}' has an input_priority, which "
                                  "only a merge by priority uses",
                                  tr.from, tr.to),
                      {}, t);
    }
  }
}

void LineGraph::check_loops() const {
  const auto& comps = spec_.components;
  const std::size_t n = comps.size();
  // A place on a loop that never waits for the next place on it: an unbounded buffer, or a
  // component that sends by first_available or priority and can always send to a sink or an
  // unbounded buffer. A loop without one can fill and then wait on itself for ever.
  auto always_accepts = [&](std::size_t v) {
    return comps[v]->kind().role == Role::sink || comps[v]->unbounded();
  };
  std::vector<bool> relief(n, false);
  for (std::size_t v = 0; v < n; ++v) {
    if (comps[v]->unbounded()) relief[v] = true;
    const auto route = spec_.routes.find(comps[v]->name());
    if (route == spec_.routes.end() ||
        (route->second != RouteRule::first_available && route->second != RouteRule::priority)) {
      continue;
    }
    for (const Out& o : downstreams(v)) {
      if (always_accepts(o.component)) relief[v] = true;
    }
  }
  // Depth-first search for a circuit through places without relief.
  enum Colour : std::uint8_t { white, grey, black };
  std::vector<Colour> colour(n, white);
  std::vector<std::size_t> path;
  std::function<std::optional<std::size_t>(std::size_t)> visit =
      [&](std::size_t v) -> std::optional<std::size_t> {
    colour[v] = grey;
    path.push_back(v);
    for (auto [it, end] = boost::adjacent_vertices(v, graph_); it != end; ++it) {
      const std::size_t w = *it;
      if (relief[w]) continue;
      if (colour[w] == grey) return w;
      if (colour[w] == white) {
        if (auto found = visit(w)) return found;
      }
    }
    colour[v] = black;
    path.pop_back();
    return std::nullopt;
  };
  for (std::size_t v = 0; v < n; ++v) {
    if (colour[v] != white || relief[v]) continue;
    if (const std::optional<std::size_t> start = visit(v)) {
      std::vector<std::string> names;
      const auto from = std::find(path.begin(), path.end(), *start);
      for (auto it = from; it != path.end(); ++it) names.push_back(comps[*it]->name());
      names.push_back(comps[*start]->name());
      throw LineError(fmt::format("the loop {} can deadlock: once every place on it is full, "
                                  "each waits for the next; give a buffer on it capacity = "
                                  "\"unbounded\", or let a component on it send by "
                                  "first_available to a sink",
                                  fmt::join(names, " -> ")),
                      *start, {});
    }
  }
}

std::size_t LineGraph::index_of(const std::string& name) const {
  for (std::size_t i = 0; i < spec_.components.size(); ++i) {
    if (spec_.components[i]->name() == name) return i;
  }
  throw std::out_of_range(fmt::format("no component named '{}'", name));
}

std::size_t LineGraph::transfers_out(std::size_t component) const {
  std::size_t n = 0;
  for (auto [it, end] = boost::out_edges(component, graph_); it != end; ++it) {
    n += boost::get(boost::edge_index, graph_, *it) < spec_.transfers.size() ? 1 : 0;
  }
  return n;
}

std::optional<std::size_t> LineGraph::downstream(std::size_t component) const {
  const std::vector<Out> out = downstreams(component);
  if (out.size() != 1) return std::nullopt;
  return out.front().component;
}

std::vector<LineGraph::Out> LineGraph::downstreams(std::size_t component) const {
  std::vector<Out> out;
  for (auto [it, end] = boost::out_edges(component, graph_); it != end; ++it) {
    const std::size_t t = boost::get(boost::edge_index, graph_, *it);
    if (t < spec_.transfers.size()) out.push_back({boost::target(*it, graph_), t});
  }
  std::sort(out.begin(), out.end(),
            [](const Out& a, const Out& b) { return a.transfer < b.transfer; });
  return out;
}

std::vector<std::size_t> LineGraph::upstream(std::size_t component) const {
  std::vector<std::size_t> out;
  for (auto [it, end] = boost::in_edges(component, graph_); it != end; ++it) {
    out.push_back(boost::source(*it, graph_));
  }
  return out;
}

}  // namespace cropline::models
