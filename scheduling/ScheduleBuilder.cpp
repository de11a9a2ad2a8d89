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

namespace cropline::scheduling {
namespace {

using models::LineSpec;

EventGraph::Operation op(std::string name, std::string resource, double duration,
                         bool traced = true, std::string detail = {}) {
  return {std::move(name), std::move(resource), duration, traced, std::move(detail)};
}

// A duration as the simulator waits it: rounded to whole nanoseconds.
double tick(double seconds) {
  return engine::Time::seconds(seconds).to_seconds();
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
      const std::size_t w =
          g_.add(op("headway", belt_->name, tick(belt_->headway_s), false, detail));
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

std::optional<ScheduleBuilder::Belt> belt_after(const LineSpec& line,
                                                const models::LineGraph& graph, std::size_t cell) {
  const std::string& name = LineSpec::name_of(line.components[cell]);
  const std::size_t next = *graph.downstream(cell);
  const auto& c = line.components[next];
  const std::string& next_name = LineSpec::name_of(c);
  if (LineSpec::get<models::Sink>(c)) return std::nullopt;
  const auto* belt = LineSpec::get<models::Conveyor>(c);
  if (!belt || belt->kind == models::Conveyor::Kind::indexing) {
    throw SchedulingError(fmt::format(
        "cell '{}' delivers to {} '{}': the scheduler models a cell delivering to a sink, "
        "directly or over one belt conveyor",
        name, belt ? "indexing conveyor" : LineSpec::kind_of(c), next_name));
  }
  if (graph.upstream(next).size() != 1) {
    throw SchedulingError(fmt::format(
        "belt '{}' is fed by {} components: the order in which they would take turns on it is "
        "not fixed, so the line has no fixed cycle (give one kale_harvester several arms "
        "instead, which hand over in turn)",
        next_name, graph.upstream(next).size()));
  }
  const std::size_t after = *graph.downstream(next);
  if (!LineSpec::get<models::Sink>(line.components[after])) {
    throw SchedulingError(fmt::format(
        "belt '{}' delivers to {} '{}': the scheduler needs it to end at a sink", next_name,
        LineSpec::kind_of(line.components[after]), LineSpec::name_of(line.components[after])));
  }
  return ScheduleBuilder::Belt{next_name, belt->pitch.m() / belt->speed.m_per_s(),
                               models::Conveyor::capacity_of(*belt),
                               belt->length.m() / belt->speed.m_per_s()};
}

}  // namespace

void ScheduleBuilder::check_belt(const CellSchedule& schedule, const Belt& belt) {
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
    if (last - first + 1 > belt.capacity) {
      throw SchedulingError(fmt::format(
          "belt '{}' would hold {} items at {:.3f} s but has room for {}: the scheduler does not "
          "model a full belt; make it longer or faster",
          belt.name, last - first + 1, entries[last], belt.capacity));
    }
  }
}

EventGraph ScheduleBuilder::workcell(const models::WorkcellSpec& spec,
                                     const std::optional<Belt>& belt) {
  const models::WorkcellPlan plan(spec);
  EventGraph g;
  Delivery delivery(g, belt);
  const auto& instances = plan.instances();
  // Each run's vertex, and the vertex after which its resource goes on: its hand-over where
  // it delivers (the simulator's resource waits for the put).
  std::vector<std::size_t> vertex(instances.size()), exit(instances.size());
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
    vertex[i] = g.add(
        op(instances[i].shift ? o.name + " shift" : o.name, who, tick(d.mean()), true, detail));
    exit[i] = vertex[i];
    if (o.delivers && !instances[i].shift) {
      // One hand-over an item, in turn.
      for (std::uint32_t k = 0; k < o.items; ++k) {
        const std::size_t h = delivery.hand_over(who, detail);
        g.arc(exit[i], h);
        exit[i] = h;
      }
    }
  }
  for (const auto& a : plan.arcs()) {
    if (a.lag == engine::Time::zero()) {
      g.arc(exit[a.from], vertex[a.to], a.tokens);
      continue;
    }
    // A lag is a timed vertex of its own between the two, untraced, its tokens after it so
    // that a wait on an earlier cycle is free from the start, as in the simulation.
    const std::size_t lag = g.add(op("lag", spec.name + "/" + a.lag_by, a.lag.to_seconds(), false,
                                     fmt::format("after {}", plan.describe(spec, a.from))));
    g.arc(exit[a.from], lag);
    g.arc(lag, vertex[a.to], a.tokens);
  }
  delivery.close();
  return g;
}

std::vector<CellSchedule> ScheduleBuilder::build(const LineSpec& line) {
  const models::LineGraph graph(line);
  for (std::size_t i = 0; i < line.components.size(); ++i) {
    if (const std::size_t n = graph.downstreams(i).size(); n > 1) {
      const auto& c = line.components[i];
      throw SchedulingError(fmt::format(
          "{} '{}' splits its items between {} places: the scheduler needs each item's path "
          "fixed, so a line with a split has no fixed cycle",
          LineSpec::kind_of(c), LineSpec::name_of(c), n));
    }
  }
  std::vector<CellSchedule> out;
  for (std::size_t i = 0; i < line.components.size(); ++i) {
    const auto& c = line.components[i];
    // A workcell as written, or a preset's description of its machine.
    const auto* written = LineSpec::get<models::Workcell>(c);
    const models::Presets::Preset* preset = models::Presets::find(c->kind().name);
    if (!written && !preset) {
      if (c->kind().role == models::Role::machine || c->kind().role == models::Role::buffer) {
        throw SchedulingError(fmt::format(
            "{} '{}' is not a crop cell: the scheduler computes the cycles of kale_harvester, "
            "broccoli_picker, seedling_transplanter and workcell cells",
            LineSpec::kind_of(c), LineSpec::name_of(c)));
      }
      continue;
    }
    const std::string& name = LineSpec::name_of(c);
    for (const std::size_t u : graph.upstream(i)) {
      const auto& up = line.components[u];
      if (up->kind().role != models::Role::source || !up->endless()) {
        throw SchedulingError(fmt::format(
            "cell '{}' is fed by {} '{}': the scheduler needs a saturated source without a limit "
            "in front of each cell, so that a plant is always there",
            name, LineSpec::kind_of(up), LineSpec::name_of(up)));
      }
    }
    const std::optional<Belt> belt = belt_after(line, graph, i);
    const models::WorkcellSpec spec = written ? *written : preset->describe(*c);
    out.emplace_back(name, std::string(c->kind().name), preset ? preset->item : "item",
                     workcell(spec, belt), models::WorkcellPlan(spec).items());
    if (belt) check_belt(out.back(), *belt);
  }
  if (out.empty()) {
    throw SchedulingError("the line has no crop cell: nothing in it repeats a fixed cycle");
  }
  return out;
}

}  // namespace cropline::scheduling
