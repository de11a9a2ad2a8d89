#include "models/equipment/Station.hpp"

#include <fmt/format.h>

#include "engine/Interrupt.hpp"
#include "engine/Trace.hpp"
#include "models/equipment/MachineState.hpp"
#include "models/line/Limits.hpp"
#include "models/line/LineContext.hpp"
#include "models/line/LineSpec.hpp"
#include "models/line/ParameterReader.hpp"

namespace cropline::models {
namespace {

using engine::Time;
using Need = ParameterReader::Need;

ComponentSpecPtr read_station(std::string name, ParameterReader& r) {
  Station::Spec m{std::move(name),
                  engine::TimeDistribution::canonical(engine::Distribution::constant(1.0)),
                  1,
                  {},
                  {}};
  if (auto d = r.distribution<engine::Dimension::time>("process_time", Need::required)) {
    m.process_time = *d;
  }
  if (auto n = r.integer("servers", Need::optional, 1, Limits::kServers))
    m.servers = std::size_t(*n);
  if (auto b = r.table("breakdowns", Need::optional)) m.breakdowns = BreakdownSpec::read(*b);
  if (auto crew = r.string("operator_crew", Need::optional)) m.operator_crew = *crew;
  if (auto n = r.integer("pack", Need::optional, 2, Limits::kUnits)) m.pack = std::size_t(*n);
  m.unpack = r.boolean("unpack", Need::optional).value_or(false);
  if (auto a = AttributeDraw::read(r)) m.attributes = std::move(*a);
  if (m.pack != 0 && m.unpack) {
    r.error("unpack",
            fmt::format("{} cannot both pack and unpack: make them two stations", r.context()));
  }
  if (r.failed()) return nullptr;
  return make_spec<Station>(std::move(m));
}

// Breakdowns are off in a deterministic run; working hours come from the line's [shifts] when
// the station has none of its own.
std::unique_ptr<LineComponent> build_station(const ComponentSpec& spec, LineContext& c) {
  Station::Spec s = *LineSpec::get<Station>(spec);
  s.shifts = c.calendar_of(s.name, s.shifts ? s.shifts : c.shifts);
  // A station that needs an operator works the operators' hours too.
  if (!s.operator_crew.empty() && c.line != nullptr) {
    for (const LineSpec::Crew& crew : c.line->crews) {
      if (crew.name != s.operator_crew || crew.calendar.empty()) continue;
      const ShiftCalendar& theirs = c.line->calendars.at(crew.calendar);
      s.shifts = s.shifts ? ShiftCalendar::both(*s.shifts, theirs) : theirs;
    }
  }
  if (c.options.deterministic) s.breakdowns.reset();
  auto crew = [&](const std::string& name) -> engine::Resource* {
    return name.empty() ? nullptr : c.crews.at(name).get();
  };
  engine::Resource* operators = crew(s.operator_crew);
  engine::Resource* technicians = s.breakdowns ? crew(s.breakdowns->repair_crew) : nullptr;
  std::vector<std::size_t> attributes = c.attributes_of(s.attributes);
  return std::make_unique<Station>(c.sim, std::move(s), c.flow, operators, technicians,
                                   std::move(attributes));
}

// What a calendar-time breakdown tells the server it interrupts.
struct Breakdown {
  Time repair;
};

}  // namespace

const ComponentKind& Station::kind() {
  static const ComponentKind k{
      "station",
      "a machine of N identical servers with a process-time distribution, breakdowns and shifts",
      Role::machine, &read_station, &build_station};
  return k;
}

Station::Station(engine::Simulation& sim, Spec spec, FlowStats& flow, engine::Resource* operators,
                 engine::Resource* technicians, std::vector<std::size_t> attributes)
    : sim_(sim),
      spec_(std::move(spec)),
      flow_(flow),
      operators_(operators),
      technicians_(technicians),
      attribute_at_(std::move(attributes)) {
  if (!spec_.attributes.empty()) {
    attribute_rng_.emplace(sim.random_stream("attributes/" + spec_.name));
  }
  if (spec_.servers == 0) {
    throw std::invalid_argument(fmt::format("station '{}' needs at least one server", spec_.name));
  }
  servers_.reserve(spec_.servers);
  for (std::size_t k = 0; k < spec_.servers; ++k) {
    const std::string tag = spec_.servers == 1 ? spec_.name : fmt::format("{}#{}", spec_.name, k);
    servers_.push_back(
        Server{tag,
               engine::StateTimer(machine_state_names(), MachineState::starved, sim.now()),
               sim.random_stream(tag),
               sim.random_stream(tag + "/failures"),
               0.0,
               {},
               {},
               MachineState::starved,
               false});
    servers_.back().states.trace_as(sim.trace(), tag, sim.now());
  }
}

void Station::show(Server& s, MachineState state) {
  s.actual = state;
  // Off-shift time is idle, whether the machine waits for a part or for room.
  const bool waiting = state == MachineState::starved || state == MachineState::blocked;
  s.states.set(sim_.now(), s.off_shift && waiting ? MachineState::idle : state);
}

engine::Process Station::follow_shifts() {
  const ShiftCalendar& c = *spec_.shifts;
  for (;;) {
    const bool off = !c.working(sim_.now());
    for (Server& s : servers_) {
      s.off_shift = off;
      show(s, s.actual);
    }
    co_await sim_.delay((off ? c.next_start(sim_.now()) : c.next_end(sim_.now())) - sim_.now());
  }
}

void Station::start() {
  if (spec_.shifts && spec_.shifts->working_share() < 1.0) {
    shift_follower_ = follow_shifts();
    sim_.start(shift_follower_, spec_.name + "/shifts");
  }
  for (Server& s : servers_) {
    if (spec_.breakdowns && spec_.breakdowns->clock == BreakdownSpec::Clock::working) {
      s.working_to_failure = spec_.breakdowns->time_to_failure.sample(s.failure_rng);
    }
    s.process = serve(s);
    sim_.start(s.process, spec_.name);
    if (spec_.breakdowns && spec_.breakdowns->clock == BreakdownSpec::Clock::calendar) {
      s.breakdowns = calendar_failures(s);
      sim_.start(s.breakdowns, spec_.name + "/breakdowns");
    }
  }
}

std::optional<std::vector<double>> Station::state_shares(Time now) const {
  std::vector<double> shares(kMachineStateNames.size(), 0.0);
  for (const Server& s : servers_) {
    for (std::size_t i = 0; i < shares.size(); ++i) shares[i] += s.states.share(i, now);
  }
  for (double& x : shares) x /= static_cast<double>(servers_.size());
  return shares;
}

void Station::reset(Time now) {
  for (Server& s : servers_) s.states.reset(now);
  completed_.reset();
  failures_.reset();
}

engine::Process Station::calendar_failures(Server& s) {
  const BreakdownSpec& b = *spec_.breakdowns;
  for (;;) {
    co_await sim_.delay(b.time_to_failure.sample_time(s.failure_rng));
    const Time repair_time = b.time_to_repair.sample_time(s.failure_rng);
    s.process.interrupt(Breakdown{repair_time});
    co_await sim_.delay(repair_time);  // the next time to failure counts from the repair's end
  }
}

engine::Process Station::repair(Server& s, Time duration) {
  failures_.add();
  show(s, MachineState::failed);  // also while it waits for a technician
  std::optional<engine::Lease> technician;
  if (technicians_ != nullptr) technician.emplace(co_await technicians_->acquire());
  const Time began = sim_.now();
  co_await sim_.delay(duration);
  // The crew's work in the trace, as the crew's: who repaired what, when.
  if (engine::Trace* t = sim_.trace(); t != nullptr && technicians_ != nullptr) {
    t->record(began, sim_.now(), "crew/" + spec_.breakdowns->repair_crew, "repair " + s.tag, 0);
  }
}

engine::Process Station::work_with_failures(Server& s, Time work, bool& scrapped) {
  const BreakdownSpec& b = *spec_.breakdowns;
  const Time full = work;
  while (work > Time::zero()) {
    const Time to_failure = Time::seconds(s.working_to_failure);
    if (to_failure >= work) {
      co_await sim_.delay(work);
      s.working_to_failure -= work.to_seconds();
      break;
    }
    co_await sim_.delay(to_failure);
    work -= to_failure;
    co_await repair(s, b.time_to_repair.sample_time(s.failure_rng));
    s.working_to_failure = b.time_to_failure.sample(s.failure_rng);
    if (b.after_repair == BreakdownSpec::AfterRepair::scrap) {
      scrapped = true;
      co_return;
    }
    if (b.after_repair == BreakdownSpec::AfterRepair::restart) work = full;
    show(s, MachineState::busy);
  }
}

engine::Process Station::serve(Server& s) {
  const bool calendar =
      spec_.breakdowns && spec_.breakdowns->clock == BreakdownSpec::Clock::calendar;
  for (;;) {
    // Starved until a part comes; a breakdown meanwhile is repaired, then the wait goes on.
    // A pack gathers its whole batch: one item holding their units, as old as the oldest,
    // with the first one's attributes.
    std::optional<Item> item;
    for (std::size_t n = 0; n < std::max<std::size_t>(spec_.pack, 1); ++n) {
      std::optional<Item> got;
      while (!got) {
        show(s, MachineState::starved);
        std::optional<Time> repair_for;
        try {
          got = co_await in_->get();
        } catch (const engine::Interrupt& i) {
          repair_for = i.cause_as<Breakdown>()->repair;
        }
        if (repair_for) co_await repair(s, *repair_for);
      }
      if (n == 0) {
        item = got;
        continue;
      }
      item->units += got->units;
      item->created = std::min(item->created, got->created);
      flow_.wip.add(sim_.now(), -1);
    }

    // Outside working hours the part waits on the machine until the next shift starts.
    while (spec_.shifts && !spec_.shifts->working(sim_.now())) {
      show(s, MachineState::idle);
      std::optional<Time> repair_for;
      try {
        co_await sim_.delay(spec_.shifts->next_start(sim_.now()) - sim_.now());
      } catch (const engine::Interrupt& i) {
        repair_for = i.cause_as<Breakdown>()->repair;
      }
      if (repair_for) co_await repair(s, *repair_for);
    }

    // Waiting for an operator counts as starved: the machine lacks what it needs to work.
    std::optional<engine::Lease> operator_lease;
    while (operators_ != nullptr && !operator_lease) {
      std::optional<Time> repair_for;
      try {
        operator_lease.emplace(co_await operators_->acquire());
      } catch (const engine::Interrupt& i) {
        repair_for = i.cause_as<Breakdown>()->repair;
      }
      if (repair_for) co_await repair(s, *repair_for);
    }

    show(s, MachineState::busy);
    const Time work_began = sim_.now();
    const Time full = spec_.process_time.sample_time(s.work_rng);
    bool scrapped = false;
    if (calendar) {
      Time left = full;
      while (left > Time::zero() && !scrapped) {
        const Time began = sim_.now();
        std::optional<Time> repair_for;
        try {
          co_await sim_.delay(left);
          left = Time::zero();
        } catch (const engine::Interrupt& i) {
          repair_for = i.cause_as<Breakdown>()->repair;
          left -= sim_.now() - began;
        }
        if (repair_for) {
          co_await repair(s, *repair_for);
          const auto after = spec_.breakdowns->after_repair;
          if (after == BreakdownSpec::AfterRepair::scrap) scrapped = true;
          if (after == BreakdownSpec::AfterRepair::restart) left = full;
          show(s, MachineState::busy);
        }
      }
    } else if (spec_.breakdowns) {
      co_await work_with_failures(s, full, scrapped);
    } else {
      co_await sim_.delay(full);
    }

    operator_lease.reset();  // the operator goes on to the next machine
    if (engine::Trace* trace = sim_.trace()) {
      trace->record(work_began, sim_.now(), s.tag, scrapped ? "process (scrapped)" : "process",
                    item->id);
      if (operators_ != nullptr) {
        trace->record(work_began, sim_.now(), "crew/" + spec_.operator_crew, "run " + s.tag,
                      item->id);
      }
    }
    // A part scrapped after a repair leaves the line here, or goes where failed_to sends it.
    Outlet* to = out_;
    if (scrapped) {
      if (failed_out_ == nullptr) {
        flow_.scrapped.add();
        flow_.wip.add(sim_.now(), -1);
        continue;
      }
      failed_sent_->add();
      item->reworked = 1;
      to = failed_out_;
    } else {
      completed_.add();
      for (std::size_t a = 0; a < spec_.attributes.size(); ++a) {
        item->attributes[attribute_at_[a]] = spec_.attributes[a].draw(*attribute_rng_);
      }
    }

    // Blocked until the output takes the part; a breakdown meanwhile is repaired first. An
    // unpacking station hands on each unit as an item of its own, the first under the
    // container's number.
    const bool unpacks = spec_.unpack && !scrapped;
    const std::uint32_t pieces = unpacks ? item->units : 1;
    if (unpacks) {
      flow_.wip.add(sim_.now(), double(item->units) - 1);
      item->units = 1;
    }
    for (std::uint32_t n = 0; n < pieces; ++n) {
      if (n > 0) item->id = flow_.next_id++;
      for (bool placed = false; !placed;) {
        show(s, MachineState::blocked);
        std::optional<Time> repair_for;
        try {
          co_await to->put(*item);
          placed = true;
        } catch (const engine::Interrupt& i) {
          repair_for = i.cause_as<Breakdown>()->repair;
        }
        if (repair_for) co_await repair(s, *repair_for);
      }
    }
  }
}

}  // namespace cropline::models
