#include "scheduling/WholeLine.hpp"

#include <algorithm>
#include <numeric>
#include <optional>
#include <string>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "engine/Time.hpp"
#include "models/cells/Workcell.hpp"
#include "models/cells/WorkcellPlan.hpp"
#include "models/equipment/Buffer.hpp"
#include "models/equipment/Conveyor.hpp"
#include "models/equipment/Sink.hpp"
#include "models/equipment/Source.hpp"
#include "models/equipment/Station.hpp"
#include "models/presets/Presets.hpp"
#include "scheduling/ScheduleBuilder.hpp"
#include "scheduling/SchedulingError.hpp"

namespace cropline::scheduling {
namespace {

using models::LineSpec;
using Family = std::vector<std::size_t>;  // one vertex per item of the line's period

// Run i of a sequence repeating every n runs: its index within the period, and how many
// periods back it lies (the arc's tokens).
std::pair<std::size_t, int> wrap(std::ptrdiff_t i, std::ptrdiff_t n) {
  const std::ptrdiff_t periods = i >= 0 ? 0 : (-i + n - 1) / n;
  return {static_cast<std::size_t>(i + periods * n), static_cast<int>(periods)};
}

// The constant a fixed duration has; refuses a random one, naming where it is.
double fixed(const engine::TimeDistribution& d, const std::string& what) {
  const engine::Distribution c = d.canonical();
  if (c.min() != c.max()) {
    throw SchedulingError(fmt::format(
        "{} has a random duration ({}): the scheduler needs fixed durations; simulate the "
        "line, or give it a constant",
        what, c.describe()));
  }
  return ScheduleBuilder::tick(c.mean());
}

class Builder {
 public:
  explicit Builder(std::size_t items) : items_(items) {}

  EventGraph& graph() { return g_; }
  std::size_t items() const { return items_; }

  // One vertex per item of the period, "item k" in its detail.
  Family family(const std::string& name, const std::string& resource, double duration,
                bool traced = false) {
    Family f(items_);
    for (std::size_t n = 0; n < items_; ++n) f[n] = add(name, resource, duration, traced, n);
    return f;
  }
  std::size_t add(const std::string& name, const std::string& resource, double duration,
                  bool traced, std::size_t item) {
    check_size();
    return g_.add({name, resource, duration, traced, fmt::format("item {}", item + 1)});
  }
  // `to` of item n waits for the end of `from` of item n - back (of an earlier period when
  // that is below 0: one token per period).
  void link(const Family& from, std::size_t back, const Family& to) {
    for (std::size_t n = 0; n < items_; ++n) arc(from, n, back, to[n]);
  }
  void arc(const Family& from, std::size_t n, std::size_t back, std::size_t to) {
    const auto [at, periods] =
        wrap(static_cast<std::ptrdiff_t>(n) - static_cast<std::ptrdiff_t>(back),
             static_cast<std::ptrdiff_t>(items_));
    g_.arc(from[at], to, periods);
  }
  void check_size() const {
    if (g_.operations().size() >= WholeLine::kMaxVertices) {
      throw SchedulingError(fmt::format(
          "the line's event graph would have more than {} operations ({} items in its period): "
          "the scheduler analyses smaller lines; simulate it",
          WholeLine::kMaxVertices, items_));
    }
  }

 private:
  std::size_t items_;
  EventGraph g_;
};

// What to check on the earliest firing once it is known: runs of a family that must keep
// their order, and a non-accumulating belt's items that must leave as they reach its end.
struct Checks {
  struct InTurn {
    std::string what;
    Family vertices;
  };
  struct NeverStops {
    std::string belt;
    Family arrive, leave;  // an item reaches the end as `arrive` ends; leaves at `leave`
  };
  std::vector<InTurn> in_turn;
  std::vector<NeverStops> never_stops;
};

// The whole period's items of a workcell: its plan unrolled `items / per_cycle` times, its
// takes the hand-overs `in` and its deliveries the hand-overs it makes, returned.
Family add_workcell(Builder& b, const models::WorkcellSpec& spec, const Family& in,
                    Checks& checks) {
  ScheduleBuilder::Ports ports;
  const EventGraph cell = ScheduleBuilder::workcell(spec, std::nullopt, &ports);
  const std::size_t per = ports.gives.size();
  if (per == 0 || ports.takes.size() != per) {
    throw SchedulingError(fmt::format(
        "workcell '{}' takes {} and delivers {} items a plan cycle: a cell inside a line must "
        "take every item it delivers",
        spec.name, ports.takes.size(), ports.gives.size()));
  }
  const std::size_t copies = b.items() / per;
  const auto& ops = cell.operations();
  // Which port, if any, each of the cell's vertices is.
  std::vector<std::optional<std::size_t>> take_slot(ops.size()), give_slot(ops.size());
  for (std::size_t s = 0; s < per; ++s) {
    take_slot[ports.takes[s]] = s;
    give_slot[ports.gives[s]] = s;
  }
  std::vector<Family> copy(copies, Family(ops.size()));
  Family gives(b.items());
  for (std::size_t c = 0; c < copies; ++c) {
    for (std::size_t v = 0; v < ops.size(); ++v) {
      if (take_slot[v]) {
        copy[c][v] = in[c * per + *take_slot[v]];
        continue;
      }
      EventGraph::Operation o = ops[v];
      if (copies > 1) {
        o.detail = o.detail.empty() ? fmt::format("pass {}", c + 1)
                                    : fmt::format("{}, pass {}", o.detail, c + 1);
      }
      b.check_size();
      copy[c][v] = b.graph().add(std::move(o));
      if (give_slot[v]) gives[c * per + *give_slot[v]] = copy[c][v];
    }
  }
  // Each arc in every copy; one reaching back beyond the first copy reaches the period before.
  for (const EventGraph::Arc& a : cell.arcs()) {
    for (std::size_t c = 0; c < copies; ++c) {
      const auto [from, periods] =
          wrap(static_cast<std::ptrdiff_t>(c) - a.tokens, static_cast<std::ptrdiff_t>(copies));
      b.graph().arc(copy[from][a.from], copy[c][a.to], periods);
    }
  }
  checks.in_turn.push_back({fmt::format("workcell '{}' takes", spec.name), in});
  checks.in_turn.push_back({fmt::format("workcell '{}' hands on", spec.name), gives});
  return gives;
}

// The items of one period: the cells' items per plan cycle and the stations' servers, each
// a whole number of times.
std::size_t period_of(const LineSpec& line, const std::vector<std::size_t>& chain) {
  std::size_t items = 1;
  for (const std::size_t i : chain) {
    const auto& c = line.components[i];
    std::size_t per = 1;
    if (const auto* st = LineSpec::get<models::Station>(c)) per = st->servers;
    if (const auto spec = models::Presets::workcell_of(c))
      per = models::WorkcellPlan(*spec).items();
    if (per == 0) continue;
    items = std::lcm(items, per);
    if (items > WholeLine::kMaxItems) {
      throw SchedulingError(fmt::format(
          "the line repeats only after {} items (the least common multiple of its cells' items "
          "per cycle and its stations' servers, {} '{}' among them): the scheduler analyses "
          "periods of at most {} items",
          items, LineSpec::kind_of(c), LineSpec::name_of(c), WholeLine::kMaxItems));
    }
  }
  return items;
}

void check_firing(const CellSchedule& s, const Checks& checks) {
  const auto& firing = s.firing();
  for (const Checks::InTurn& t : checks.in_turn) {
    std::optional<engine::Time> last;
    for (std::size_t k = 0; k < firing.size(); ++k) {
      for (std::size_t n = 0; n < t.vertices.size(); ++n) {
        const engine::Time at = firing[k][t.vertices[n]];
        if (last && at < *last) {
          throw SchedulingError(fmt::format(
              "{} items out of turn (item {} at {:.3f} s, before the one ahead of it): the order "
              "of its items depends on the line's timing, so the line has no fixed cycle",
              t.what, k * t.vertices.size() + n + 1, at.to_seconds()));
        }
        last = at;
      }
    }
  }
  const auto& ops = s.graph().operations();
  for (const Checks::NeverStops& ns : checks.never_stops) {
    for (std::size_t k = 0; k < firing.size(); ++k) {
      for (std::size_t n = 0; n < ns.arrive.size(); ++n) {
        const engine::Time at =
            firing[k][ns.arrive[n]] + engine::Time::seconds(ops[ns.arrive[n]].duration);
        const engine::Time left = firing[k][ns.leave[n]];
        if (left > at) {
          throw SchedulingError(fmt::format(
              "non-accumulating belt '{}' would stop at {:.3f} s, its item {} waiting {:.3f} s at "
              "the end: the scheduler models a non-accumulating belt only while it never stops; "
              "make it accumulating, or what follows it faster",
              ns.belt, at.to_seconds(), k * ns.arrive.size() + n + 1, (left - at).to_seconds()));
        }
      }
    }
  }
}

}  // namespace

CellSchedule WholeLine::build(const LineSpec& line, const std::vector<std::size_t>& chain) {
  if (line.shifts && line.shifts->working_share() < 1.0) {
    for (const std::size_t i : chain) {
      if (LineSpec::get<models::Station>(line.components[i])) {
        throw SchedulingError(fmt::format(
            "station '{}' works the line's shifts: its work stops at every shift's end, so the "
            "line has no fixed cycle; schedule it without [shifts]",
            LineSpec::name_of(line.components[i])));
      }
    }
  }
  const std::size_t items = period_of(line, chain);
  Builder b(items);
  Checks checks;
  std::optional<Family> in;  // the hand-overs into the component at hand
  std::vector<std::string> names;
  for (const std::size_t i : chain) {
    const auto& c = line.components[i];
    const std::string& name = LineSpec::name_of(c);
    names.push_back(name);
    if (const auto* src = LineSpec::get<models::Source>(c)) {
      if (src->mode == models::Source::Mode::schedule || src->limit) {
        throw SchedulingError(fmt::format(
            "source '{}' {}: the line stops when it runs out, so it has no fixed cycle; give it "
            "an interarrival or make it saturated",
            name, src->limit ? "has a limit" : "follows a schedule of arrivals"));
      }
      const double a =
          src->interarrival ? fixed(*src->interarrival, fmt::format("source '{}'", name)) : 0.0;
      // Its next item comes an interarrival after the last was taken.
      Family out = b.family("hand over", name, 0.0);
      const Family wait = b.family("interarrival", name, a);
      b.link(out, 1, wait);
      b.link(wait, 0, out);
      in = out;
      continue;
    }
    if (LineSpec::get<models::Sink>(c)) break;  // always ready for the next item
    if (const auto* st = LineSpec::get<models::Station>(c)) {
      if (!st->operator_crew.empty()) {
        throw SchedulingError(fmt::format(
            "station '{}' needs an operator of crew '{}': who is free when is not fixed, so the "
            "line has no fixed cycle; schedule it without the crew",
            name, st->operator_crew));
      }
      if (st->setup) {
        throw SchedulingError(fmt::format(
            "station '{}' has changeovers: the scheduler's period repeats one item's operations; "
            "simulate the line with `cropline run --deterministic` instead",
            name));
      }
      if (st->pack != 0 || st->unpack) {
        throw SchedulingError(fmt::format(
            "station '{}' {} items: the scheduler follows one item through each operation; "
            "simulate the line with `cropline run --deterministic` instead",
            name, st->unpack ? "unpacks" : "packs"));
      }
      const double p = fixed(st->process_time, fmt::format("station '{}'", name));
      // Item n on server n mod N: they take their items in turn, as they free up in turn.
      Family work(items), out(items);
      for (std::size_t n = 0; n < items; ++n) {
        const std::string server =
            st->servers == 1 ? name : fmt::format("{}#{}", name, n % st->servers);
        work[n] = b.add("process", server, p, true, n);
        out[n] = b.add("hand over", server, 0.0, false, n);
      }
      b.link(*in, 0, work);
      b.link(work, 0, out);
      b.link(out, st->servers, *in);
      if (st->servers > 1) b.link(out, 1, out);
      in = out;
      continue;
    }
    if (const auto* buf = LineSpec::get<models::Buffer>(c)) {
      // An item leaves as the next component takes it, and frees its place for item n + B.
      Family out = b.family("hand over", name, 0.0);
      b.link(*in, 0, out);
      if (buf->capacity != models::Buffer::unbounded) {
        const Family room = b.family("room", name, 0.0);
        b.link(out, buf->capacity, room);
        b.link(room, 0, *in);
      }
      in = out;
      continue;
    }
    if (const auto* belt = LineSpec::get<models::Conveyor>(c)) {
      if (belt->kind == models::Conveyor::Kind::indexing) {
        throw SchedulingError(fmt::format(
            "indexing conveyor '{}' indexes whenever it holds an item, so its pace depends on "
            "when items come: the scheduler models belts in a line; describe an indexing "
            "conveyor as a workcell resource instead",
            name));
      }
      const std::size_t places = models::Conveyor::capacity_of(*belt);
      const double headway = ScheduleBuilder::tick(belt->pitch.m() / belt->speed.m_per_s());
      const double transit = ScheduleBuilder::tick(belt->length.m() / belt->speed.m_per_s());
      // Items go on a pitch apart, onto one of its places, ride its length and leave.
      const Family spacing = b.family("spacing", name, headway);
      const Family ride = b.family("transit", name, transit);
      Family out = b.family("hand over", name, 0.0);
      b.link(*in, 0, spacing);
      b.link(spacing, 1, *in);
      b.link(*in, 0, ride);
      b.link(ride, 0, out);
      b.link(out, places, *in);
      if (belt->kind == models::Conveyor::Kind::accumulating) {
        const Family queue = b.family("spacing off", name, headway);
        b.link(out, 0, queue);
        b.link(queue, 1, out);
      } else {
        checks.never_stops.push_back({name, ride, out});
      }
      in = out;
      continue;
    }
    if (const auto spec = models::Presets::workcell_of(c)) {
      in = add_workcell(b, *spec, *in, checks);
      continue;
    }
    throw SchedulingError(
        fmt::format("{} '{}' is not a part the scheduler models: a whole line is built of sources, "
                    "stations, buffers, belt conveyors, workcells and crop cells",
                    LineSpec::kind_of(c), name));
  }
  const std::string title = fmt::format("{}", fmt::join(names, " -> "));
  const auto& ops = b.graph().operations();
  if (std::none_of(ops.begin(), ops.end(), [](const auto& o) { return o.duration > 0; })) {
    throw SchedulingError(
        fmt::format("line {}: nothing in it takes time, so it has no cycle to schedule", title));
  }
  CellSchedule s(title, "line", "item", std::move(b.graph()), items);
  check_firing(s, checks);
  return s;
}

}  // namespace cropline::scheduling
