#include "models/equipment/Station.hpp"

#include <algorithm>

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
  if (auto t = r.table("setup", Need::optional)) {
    Station::Spec::Setup setup{
        engine::TimeDistribution::canonical(engine::Distribution::constant(0.0))};
    if (auto d = t->distribution<engine::Dimension::time>("time", Need::required)) setup.time = *d;
    if (auto n = t->integer("every", Need::optional, 1, Limits::kItems)) {
      setup.every = std::size_t(*n);
    }
    if (auto a = t->string("on_change", Need::optional)) setup.on_change = *a;
    if (auto c = t->string("crew", Need::optional)) setup.crew = *c;
    if ((setup.every != 0) == !setup.on_change.empty()) {
      t->error_here(
          fmt::format("'setup' of {} needs exactly one of 'every' (items between "
                      "changeovers) or 'on_change' (an attribute)",
                      r.context()));
    }
    m.setup = std::move(setup);
  }
  for (const auto& t : r.tables("failure_mode", Need::optional)) {
    const auto mode = t->string("name", Need::required);
    if (auto b = BreakdownSpec::read(*t)) {
      b->mode = mode.value_or("");
      const BreakdownSpec* first = m.breakdowns
                                       ? &*m.breakdowns
                                       : (m.failure_modes.empty() ? &*b : &m.failure_modes.front());
      if (b->clock != first->clock) {
        t->error("clock", fmt::format("the failure modes of {} count on one clock: give them all "
                                      "the clock of the first",
                                      r.context()));
      }
      m.failure_modes.push_back(std::move(*b));
    }
  }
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
  if (c.options.deterministic) {
    s.breakdowns.reset();
    s.failure_modes.clear();
  }
  auto crew = [&](const std::string& name) -> engine::Resource* {
    return name.empty() ? nullptr : c.crews.at(name).get();
  };
  engine::Resource* operators = crew(s.operator_crew);
  std::vector<engine::Resource*> technicians;
  if (s.breakdowns) technicians.push_back(crew(s.breakdowns->repair_crew));
  for (const BreakdownSpec& b : s.failure_modes) technicians.push_back(crew(b.repair_crew));
  std::vector<std::size_t> attributes = c.attributes_of(s.attributes);
  engine::Resource* setup_crew = s.setup ? crew(s.setup->crew) : nullptr;
  std::optional<std::size_t> setup_attribute;
  if (s.setup && !s.setup->on_change.empty()) {
    setup_attribute = c.attributes->index_of(s.setup->on_change);
  }
  return std::make_unique<Station>(c.sim, std::move(s), c.flow, operators, std::move(technicians),
                                   std::move(attributes), setup_crew, setup_attribute);
}

// What a calendar-time breakdown tells the server it interrupts.
struct Breakdown {
  Time repair;
  std::size_t mode;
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
                 std::vector<engine::Resource*> technicians, std::vector<std::size_t> attributes,
                 engine::Resource* setup_crew, std::optional<std::size_t> setup_attribute)
    : sim_(sim),
      spec_(std::move(spec)),
      flow_(flow),
      operators_(operators),
      technicians_(std::move(technicians)),
      attribute_at_(std::move(attributes)),
      setup_crew_(setup_crew),
      setup_attribute_(setup_attribute) {
  if (spec_.breakdowns) modes_.push_back(&*spec_.breakdowns);
  for (const BreakdownSpec& b : spec_.failure_modes) modes_.push_back(&b);
  technicians_.resize(modes_.size(), nullptr);
  calendar_clock_ = !modes_.empty() && modes_.front()->clock == BreakdownSpec::Clock::calendar;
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
               {},
               std::vector<double>(modes_.size(), 0.0),
               {},
               {},
               false,
               Time::zero(),
               MachineState::starved,
               false});
    if (spec_.setup) servers_.back().setup_rng.emplace(sim.random_stream(tag + "/setup"));
    // Each further mode draws from a stream of its own, so that adding one changes no other
    // draw.
    for (std::size_t m = 1; m < modes_.size(); ++m) {
      servers_.back().mode_rng.push_back(sim.random_stream(tag + "/failures/" + modes_[m]->mode));
    }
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
    for (std::size_t m = 0; m < modes_.size() && !calendar_clock_; ++m) {
      s.working_to_failure[m] = modes_[m]->time_to_failure.sample(rng_of(s, m));
    }
    s.process = serve(s);
    sim_.start(s.process, spec_.name);
    for (std::size_t m = 0; m < modes_.size() && calendar_clock_; ++m) {
      s.breakdowns.push_back(calendar_failures(s, m));
      sim_.start(s.breakdowns.back(), spec_.name + "/breakdowns");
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

engine::Process Station::calendar_failures(Server& s, std::size_t mode) {
  const BreakdownSpec& b = *modes_[mode];
  for (;;) {
    co_await sim_.delay(b.time_to_failure.sample_time(rng_of(s, mode)));
    const Time repair_time = b.time_to_repair.sample_time(rng_of(s, mode));
    if (s.repairing) {
      s.owed += repair_time;  // down already: the repair takes longer
    } else {
      s.process.interrupt(Breakdown{repair_time, mode});
    }
    co_await sim_.delay(repair_time);  // the next time to failure counts from the repair's end
  }
}

engine::Process Station::repair(Server& s, Time duration, std::size_t mode) {
  s.repairing = true;
  failures_.add();
  show(s, MachineState::failed);  // also while it waits for a technician
  engine::Resource* technicians = technicians_[mode];
  std::optional<engine::Lease> technician;
  if (technicians != nullptr) technician.emplace(co_await technicians->acquire());
  const Time began = sim_.now();
  co_await sim_.delay(duration);
  while (s.owed > Time::zero()) {
    const Time more = s.owed;
    s.owed = Time::zero();
    co_await sim_.delay(more);
  }
  s.repairing = false;
  // The crew's work in the trace, as the crew's: who repaired what, when.
  if (engine::Trace* t = sim_.trace(); t != nullptr && technicians != nullptr) {
    const std::string& name = modes_[mode]->mode;
    t->record(began, sim_.now(), "crew/" + modes_[mode]->repair_crew,
              name.empty() ? "repair " + s.tag : fmt::format("repair {} ({})", s.tag, name), 0);
  }
}

std::size_t Station::first_due(const Server& s) {
  const std::vector<double>& left = s.working_to_failure;
  return static_cast<std::size_t>(std::min_element(left.begin(), left.end()) - left.begin());
}

engine::Process Station::work_with_failures(Server& s, Time work, bool& scrapped) {
  const Time full = work;
  while (work > Time::zero()) {
    const std::size_t m = first_due(s);
    const Time to_failure = Time::drawn_seconds(s.working_to_failure[m]);
    if (to_failure >= work) {
      co_await sim_.delay(work);
      for (double& left : s.working_to_failure) left -= work.to_seconds();
      break;
    }
    co_await sim_.delay(to_failure);
    work -= to_failure;
    for (double& left : s.working_to_failure) left -= to_failure.to_seconds();
    const BreakdownSpec& b = *modes_[m];
    co_await repair(s, b.time_to_repair.sample_time(rng_of(s, m)), m);
    s.working_to_failure[m] = b.time_to_failure.sample(rng_of(s, m));
    if (b.after_repair == BreakdownSpec::AfterRepair::scrap) {
      scrapped = true;
      co_return;
    }
    if (b.after_repair == BreakdownSpec::AfterRepair::restart) work = full;
    show(s, MachineState::busy);
  }
}

engine::Process Station::serve(Server& s) {
  std::size_t mode = 0;  // the failure mode a calendar-time breakdown names
  const std::size_t batch = std::max<std::size_t>(spec_.pack, 1);
  std::optional<Item> extra;  // a pack's further items, as they come
  const bool calendar = calendar_clock_;
  for (;;) {
    // Starved until a part comes; a breakdown meanwhile is repaired, then the wait goes on.
    // A pack gathers its whole batch: one item holding their units, as old as the oldest,
    // with the first one's attributes.
    std::optional<Item> item;
    for (std::size_t n = 0; n < batch; ++n) {
      std::optional<Item>& got = n == 0 ? item : extra;
      got.reset();
      while (!got) {
        // Starved only for a get that has to wait: no time passes at one that does not.
        if (!in_->supplied()) show(s, MachineState::starved);
        std::optional<Time> repair_for;
        try {
          got = co_await in_->get();
        } catch (const engine::Interrupt& i) {
          repair_for = i.cause_as<Breakdown>()->repair;
          mode = i.cause_as<Breakdown>()->mode;
        }
        if (repair_for) co_await repair(s, *repair_for, mode);
      }
      if (n == 0) continue;
      item->units += got->units;
      item->created = std::min(item->created, got->created);
      flow_.add_wip(sim_.now(), -1);
    }

    // Outside working hours the part waits on the machine until the next shift starts.
    while (spec_.shifts && !spec_.shifts->working(sim_.now())) {
      show(s, MachineState::idle);
      std::optional<Time> repair_for;
      try {
        co_await sim_.delay(spec_.shifts->next_start(sim_.now()) - sim_.now());
      } catch (const engine::Interrupt& i) {
        repair_for = i.cause_as<Breakdown>()->repair;
        mode = i.cause_as<Breakdown>()->mode;
      }
      if (repair_for) co_await repair(s, *repair_for, mode);
    }

    // Waiting for an operator counts as starved: the machine lacks what it needs to work.
    std::optional<engine::Lease> operator_lease;
    while (operators_ != nullptr && !operator_lease) {
      std::optional<Time> repair_for;
      try {
        operator_lease.emplace(co_await operators_->acquire());
      } catch (const engine::Interrupt& i) {
        repair_for = i.cause_as<Breakdown>()->repair;
        mode = i.cause_as<Breakdown>()->mode;
      }
      if (repair_for) co_await repair(s, *repair_for, mode);
    }

    // A changeover first, when this item needs one: busy meanwhile (traced "setup").
    if (spec_.setup) [[unlikely]] {
      const auto& setup = *spec_.setup;
      const std::optional<std::uint8_t> value =
          setup_attribute_ ? std::optional(item->attributes[*setup_attribute_]) : std::nullopt;
      const bool due = setup.every != 0 ? s.since_setup == setup.every
                                        : s.set_up_for.has_value() && s.set_up_for != value;
      if (!s.set_up_for) s.set_up_for = value;
      if (due) {
        std::optional<engine::Lease> fitter;
        while (setup_crew_ != nullptr && !fitter) {
          show(s, MachineState::starved);
          std::optional<Time> repair_for;
          try {
            fitter.emplace(co_await setup_crew_->acquire());
          } catch (const engine::Interrupt& i) {
            repair_for = i.cause_as<Breakdown>()->repair;
            mode = i.cause_as<Breakdown>()->mode;
          }
          if (repair_for) co_await repair(s, *repair_for, mode);
        }
        show(s, MachineState::busy);
        const Time setup_began = sim_.now();
        Time left = setup.time.sample_time(*s.setup_rng);
        while (left > Time::zero()) {
          const Time began = sim_.now();
          std::optional<Time> repair_for;
          try {
            co_await sim_.delay(left);
            left = Time::zero();
          } catch (const engine::Interrupt& i) {
            repair_for = i.cause_as<Breakdown>()->repair;
            mode = i.cause_as<Breakdown>()->mode;
            left -= sim_.now() - began;
          }
          if (repair_for) {
            co_await repair(s, *repair_for, mode);
            show(s, MachineState::busy);
          }
        }
        if (engine::Trace* trace = sim_.trace()) {
          trace->record(setup_began, sim_.now(), s.tag, "setup", item->id);
        }
        s.since_setup = 0;
        s.set_up_for = value;
      }
      ++s.since_setup;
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
          mode = i.cause_as<Breakdown>()->mode;
          left -= sim_.now() - began;
        }
        if (repair_for) {
          co_await repair(s, *repair_for, mode);
          const auto after = modes_[mode]->after_repair;
          if (after == BreakdownSpec::AfterRepair::scrap) scrapped = true;
          if (after == BreakdownSpec::AfterRepair::restart) left = full;
          show(s, MachineState::busy);
        }
      }
    } else if (!modes_.empty()) {
      // No failure falls within the work (the usual case): it takes its time, and every mode's
      // clock runs on, without the sub-process that meets a failure.
      if (Time::drawn_seconds(s.working_to_failure[first_due(s)]) >= full) {
        co_await sim_.delay(full);
        for (double& left : s.working_to_failure) left -= full.to_seconds();
      } else {
        co_await work_with_failures(s, full, scrapped);
      }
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
        flow_.add_wip(sim_.now(), -1);
        continue;
      }
      failed_sent_->add();
      item->reworked = 1;
      to = failed_out_;
    } else {
      completed_.add();
      for (std::size_t a = 0; a < spec_.attributes.size(); ++a) [[unlikely]] {
          item->attributes[attribute_at_[a]] = spec_.attributes[a].draw(*attribute_rng_);
        }
    }

    // Blocked until the output takes the part; a breakdown meanwhile is repaired first. An
    // unpacking station hands on each unit as an item of its own, the first under the
    // container's number.
    const bool unpacks = spec_.unpack && !scrapped;
    const std::uint32_t pieces = unpacks ? item->units : 1;
    if (unpacks) [[unlikely]] {
      flow_.add_wip(sim_.now(), double(item->units) - 1);
      item->units = 1;
    }
    for (std::uint32_t n = 0; n < pieces; ++n) {
      if (n > 0) item->id = flow_.next_id++;
      for (bool placed = false; !placed;) {
        // Blocked only for a put that has to wait.
        if (!to->accepts_now(*item)) show(s, MachineState::blocked);
        std::optional<Time> repair_for;
        try {
          co_await to->put(*item);
          placed = true;
        } catch (const engine::Interrupt& i) {
          repair_for = i.cause_as<Breakdown>()->repair;
          mode = i.cause_as<Breakdown>()->mode;
        }
        if (repair_for) co_await repair(s, *repair_for, mode);
      }
    }
  }
}

}  // namespace cropline::models
