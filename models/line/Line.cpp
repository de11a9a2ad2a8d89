#include "models/line/Line.hpp"

#include <algorithm>
#include <numeric>

#include <fmt/format.h>

#include "models/equipment/MachineState.hpp"
#include "models/line/Components.hpp"
#include "models/line/LineContext.hpp"

namespace cropline::models {

Line::Line(engine::Simulation& sim, const LineSpec& spec, RunOptions options)
    : sim_(sim), graph_(spec), options_(options), parameters_(sim, options) {
  const std::size_t n = spec.components.size();
  for (const LineSpec::Crew& crew : spec.crews) {
    // A crew on a calendar serves by priority, so that its calendar takes people off first.
    const auto discipline = crew.calendar.empty() ? engine::Resource::Discipline::fifo
                                                  : engine::Resource::Discipline::priority;
    auto& r = crews_[crew.name] =
        std::make_unique<engine::Resource>(sim, crew.name, crew.size, discipline);
    if (!crew.calendar.empty()) {
      crew_calendars_[crew.name] =
          std::make_unique<CrewCalendar>(sim, *r, spec.calendars.at(crew.calendar));
    }
    auto& in_use = crew_in_use_.emplace(crew.name, engine::TimeWeighted(sim.now())).first->second;
    r->observe(&in_use);
  }
  for (const ComponentSpecPtr& c : spec.components) {
    const auto* st = LineSpec::get<Station>(c);
    const auto* so = LineSpec::get<Source>(c);
    if ((st && (st->pack != 0 || st->unpack)) || (so && so->units != 1)) flow_.batches = true;
  }
  LineContext context{
      sim,   flow_,        options_, parameters_, spec.shifts, crews_, &graph_.attributes(),
      &spec, &step_tables_};
  for (const ItemAttributes::Attribute& a : graph_.attributes().all()) {
    flow_.classes.emplace_back(a.values.size());
  }
  for (const ComponentSpecPtr& c : spec.components) {
    components_.push_back(c->kind().build(*c, context));
  }
  // Where the items for each component go: its own store (a buffer, a sink, a conveyor's
  // loading end), the buffer that alone feeds it, or a hand-over position, of capacity 0,
  // that every upstream machine puts into.
  std::vector<engine::Store<Item>*> input(n, nullptr);
  for (std::size_t i = 0; i < n; ++i) {
    if (spec.components[i]->kind().role == Role::source) continue;
    const std::vector<std::size_t> up = graph_.upstream(i);
    const bool from_buffer = up.size() == 1 && spec.components[up[0]]->kind().role == Role::buffer;
    LineComponent& c = *components_[i];
    if (from_buffer) {
      // A machine or a conveyor fed by a buffer alone takes its items from the buffer itself.
      input[i] = components_[up[0]]->own_input();
      c.take_from(*input[i]);
    } else if (engine::Store<Item>* own = c.own_input()) {
      input[i] = own;
    } else {
      handovers_.push_back(
          std::make_unique<engine::Store<Item>>(sim, spec.components[i]->name() + "/in", 0));
      input[i] = handovers_.back().get();
      c.take_from(*input[i]);
    }
  }
  // A merge's rule, and each sender's rank in it: its transfer's input_priority, or its place
  // among the transfers into the merge (failed items' edges after them), for alternating.
  const std::size_t edges = spec.transfers.size() + spec.failed_to.size();
  std::vector<int> rank(edges, 0);
  std::vector<int> inputs(n, 0);
  for (std::size_t e = 0; e < edges; ++e) {
    const std::string& to =
        e < spec.transfers.size()
            ? spec.transfers[e].to
            : std::next(spec.failed_to.begin(), std::ptrdiff_t(e - spec.transfers.size()))->second;
    const std::size_t j = graph_.index_of(to);
    const auto merge = spec.merges.find(to);
    if (merge != spec.merges.end() && merge->second == MergeRule::priority) {
      rank[e] = e < spec.transfers.size() ? spec.transfers[e].input_priority : 0;
    } else {
      rank[e] = inputs[j];
    }
    ++inputs[j];
  }
  for (const auto& [name, rule] : spec.merges) {
    const std::size_t j = graph_.index_of(name);
    using Merge = engine::Store<Item>::Merge;
    input[j]->set_merge(rule == MergeRule::priority      ? Merge::priority
                        : rule == MergeRule::alternating ? Merge::alternating
                                                         : Merge::first_come,
                        inputs[j]);
  }
  // What each component sends to: one place, or several by its route rule. A buffer sends
  // nothing: the machines it feeds take from it.
  for (std::size_t i = 0; i < n; ++i) {
    if (spec.components[i]->kind().role == Role::buffer) continue;
    const std::vector<LineGraph::Out> next = graph_.downstreams(i);
    if (next.empty()) continue;
    if (next.size() == 1) {
      outlets_.push_back(
          std::make_unique<Outlet>(*input[next.front().component], rank[next.front().transfer]));
    } else {
      std::vector<Outlet::Destination> to;
      for (const LineGraph::Out& o : next) {
        const LineSpec::Transfer& t = spec.transfers[o.transfer];
        to.push_back({input[o.component], t.weight, t.priority, rank[o.transfer]});
      }
      const std::string& name = spec.components[i]->name();
      outlets_.push_back(std::make_unique<Outlet>(spec.routes.at(name), std::move(to),
                                                  sim.random_stream("route/" + name)));
      if (spec.routes.at(name) == RouteRule::attribute) {
        outlets_.back()->route_by(*graph_.attributes().index_of(spec.route_attributes.at(name)),
                                  graph_.destinations_by_value(i));
      }
    }
    components_[i]->send_to(*outlets_.back());
  }
  std::size_t failure_edge = spec.transfers.size();
  for (const auto& [from, to] : spec.failed_to) {
    outlets_.push_back(std::make_unique<Outlet>(*input[graph_.index_of(to)], rank[failure_edge++]));
    components_[graph_.index_of(from)]->send_failures_to(outlets_.back().get(),
                                                         flow_.failed_to[to]);
  }
  for (const std::string& from : spec.failed_in_place) {
    components_[graph_.index_of(from)]->send_failures_to(nullptr, flow_.failed_to["in_place"]);
  }
  routes_failures_ = !spec.failed_to.empty() || !spec.failed_in_place.empty();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return components_[a]->start_order().value_or(99) < components_[b]->start_order().value_or(99);
  });
  for (const std::size_t i : order) {
    if (components_[i]->start_order()) components_[i]->start();
  }
  for (auto& [name, calendar] : crew_calendars_) calendar->start();
}

Line::~Line() = default;

LineResult Line::run(const RunControl& control) {
  if (control.horizon.has_value() == control.items.has_value()) {
    throw std::invalid_argument("a run needs either a horizon or a number of items");
  }
  if (control.intervals > 0 && !control.horizon) {
    throw std::invalid_argument("a run measured in intervals needs a horizon");
  }
  const engine::Time warmup_end = sim_.now() + control.warmup;
  std::optional<IntervalMeter> meter;
  if (control.intervals > 0) {
    meter.emplace(flow_.wip, flow_.completed, sim_.now(), warmup_end + *control.horizon,
                  control.intervals);
    flow_.meter = &*meter;
  }
  // The meter lives in this call: the flow statistics forget it however the run ends.
  struct Forget {
    FlowStats& flow;
    ~Forget() { flow.meter = nullptr; }
  } forget{flow_};
  bool warm = control.warmup == engine::Time::zero();
  auto reset = [this, &warm] {
    const engine::Time now = sim_.now();
    flow_.reset(now);
    for (auto& c : components_) c->reset(now);
    for (auto& [name, in_use] : crew_in_use_) in_use.reset(now);
    for (auto& [name, calendar] : crew_calendars_) calendar->reset(now);
    warm = true;
  };
  if (!warm) sim_.schedule(warmup_end, reset, engine::priority::late);

  if (control.horizon) {
    sim_.run_until(warmup_end + *control.horizon);
  } else {
    // The item that completes the count stops the run once its event is done.
    bool done = false;
    for (auto& c : components_) {
      c->on_item([&] {
        if (!done && warm && flow_.completed.value() >= *control.items) {
          done = true;
          sim_.stop();
        }
      });
    }
    sim_.run();
    for (auto& c : components_) c->on_item({});
    if (!done) {
      throw std::runtime_error(fmt::format("the line stopped after {} of {} items",
                                           flow_.completed.value(), *control.items));
    }
  }

  const engine::Time now = sim_.now();
  LineResult r;
  r.window_s = (now - warmup_end).to_seconds();
  r.completed = flow_.completed.value();
  r.scrapped = flow_.scrapped.value();
  r.throughput_per_h = r.window_s > 0 ? 3600.0 * static_cast<double>(r.completed) / r.window_s : 0;
  if (flow_.batches) {
    r.units_per_h =
        r.window_s > 0 ? 3600.0 * double(flow_.units_completed.value()) / r.window_s : 0;
  }
  r.wip = flow_.wip.mean(now);
  r.time_in_system_s = flow_.time_in_system.mean();
  r.events = sim_.events_processed();
  r.parameter_groups = parameters_.used().bits();
  if (meter) {
    r.intervals = meter->finish(now);
    r.interval_s = (now - warmup_end + control.warmup).to_seconds() / control.intervals;
  }
  for (auto& c : components_) {
    if (auto shares = c->state_shares(now)) r.machines.push_back({c->name(), std::move(*shares)});
    for (auto& part : c->part_states(now)) r.machines.push_back(std::move(part));
    if (auto held = c->content(now)) r.buffers[c->name()] = *held;
    if (auto n = c->count()) r.counts[c->name()] = *n;
  }
  // A crew's row in the state table: the share of its people at work (busy) and not (idle).
  for (const auto& [name, crew] : crews_) {
    // People the crew's calendar holds off work are not at work: off-shift time is idle.
    const auto calendar = crew_calendars_.find(name);
    const double off = calendar == crew_calendars_.end() ? 0.0 : calendar->second->mean_off(now);
    const double used = (crew_in_use_.at(name).mean(now) - off) / double(crew->capacity());
    std::vector<double> shares(kMachineStateNames.size(), 0.0);
    shares[MachineState::busy] = used;
    shares[MachineState::idle] = 1.0 - used;
    r.machines.push_back({name, std::move(shares)});
    r.crews[name] = used;
  }
  r.attempts = flow_.attempts.value();
  if (flow_.attempt_times.defined() && flow_.attempt_times.slope() > 0) {
    r.time_per_attempt_s = flow_.attempt_times.slope();
    // At least the fit's own rounding, so that evenly spaced attempts keep an interval.
    r.time_per_attempt_se_s =
        std::max(flow_.attempt_times.slope_se(), 1e-12 * r.time_per_attempt_s);
  }
  r.good = flow_.good.value();
  if (routes_failures_) {
    r.reworked = flow_.reworked.value();
    for (const auto& [to, sent] : flow_.failed_to) r.failed_to[to] = sent.value();
  }
  const auto& attributes = graph_.attributes().all();
  for (std::size_t a = 0; a < attributes.size(); ++a) {
    for (std::size_t v = 0; v < attributes[a].values.size(); ++v) {
      r.classes[attributes[a].name + "." + attributes[a].values[v]] = flow_.classes[a][v].value();
    }
  }
  for (const auto& [kind, count] : flow_.failures) r.failures[kind] = count.value();
  for (const auto& [name, tally] : flow_.quality) r.quality[name] = tally.mean();
  return r;
}

}  // namespace cropline::models
