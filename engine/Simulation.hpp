#pragma once

#include <any>
#include <cstdint>
#include <exception>
#include <limits>
#include <set>
#include <string>
#include <string_view>
#include <utility>

#include "engine/Event.hpp"
#include "engine/Priority.hpp"
#include "engine/Process.hpp"
#include "engine/RandomStream.hpp"
#include "engine/SimulationError.hpp"
#include "engine/Time.hpp"
#include "engine/detail/Assert.hpp"
#include "engine/detail/CallbackPool.hpp"
#include "engine/detail/EventList.hpp"
#include "engine/detail/WaitBase.hpp"

namespace cropline::engine {

class Trace;
namespace detail {
class Kernel;
}

// One simulation run: the clock, the pending events, the processes and the random streams.
// There is no global state, so independent replications can run on separate threads.
//
// Events run in (time, priority, insertion sequence) order; a run is a pure function of its
// inputs and (seed, replication). This is the interface a model uses; what awaiters and
// resources need besides lives in detail::Kernel.
class Simulation {
 public:
  explicit Simulation(std::uint64_t seed = 0, std::uint64_t replication = 0);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;
  ~Simulation();

  Time now() const { return Time::from_ticks(now_); }
  std::uint64_t seed() const { return seed_; }
  std::uint64_t replication() const { return replication_; }

  // Raw callback at an absolute time: the cheapest kind of event, for hot paths.
  // Throws SimulationError when `at` lies before the current time.
  template <class F>
  void schedule(Time at, F&& fn, int prio = priority::normal) {
    check_not_past(at);
    push(at.ticks(), prio, tag(callbacks_.make(std::forward<F>(fn)), kCallbackTag));
  }
  template <class F>
  void schedule_in(Time delay, F&& fn, int prio = priority::normal) {
    check_delay(delay);
    push((now() + delay).ticks(), prio, tag(callbacks_.make(std::forward<F>(fn)), kCallbackTag));
  }

  // `co_await sim.delay(d)` suspends the calling process for d. Throws for a negative d.
  class DelayAwaiter;
  DelayAwaiter delay(Time d, int prio = priority::normal);

  // An event to trigger by hand, and one that triggers itself after d.
  Event event();
  Event timeout(Time d, int prio = priority::normal);

  // Starts a process: its body begins at the current time, before normal events. Keep the
  // Process object to wait for it or interrupt it: `Process p = body(); sim.start(p);`.
  void start(const Process& process, std::string name = {});

  // Runs until no event is left, or until the clock would pass `end` (events at `end` itself
  // are left pending and the clock is set to `end`). Rethrows any exception that escaped a
  // process or a callback without anybody waiting for it.
  void run();
  void run_until(Time end);
  // Processes one event; false when none is pending.
  bool step();
  // Ends the run or run_until in progress once the event being processed is done, with the
  // clock where that event left it; a later run goes on from there. Outside a run (or within
  // step) it does nothing. So a run can end on a condition, such as an item count, that an
  // event discovers, without the event loop testing that condition after every event.
  void stop();

  std::uint64_t events_processed() const { return processed_; }
  std::size_t pending_events() const { return events_.size(); }
  std::size_t live_processes() const { return live_.size(); }

  // The random stream named `name` for this (seed, replication). Each name may be taken once
  // per simulation, so that two components never share a stream by accident.
  RandomStream random_stream(std::string_view name);

  // A run stops with a RunawayError when more events than `pending` wait at once, or more than
  // `at_one_instant` run without the clock advancing (docs/limits.md). `pending` may be at most
  // kMaxPendingLimit, half the entries' sequence numbers, so that renumbering them leaves room.
  static constexpr std::size_t kMaxPending = 10'000'000;
  static constexpr std::size_t kMaxPendingLimit = std::size_t(1)
                                                  << (detail::EventEntry::kSequenceBits - 1);
  static constexpr std::uint64_t kMaxAtOneInstant = 100'000'000;
  void set_limits(std::size_t pending, std::uint64_t at_one_instant) {
    if (pending > kMaxPendingLimit) too_many_pending(pending);
    max_pending_ = pending;
    events_.limit_growth(pending);
    max_at_one_instant_ = at_one_instant;
  }

  // Opt-in activity trace; nullptr (the default) records nothing.
  void set_trace(Trace* trace) { trace_ = trace; }
  Trace* trace() const { return trace_; }

 private:
  friend class detail::Kernel;
  friend class detail::ProcessPromise;
  friend class detail::WaitBase;

  // The kind of target an event runs, in the two bits above its arena index.
  static constexpr std::uint32_t kProcessTag = 0;
  static constexpr std::uint32_t kCallbackTag = 1;
  static constexpr std::uint32_t kEventTag = 2;
  // The end of a process that another one joins: the joiner is woken from it, the way an
  // event wakes its waiters, without allocating a completion event.
  static constexpr std::uint32_t kJoinTag = 3;
  static_assert(detail::EventEntry::kIndexBits == detail::Arena::kIndexBits);
  // Pending events beyond which the next event's target is fetched ahead (run_until): about
  // where their slots and frames outgrow a first-level data cache of 32 to 48 KiB. A model's
  // processes have frames of 1 to 2 KiB, so a few dozen of them do: the farm of 100 cells,
  // with 60 to 250 pending, runs 3 % faster than with the 256 that PHOLD's 192-byte frames
  // suggest, and the reference lines run as before (docs/performance.md).
  static constexpr std::size_t kPrefetchAbove = 16;

  static std::uint32_t tag(const void* p, std::uint32_t kind) {
    return (kind << detail::EventEntry::kIndexBits) | detail::Arena::index_of(p);
  }
  // A process is named by its frame, where the arena block starts.
  static std::uint32_t tag(detail::ProcessPromise* p, std::uint32_t kind) {
    return tag(static_cast<const void*>(p->handle().address()), kind);
  }
  static void* target_of(const detail::EventEntry& e) { return detail::Arena::at(e.index()); }
  static detail::ProcessPromise* process_of(const detail::EventEntry& e) {
    return &detail::ProcessPromise::Handle::from_address(target_of(e)).promise();
  }

  std::uint64_t push(std::int64_t at, int prio, std::uint32_t target) {
    CROPLINE_ASSERT(at >= now_, "an entry before the clock");
    if (seq_ >= seq_limit_) [[unlikely]]
      renumber();
    const std::uint64_t order =
        (detail::EventEntry::priority_bits(prio) << detail::EventEntry::kPriorityShift) |
        (seq_++ << detail::EventEntry::kTargetBits) | target;
    // The flood check runs only when the list is about to grow, so that it costs nothing in a
    // steady state (capacities double: it is checked at sizes 64, 128, 256, ...).
    if (!events_.push(detail::EventEntry{at, order}, now_)) [[unlikely]]
      flooded();
    return order;
  }
  // Gives the pending entries the sequences 0, 1, ... in the order they will run, when the
  // next sequence would not fit its bits.
  void renumber();
  // A wake order that no entry has (its sequence is never given out).
  static constexpr std::uint64_t kNoWake = detail::EventEntry::kSequenceMask;
  [[noreturn]] void flooded() const;
  [[noreturn]] static void too_many_pending(std::size_t pending);
  [[noreturn]] void stands_still(const detail::EventEntry& e) const;

  // The wake-up of `p` at now + d with priority `prio`, taken at once when nothing else could
  // run before it: within run_until (not step), with no stop or error waiting, before the
  // run's end and before every pending entry (one of equal time and priority was scheduled
  // earlier, so goes first), and with no interrupt for `p` to meet at this wait. The clock
  // moves on and the event is counted as the event list would have run it, so the order and
  // count of events are the same. On the reference lines a fifth to two thirds of the delays
  // are such: a process that delays for its next operation while nothing else is due.
  // Out of line, so that the awaiter that asks stays small enough to inline into every
  // process, and one with many events pending (where a delay is seldom the earliest: PHOLD's
  // 1000, one in a thousand; the farm's 125, one in two thousand) only tests their number.
  [[gnu::noinline]] bool run_on(Time d, int prio, const detail::ProcessPromise& p) {
    const std::int64_t at = (now() + d).ticks();
    // run_end_ is kNoRunOn outside a run and once a stop or an error waits, so one test
    // covers those; a zero delay (the clock stays) goes through the list and its checks.
    if (at >= run_end_ || d == Time::zero() || !events_.all_after(at, prio) ||
        p.interrupt_pending())
      return false;
    now_ = at;
    at_instant_ = 0;
    ++processed_;
    return true;
  }
  static constexpr std::int64_t kNoRunOn = std::numeric_limits<std::int64_t>::min();
  // Pending events above which a delay does not look for the shortcut (run_on).
  static constexpr std::size_t kRunOnUpTo = 32;

  void wake(detail::ProcessPromise& p, Time at, int prio) {
    p.wake_order_ = push(at.ticks(), prio, tag(&p, kProcessTag));
    ++p.pending_wakes_;
  }
  void schedule_event(EventState& e, std::int64_t at_ticks, int prio);
  void report_unhandled(std::exception_ptr error);
  // Clears the attention flag: rethrows an unhandled error, else says whether a stop is due.
  [[gnu::cold]] bool attend();
  void interrupt(detail::ProcessPromise& p, std::any cause);
  void finish(detail::ProcessPromise& p) noexcept;

  void dispatch(const detail::EventEntry& e);
  void resume(detail::ProcessPromise& p);
  void check_not_past(Time at) const;
  static void check_delay(Time d) {
    if (d < Time::zero()) [[unlikely]]
      negative_delay(d);
  }
  [[noreturn]] static void negative_delay(Time d);

  std::int64_t now_ = 0;
  std::uint64_t seq_ = 0;
  // The all-ones sequence is never given out: kNoWake has it.
  std::uint64_t seq_limit_ = (std::uint64_t(1) << detail::EventEntry::kSequenceBits) - 1;
  std::uint64_t at_instant_ = 0;  // events run since the clock last advanced
  std::size_t max_pending_ = kMaxPending;
  std::uint64_t max_at_one_instant_ = kMaxAtOneInstant;
  std::uint64_t processed_ = 0;
  std::uint64_t seed_;
  std::uint64_t replication_;
  detail::EventList events_;
  detail::CallbackPool callbacks_;
  detail::IntrusiveList<detail::ProcessPromise> live_;
  std::exception_ptr unhandled_;
  bool stop_ = false;
  // Where the run in progress ends, for run_on; kNoRunOn when run_on must not take a
  // wake-up at once.
  std::int64_t run_end_ = kNoRunOn;
  // Whether an unhandled error or a stop waits to be seen: the one flag the event loop tests
  // after each event.
  bool attention_ = false;
  Trace* trace_ = nullptr;
  std::set<std::string, std::less<>> stream_names_;
  bool tearing_down_ = false;
};

class Simulation::DelayAwaiter : public detail::WaitBase {
 public:
  DelayAwaiter(Simulation& sim, Time d, int prio) : sim_(sim), d_(d), prio_(prio) {}
  bool await_ready() const noexcept { return false; }
  bool await_suspend(detail::ProcessPromise::Handle h) {
    // A wake-up that would be the next event anyway: the process goes on at once.
    if (sim_.events_.size() <= kRunOnUpTo && sim_.run_on(d_, prio_, h.promise())) return false;
    return suspend(h, this, [&] { sim_.wake(*promise_, Time::from_ticks(sim_.now_) + d_, prio_); });
  }
  void await_resume() const { finish(); }

 private:
  friend class detail::WaitBase;
  // The scheduled wake-up stays in the list and is recognised as stale when it comes due.
  void leave() {}

  Simulation& sim_;
  Time d_;
  int prio_;
};

inline Simulation::DelayAwaiter Simulation::delay(Time d, int prio) {
  check_delay(d);
  return DelayAwaiter(*this, d, prio);
}

inline void detail::WaitBase::grant(int prio) {
  promise_->end_wait();
  promise_->sim().wake(*promise_, promise_->sim().now(), prio);
}

inline bool detail::WaitBase::tearing_down() const {
  return promise_->sim().tearing_down_;
}

}  // namespace cropline::engine
