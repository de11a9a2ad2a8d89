#include "scheduling/ScheduleBuilder.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "engine/Time.hpp"
#include "models/equipment/Conveyor.hpp"
#include "models/equipment/Sink.hpp"
#include "models/line/LineGraph.hpp"
#include "models/presets/Presets.hpp"
#include "scheduling/SchedulingError.hpp"
#include "scheduling/WholeLine.hpp"

namespace cropline::scheduling {
namespace {

using models::LineSpec;
using models::Presets;

EventGraph::Operation op(std::string name, std::string resource, double duration,
                         bool traced = true, std::string detail = {}) {
  return {std::move(name), std::move(resource), duration, traced, std::move(detail)};
}

// The hand-overs of a cycle's items to what follows the cell, in a fixed order: instant for a
// sink; on a belt, the next item can follow only a headway later.
class Delivery {
 public:
  Delivery(EventGraph& g, const std::optional<ScheduleBuilder::Belt>& belt) : g_(g), belt_(belt) {}

  // One item handed over by `who`; returns the operation after which `who` may go on.
  std::size_t hand_over(const std::string& who, const std::string& detail) {
    const std::size_t h = g_.add(op("hand over", who, 0.0, false, detail));
    if (!handovers_.empty()) g_.arc(handovers_.back(), h);  // in turn, in order
    if (belt_) {
      const std::size_t w = g_.add(
          op("headway", belt_->name, ScheduleBuilder::tick(belt_->headway_s), false, detail));
      g_.arc(h, w);
      if (!headways_.empty()) g_.arc(headways_.back(), h);
      headways_.push_back(w);
    }
    handovers_.push_back(h);
    return h;
  }
  // Closes the cycle: the first hand-over of the next cycle follows the last of this one.
  void close() {
    g_.arc(handovers_.back(), handovers_.front(), 1);
    if (belt_) g_.arc(headways_.back(), handovers_.front(), 1);
  }

 private:
  EventGraph& g_;
  const std::optional<ScheduleBuilder::Belt>& belt_;
  std::vector<std::size_t> handovers_, headways_;
};

// The belt between a cell and its sink, if there is one (cell_alone).
std::optional<ScheduleBuilder::Belt> belt_after(const LineSpec& line,
                                                const std::vector<std::size_t>& chain) {
  if (chain.size() != 4) return std::nullopt;
  const auto& c = line.components[chain[2]];
  const auto* belt = LineSpec::get<models::Conveyor>(c);
  return ScheduleBuilder::Belt{LineSpec::name_of(c), belt->pitch.m() / belt->speed.m_per_s(),
                               models::Conveyor::capacity_of(*belt),
                               belt->length.m() / belt->speed.m_per_s()};
}

// The crop cell of a chain that is a saturated source, the cell and a sink, over one belt or
// not: scheduled as the cell alone, the source always ready and the sink never full.
std::optional<std::size_t> cell_alone(const LineSpec& line, const std::vector<std::size_t>& chain) {
  if (chain.size() != 3 && chain.size() != 4) return std::nullopt;
  const auto& source = line.components[chain.front()];
  const auto& cell = line.components[chain[1]];
  if (source->kind().role != models::Role::source || !source->endless()) return std::nullopt;
  if (!LineSpec::get<models::Workcell>(cell) && !Presets::find(cell->kind().name)) {
    return std::nullopt;
  }
  if (!LineSpec::get<models::Sink>(line.components[chain.back()])) return std::nullopt;
  if (chain.size() == 4) {
    const auto* belt = LineSpec::get<models::Conveyor>(line.components[chain[2]]);
    if (!belt || belt->kind == models::Conveyor::Kind::indexing) return std::nullopt;
  }
  return chain[1];
}

}  // namespace

bool ScheduleBuilder::would_fill(const CellSchedule& schedule, const Belt& belt) {
  const auto& ops = schedule.graph().operations();
  std::vector<double> entries;
  for (const auto& cycle : schedule.firing()) {
    for (std::size_t v = 0; v < ops.size(); ++v) {
      if (ops[v].name == "headway" && ops[v].resource == belt.name) {
        entries.push_back(cycle[v].to_seconds());
      }
    }
  }
  std::sort(entries.begin(), entries.end());
  // An item that entered at t is still aboard until t + transit (counted inclusively, as a
  // tie is decided by the order of events).
  std::size_t first = 0;
  for (std::size_t last = 0; last < entries.size(); ++last) {
    while (entries[first] + belt.transit_s + 1e-9 < entries[last]) ++first;
    if (last - first + 1 > belt.capacity) return true;
  }
  return false;
}

EventGraph ScheduleBuilder::workcell(const models::WorkcellSpec& spec,
                                     const std::optional<Belt>& belt, Ports* ports) {
  const models::WorkcellPlan plan(spec);
  EventGraph g;
  Delivery delivery(g, belt);
  const auto& instances = plan.instances();
  // Each run's vertex, and the vertex after which its resource goes on: its hand-over where
  // it delivers (the simulator's resource waits for the put).
  std::vector<std::size_t> vertex(instances.size()), exit(instances.size());
  // The vertex the instance's own waits lead to: its first take, where it takes items in a line.
  std::vector<std::size_t> entry(instances.size());
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const auto& o = spec.operations[instances[i].operation];
    const auto d = instances[i].shift ? o.shift.canonical() : o.duration.canonical();
    if (d.min() != d.max()) {
      throw SchedulingError(fmt::format(
          "workcell '{}': operation '{}' has a random duration ({}): the scheduler needs fixed "
          "durations; simulate the cell, or give the operation a constant",
          spec.name, o.name, d.describe()));
    }
    std::vector<std::string> where;
    if (o.repeat > 1) where.push_back(fmt::format("slot {}", instances[i].repetition + 1));
    if (plan.cycles() > 1) where.push_back(fmt::format("cycle {}", instances[i].cycle + 1));
    const std::string detail = fmt::format("{}", fmt::join(where, ", "));
    // Named as the simulator traces the resource.
    const std::string who = spec.name + "/" + spec.resources[o.resource];
    vertex[i] = g.add(op(instances[i].shift ? o.name + " shift" : o.name, who,
                         ScheduleBuilder::tick(d.mean()), true, detail));
    exit[i] = vertex[i];
    entry[i] = vertex[i];
    if (ports && o.takes && !instances[i].shift) {
      // The resource takes its items one by one, then starts the operation.
      std::optional<std::size_t> last;
      for (std::uint32_t k = 0; k < o.items; ++k) {
        const std::size_t t = g.add(op("take", who, 0.0, false, detail));
        if (last)
          g.arc(*last, t);
        else
          entry[i] = t;
        ports->takes.push_back(t);
        last = t;
      }
      g.arc(*last, vertex[i]);
    }
    if (o.delivers && !instances[i].shift) {
      // One hand-over an item, in turn.
      for (std::uint32_t k = 0; k < o.items; ++k) {
        const std::size_t h = delivery.hand_over(who, detail);
        g.arc(exit[i], h);
        exit[i] = h;
        if (ports) ports->gives.push_back(h);
      }
    }
  }
  for (const auto& a : plan.arcs()) {
    if (a.lag == engine::Time::zero()) {
      g.arc(exit[a.from], entry[a.to], a.tokens);
      continue;
    }
    // A lag is a timed vertex of its own between the two, untraced, its tokens after it so
    // that a wait on an earlier cycle is free from the start, as in the simulation.
    const std::size_t lag = g.add(op("lag", spec.name + "/" + a.lag_by, a.lag.to_seconds(), false,
                                     fmt::format("after {}", plan.describe(spec, a.from))));
    g.arc(exit[a.from], lag);
    g.arc(lag, entry[a.to], a.tokens);
  }
  delivery.close();
  return g;
}

std::vector<CellSchedule> ScheduleBuilder::build(const LineSpec& line) {
  const models::LineGraph graph(line);
  for (std::size_t i = 0; i < line.components.size(); ++i) {
    const auto& c = line.components[i];
    if (line.calendar_of(LineSpec::name_of(c))) {
      throw SchedulingError(fmt::format(
          "{} '{}' follows a calendar or a maintenance plan: its work stops when a window "
          "closes, so the line has no fixed cycle; schedule it without them",
          LineSpec::kind_of(c), LineSpec::name_of(c)));
    }
    if (const std::size_t n = graph.downstreams(i).size(); n > 1) {
      throw SchedulingError(fmt::format(
          "{} '{}' splits its items between {} places: the scheduler needs each item's path "
          "fixed, so a line with a split has no fixed cycle",
          LineSpec::kind_of(c), LineSpec::name_of(c), n));
    }
    if (const std::size_t n = graph.upstream(i).size(); n > 1) {
      throw SchedulingError(fmt::format(
          "{} '{}' is fed by {} components: the order in which they would take turns is not "
          "fixed, so a line with a merge has no fixed cycle{}",
          LineSpec::kind_of(c), LineSpec::name_of(c), n,
          LineSpec::get<models::Conveyor>(c)
              ? " (give one workcell several arms instead, which hand over in turn)"
              : ""));
    }
  }
  std::vector<CellSchedule> out;
  // Without splits and merges, each part of the line is a chain from its source to its sink.
  for (const std::size_t first : graph.topological_order()) {
    if (line.components[first]->kind().role != models::Role::source) continue;
    std::vector<std::size_t> chain{first};
    while (const auto next = graph.downstream(chain.back())) chain.push_back(*next);
    if (const auto cell = cell_alone(line, chain)) {
      const auto& c = line.components[*cell];
      const std::optional<Belt> belt = belt_after(line, chain);
      const Presets::Preset* preset = Presets::find(c->kind().name);
      const auto* written = LineSpec::get<models::Workcell>(c);
      const models::WorkcellSpec spec = written ? *written : preset->describe(*c);
      CellSchedule alone(LineSpec::name_of(c), std::string(c->kind().name),
                         preset ? preset->item : "item", workcell(spec, belt),
                         models::WorkcellPlan(spec).items());
      // A belt that would fill holds the cell back: then only the whole line's graph, which
      // counts the belt's places, has its cycle.
      if (!belt || !would_fill(alone, *belt)) {
        out.push_back(std::move(alone));
        continue;
      }
    }
    out.push_back(WholeLine::build(line, chain));
  }
  if (out.empty()) throw SchedulingError("the line has no source: nothing in it repeats a cycle");
  return out;
}

}  // namespace cropline::scheduling
