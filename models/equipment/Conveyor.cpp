#include "models/equipment/Conveyor.hpp"

#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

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
using Bound = ParameterReader::Bound;

// Seconds: 2^62 ns, half the kernel's clock.
constexpr double kLongestRide =
    static_cast<double>(std::int64_t(1) << 62) / static_cast<double>(Time::kTicksPerSecond);

ComponentSpecPtr read_conveyor(std::string name, ParameterReader& r) {
  Conveyor::Spec c{std::move(name),           Conveyor::Kind::accumulating, engine::units::m(1),
                   engine::units::m_per_s(1), engine::units::m(1),          {}};
  const auto kind =
      r.choice("kind", {"accumulating", "non_accumulating", "indexing"}, Need::required);
  c.kind = kind == "indexing"           ? Conveyor::Kind::indexing
           : kind == "non_accumulating" ? Conveyor::Kind::non_accumulating
                                        : Conveyor::Kind::accumulating;
  const auto length = r.quantity<engine::Dimension::length>("length", Need::required);
  const auto pitch = r.quantity<engine::Dimension::length>("pitch", Need::required);
  if (length) c.length = *length;
  if (pitch) c.pitch = *pitch;
  // Whether length and pitch were read and accepted (a refused length's ride is no second
  // error).
  bool places_ok = false;
  if (length && pitch && length->m() + 1e-12 < pitch->m()) {
    r.error("length",
            fmt::format("{} is shorter than its pitch: it could hold no item", r.context()));
  } else if (length && pitch && length->m() / pitch->m() > double(Limits::kConveyorItems)) {
    r.error("length", fmt::format("{} would hold {:.3g} items; cropline models conveyors of at "
                                  "most {} places",
                                  r.context(), length->m() / pitch->m(), Limits::kConveyorItems));
  } else if (length && pitch) {
    places_ok = true;
  }
  if (kind == "indexing") {
    if (auto it = r.time("index_time", Need::required, Bound::positive)) c.index_time = *it;
  } else if (auto v = r.quantity<engine::Dimension::speed>("speed", Need::required)) {
    c.speed = *v;
    // A belt so fast that an item crosses a pitch in under a nanosecond moves in no time.
    if (pitch && pitch->m() / v->m_per_s() * 1e9 < 0.5) {
      r.error("speed", fmt::format("{} is so fast that an item crosses its pitch in less than "
                                   "the kernel's tick of 1 ns",
                                   r.context()));
    } else if (places_ok && !(length->m() / v->m_per_s() < kLongestRide)) {
      // One so slow that a ride, and the pitch behind it (no longer than the belt), would
      // outlast the kernel's clock of 2^63 ns.
      r.error("speed", fmt::format("{} is so slow that an item takes {:.3g} s to cross it; "
                                   "cropline's clock allows a ride of at most {:.3g} s "
                                   "(about 146 years)",
                                   r.context(), length->m() / v->m_per_s(), kLongestRide));
    }
  }
  if (auto b = r.table("breakdowns", Need::optional)) {
    // A conveyor's failure clock runs in calendar time; what it carries waits on it.
    if (b->string_if_any("clock") == "working") {
      b->error("clock", fmt::format("a conveyor's failures count in calendar time: leave out "
                                    "'clock' of {}",
                                    r.context()));
    }
    if (const auto after = b->string_if_any("after_repair"); after && after != "resume") {
      b->error("after_repair", fmt::format("what {} carries waits on it through a repair: "
                                           "leave out 'after_repair'",
                                           r.context()));
    }
    c.breakdowns = BreakdownSpec::read(*b);
    if (c.breakdowns) c.breakdowns->clock = BreakdownSpec::Clock::calendar;
  }
  for (const auto& t : r.tables("failure_mode", Need::optional)) {
    const auto mode = t->string("name", Need::required);
    if (t->string_if_any("clock") == "working" ||
        (t->string_if_any("after_repair") && t->string_if_any("after_repair") != "resume")) {
      t->error_here(
          fmt::format("a failure mode of {} counts in calendar time and keeps what "
                      "the conveyor carries: leave out 'clock' and 'after_repair'",
                      r.context()));
    }
    if (auto b = BreakdownSpec::read(*t)) {
      b->clock = BreakdownSpec::Clock::calendar;
      b->mode = mode.value_or("");
      c.failure_modes.push_back(std::move(*b));
    }
  }
  if (r.failed()) return nullptr;
  return make_spec<Conveyor>(std::move(c));
}

std::unique_ptr<LineComponent> build_conveyor(const ComponentSpec& spec, LineContext& c) {
  Conveyor::Spec s = *LineSpec::get<Conveyor>(spec);
  if (c.options.deterministic) {
    s.breakdowns.reset();
    s.failure_modes.clear();
  }
  std::vector<engine::Resource*> technicians;
  auto crew = [&](const BreakdownSpec& b) {
    technicians.push_back(b.repair_crew.empty() ? nullptr : c.crews.at(b.repair_crew).get());
  };
  if (s.breakdowns) crew(*s.breakdowns);
  for (const BreakdownSpec& b : s.failure_modes) crew(b);
  std::optional<ShiftCalendar> calendar = c.calendar_of(s.name);
  return std::make_unique<Conveyor>(c.sim, std::move(s), std::move(calendar),
                                    std::move(technicians));
}

}  // namespace

using engine::Time;

const ComponentKind& Conveyor::kind() {
  static const ComponentKind k{
      "conveyor",
      "an accumulating or non-accumulating belt, or an indexing chain with pushers, of a length "
      "and pitch",
      Role::conveyor, &read_conveyor, &build_conveyor};
  return k;
}

std::size_t Conveyor::capacity_of(const Spec& s) {
  if (!(s.length.m() > 0) || !(s.pitch.m() > 0)) {
    throw std::invalid_argument(
        fmt::format("conveyor '{}' needs a positive length and pitch", s.name));
  }
  // A hair of tolerance so that 1.0 m at 0.1 m holds 10, not 9, after rounding.
  return static_cast<std::size_t>(std::floor(s.length.m() / s.pitch.m() + 1e-9));
}

Conveyor::Conveyor(engine::Simulation& sim, Spec spec, std::optional<ShiftCalendar> calendar,
                   std::vector<engine::Resource*> technicians)
    : sim_(sim),
      spec_(std::move(spec)),
      capacity_(capacity_of(spec_)),
      entry_(sim, spec_.name + "/entry", 0),
      carried_(sim, spec_.name + "/belt"),
      free_(sim, spec_.name + "/room", static_cast<double>(std::max<std::size_t>(capacity_, 1)),
            static_cast<double>(capacity_)) {
  if (capacity_ == 0) {
    throw std::invalid_argument(
        fmt::format("conveyor '{}' holds no item: length {} m is shorter than the pitch {} m",
                    spec_.name, spec_.length.m(), spec_.pitch.m()));
  }
  if (spec_.kind != Kind::indexing && !(spec_.speed.m_per_s() > 0)) {
    throw std::invalid_argument(fmt::format("conveyor '{}' needs a positive speed", spec_.name));
  }
  if (spec_.kind == Kind::indexing && !(spec_.index_time > Time::zero())) {
    throw std::invalid_argument(
        fmt::format("indexing conveyor '{}' needs a positive index time", spec_.name));
  }
  calendar_ = std::move(calendar);
  technicians_ = std::move(technicians);
  if (spec_.breakdowns) modes_.push_back(&*spec_.breakdowns);
  for (const BreakdownSpec& b : spec_.failure_modes) modes_.push_back(&b);
  technicians_.resize(modes_.size(), nullptr);
  if (calendar_ && calendar_->working_share() >= 1.0) calendar_.reset();
  if (calendar_ || !modes_.empty()) {
    states_.emplace(machine_state_names(), MachineState::busy, sim.now());
    states_->trace_as(sim.trace(), spec_.name, sim.now());
  }
  // The first mode's stream is the conveyor's; each further one has its own.
  for (std::size_t m = 0; m < modes_.size(); ++m) {
    failure_rng_.push_back(sim.random_stream(m == 0 ? spec_.name + "/failures"
                                                    : spec_.name + "/failures/" + modes_[m]->mode));
  }
  changed_at_ = sim.now();
  restarted_ = sim.event();
  content_.reset(sim.now());
  full_.reset(sim.now());
  empty_.reset(sim.now());
}

Time Conveyor::transit_time() const {
  if (spec_.kind == Kind::indexing) return spec_.index_time * static_cast<std::int64_t>(capacity_);
  return Time::seconds(spec_.length.m() / spec_.speed.m_per_s());
}

void Conveyor::start() {
  if (calendar_) {
    calendar_follower_ = follow_calendar();
    sim_.start(calendar_follower_, spec_.name + "/calendar");
  }
  for (std::size_t m = 0; m < modes_.size(); ++m) {
    breakdowns_.push_back(fail_and_repair(m));
    sim_.start(breakdowns_.back(), spec_.name + "/breakdowns");
  }
  if (spec_.kind == Kind::indexing) {
    loader_ = run_chain();
    sim_.start(loader_, spec_.name);
    return;
  }
  loader_ = load_belt();
  unloader_ = unload_belt();
  sim_.start(loader_, spec_.name + "/load");
  sim_.start(unloader_, spec_.name + "/unload");
}

double Conveyor::belt_position() const {
  return position_at_change_ +
         (running_ ? spec_.speed.m_per_s() * (sim_.now() - changed_at_).to_seconds() : 0.0);
}

void Conveyor::set_running(bool running) {
  stops_ += running ? -1 : 1;
  if ((stops_ == 0) == running_) return;
  position_at_change_ = belt_position();
  changed_at_ = sim_.now();
  running_ = stops_ == 0;
  if (running_) {
    restarted_.succeed();
    restarted_ = sim_.event();
  }
}

engine::Process Conveyor::wait_until_running() {
  while (!running_) {
    const engine::Event restart = restarted_;
    co_await restart;
  }
}

void Conveyor::show(std::size_t state) {
  states_->set(sim_.now(), failed_ > 0  ? MachineState::failed
                           : off_shift_ ? MachineState::idle
                                        : state);
}

std::optional<std::vector<double>> Conveyor::state_shares(Time now) const {
  if (!states_) return std::nullopt;
  return states_->shares(now);
}

engine::Process Conveyor::follow_calendar() {
  const ShiftCalendar& c = *calendar_;
  for (;;) {
    const bool off = !c.working(sim_.now());
    if (off != off_shift_) {
      off_shift_ = off;
      set_running(!off);
      show(MachineState::busy);
    }
    co_await sim_.delay((off ? c.next_start(sim_.now()) : c.next_end(sim_.now())) - sim_.now());
  }
}

engine::Process Conveyor::fail_and_repair(std::size_t mode) {
  const BreakdownSpec& b = *modes_[mode];
  engine::RandomStream& rng = failure_rng_[mode];
  engine::Resource* technicians = technicians_[mode];
  for (;;) {
    co_await sim_.delay(b.time_to_failure.sample_time(rng));
    ++failed_;
    set_running(false);
    show(MachineState::failed);
    // Down while it waits for a technician too; the next failure counts from the repair's end.
    // Two modes down at once are repaired side by side.
    std::optional<engine::Lease> technician;
    if (technicians != nullptr) technician.emplace(co_await technicians->acquire());
    const Time began = sim_.now();
    co_await sim_.delay(b.time_to_repair.sample_time(rng));
    if (engine::Trace* t = sim_.trace(); t != nullptr && technicians != nullptr) {
      t->record(began, sim_.now(), "crew/" + b.repair_crew,
                b.mode.empty() ? "repair " + spec_.name
                               : fmt::format("repair {} ({})", spec_.name, b.mode),
                0);
    }
    technician.reset();
    --failed_;
    set_running(true);
    show(MachineState::busy);
  }
}

Time Conveyor::belt_wait(double position) const {
  // Within a nanometre counts as there; otherwise at least one tick, so that rounding at large
  // belt positions can never stall the belt in zero-length waits.
  const double left = position - belt_position();
  if (left <= 1e-9) return Time::zero();
  const auto ticks = static_cast<Time::rep>(std::llround(left / spec_.speed.m_per_s() * 1e9));
  return Time::from_ticks(std::max<Time::rep>(ticks, 1));
}

engine::Process Conveyor::load_belt() {
  for (;;) {
    co_await free_.get(1.0);  // room on the belt
    // One pitch behind the previous item, measured on the belt.
    for (;;) {
      if (!running_) {
        co_await wait_until_running();
      } else if (const Time left = belt_wait(last_entry_ + spec_.pitch.m()); left > Time::zero()) {
        co_await sim_.delay(left);
      } else {
        break;
      }
    }
    Item item = co_await in_->get();
    count_aboard(sim_.now(), +1);
    const double at = belt_position();
    last_entry_ = at;
    co_await carried_.put(Carried{item, at + spec_.length.m(), sim_.now()});
  }
}

engine::Process Conveyor::unload_belt() {
  const Time headway = Time::seconds(spec_.pitch.m() / spec_.speed.m_per_s());
  for (;;) {
    Carried c = co_await carried_.get();
    for (;;) {
      if (!running_) {
        co_await wait_until_running();
      } else if (const Time left = belt_wait(c.exit_at); left > Time::zero()) {
        co_await sim_.delay(left);
      } else {
        break;
      }
    }
    const Time reached = sim_.now();
    if (spec_.kind == Kind::accumulating && sim_.now() < last_exit_ + headway) {
      co_await sim_.delay(last_exit_ + headway - sim_.now());  // queued items leave a pitch apart
    }
    if (spec_.kind == Kind::non_accumulating && !out_->accepts_now(c.item)) {
      set_running(false);
      co_await out_->put(c.item);
      set_running(true);
    } else {
      co_await out_->put(c.item);
    }
    last_exit_ = sim_.now();
    count_aboard(sim_.now(), -1);
    // For a replay: the ride to the end, and the wait there for the next component.
    if (engine::Trace* t = sim_.trace()) {
      t->record(c.entered, reached, spec_.name, "ride", c.item.id);
      if (sim_.now() > reached)
        t->record(reached, sim_.now(), spec_.name, "wait at end", c.item.id);
    }
    co_await free_.put(1.0);
  }
}

engine::Process Conveyor::run_chain() {
  std::vector<std::optional<Item>> slots(capacity_);
  std::map<std::uint64_t, Time> entered;  // when tracing: each item's time on
  std::size_t aboard = 0;
  for (;;) {
    // Load the entry position when it is free: wait for an item only if the chain is empty,
    // otherwise take one only if it is already offered.
    if (!slots.front() && (aboard == 0 || in_->waiting_putters() > 0 || !in_->empty())) {
      slots.front() = co_await in_->get();
      if (sim_.trace()) entered[slots.front()->id] = sim_.now();
      ++aboard;
      count_aboard(sim_.now(), +1);
    }
    // One index: every item moves a pitch; the one in the last position is pushed off, which
    // waits until the next component takes it. A chain held still (off shift, failed) starts
    // no index; one under way finishes.
    if (!running_) co_await wait_until_running();
    co_await sim_.delay(spec_.index_time);
    if (slots.back()) {
      const Time reached = sim_.now();
      co_await out_->put(*slots.back());
      if (engine::Trace* t = sim_.trace()) {
        const auto it = entered.find(slots.back()->id);
        t->record(it->second, reached, spec_.name, "ride", slots.back()->id);
        if (sim_.now() > reached) {
          t->record(reached, sim_.now(), spec_.name, "wait at end", slots.back()->id);
        }
        entered.erase(it);
      }
      --aboard;
      count_aboard(sim_.now(), -1);
    }
    for (std::size_t i = slots.size() - 1; i > 0; --i) slots[i] = slots[i - 1];
    slots.front().reset();
  }
}

}  // namespace cropline::models
