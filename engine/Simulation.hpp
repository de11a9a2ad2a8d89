#pragma once

#include <cstdint>
#include <exception>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <utility>

#include "engine/CallbackPool.hpp"
#include "engine/DaryHeap.hpp"
#include "engine/Event.hpp"
#include "engine/EventList.hpp"
#include "engine/Process.hpp"
#include "engine/RandomStream.hpp"
#include "engine/SimulationError.hpp"
#include "engine/Time.hpp"

namespace cropline::engine {

class Trace;

// Event priorities: at equal times lower values run first, then first scheduled first.
namespace priority {
inline constexpr int urgent = -64;  // interrupts and process starts, as in SimPy
inline constexpr int normal = 0;
inline constexpr int late = 64;  // statistics resets, end-of-window bookkeeping
}  // namespace priority

// One simulation run: the clock, the pending events, the processes and the random streams.
// There is no global state, so independent replications can run on separate threads.
//
// Events run in (time, priority, insertion sequence) order; a run is a pure function of its
// inputs and (seed, replication).
class Simulation {
 public:
  explicit Simulation(std::uint64_t seed = 0, std::uint64_t replication = 0,
                      std::unique_ptr<EventList> events = nullptr);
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
    push(now_ + delay.ticks(), prio, tag(callbacks_.make(std::forward<F>(fn)), kCallbackTag));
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

  std::uint64_t events_processed() const { return processed_; }
  std::size_t pending_events() const { return events_->size(); }
  std::size_t live_processes() const { return live_.size(); }
  const EventList& event_list() const { return *events_; }

  // The random stream named `name` for this (seed, replication). Each name may be taken once
  // per simulation, so that two components never share a stream by accident.
  RandomStream random_stream(std::string_view name);

  // Opt-in activity trace; nullptr (the default) records nothing.
  void set_trace(Trace* trace) { trace_ = trace; }
  Trace* trace() const { return trace_; }

  // True while the destructor tears down unfinished processes: RAII guards in process frames
  // (leases, queue positions) must then not touch resources, which may be gone already.
  bool tearing_down() const { return tearing_down_; }

  // Kernel interface for awaiters and resources.
  void wake(detail::ProcessPromise& p, Time at, int prio = priority::normal);
  void wake_now(detail::ProcessPromise& p, int prio = priority::normal) {
    wake(p, Time::from_ticks(now_), prio);
  }
  void schedule_event(EventState& e, std::int64_t at_ticks, int prio);
  void report_unhandled(std::exception_ptr error);
  void interrupt(detail::ProcessPromise& p, std::any cause);
  void finish(detail::ProcessPromise& p) noexcept;
  detail::ProcessPromise* active_process() const { return active_; }

 private:
  static constexpr std::uintptr_t kProcessTag = 0;
  static constexpr std::uintptr_t kCallbackTag = 1;
  static constexpr std::uintptr_t kEventTag = 2;
  static constexpr std::uintptr_t kTagMask = 3;

  template <class T>
  static std::uintptr_t tag(T* p, std::uintptr_t t) {
    return reinterpret_cast<std::uintptr_t>(p) | t;
  }

  std::uint64_t push(std::int64_t at, int prio, std::uintptr_t target) {
    const std::uint64_t order = (static_cast<std::uint64_t>(prio + 128) << 56) | seq_++;
    const EventEntry e{at, order, target};
    if (heap_) {
      heap_->push(e);
    } else {
      events_->push(e);
    }
    return order;
  }
  EventEntry pop() { return heap_ ? heap_->pop() : events_->pop(); }

  void dispatch(const EventEntry& e);
  void resume(detail::ProcessPromise& p);
  void check_not_past(Time at) const;
  static void check_delay(Time d);

  std::int64_t now_ = 0;
  std::uint64_t seq_ = 0;
  std::uint64_t processed_ = 0;
  std::uint64_t seed_;
  std::uint64_t replication_;
  std::unique_ptr<EventList> events_;
  DaryHeap<4>* heap_ = nullptr;  // events_ when it is the default heap: calls devirtualised
  CallbackPool callbacks_;
  IntrusiveList<detail::ProcessPromise> live_;
  detail::ProcessPromise* active_ = nullptr;
  std::exception_ptr unhandled_;
  Trace* trace_ = nullptr;
  std::set<std::string, std::less<>> stream_names_;
  bool tearing_down_ = false;
};

class Simulation::DelayAwaiter {
 public:
  DelayAwaiter(Simulation& sim, Time d, int prio) : sim_(sim), d_(d), prio_(prio) {}
  bool await_ready() const noexcept { return false; }
  bool await_suspend(detail::ProcessPromise::Handle h) {
    promise_ = &h.promise();
    if (promise_->interrupt_pending()) {
      interrupted_ = true;
      return false;
    }
    sim_.wake(*promise_, Time::from_ticks(sim_.now_) + d_, prio_);
    promise_->begin_wait({&on_cancel, this});
    return true;
  }
  void await_resume() {
    if (interrupted_) promise_->throw_interrupt();
  }

 private:
  // The scheduled wake-up stays in the list and is recognised as stale when it comes due.
  static void on_cancel(void* self) { static_cast<DelayAwaiter*>(self)->interrupted_ = true; }

  Simulation& sim_;
  Time d_;
  int prio_;
  detail::ProcessPromise* promise_ = nullptr;
  bool interrupted_ = false;
};

inline Simulation::DelayAwaiter Simulation::delay(Time d, int prio) {
  check_delay(d);
  return DelayAwaiter(*this, d, prio);
}

inline void Simulation::wake(detail::ProcessPromise& p, Time at, int prio) {
  p.wake_order_ = push(at.ticks(), prio, tag(&p, kProcessTag));
  ++p.pending_wakes_;
}

}  // namespace cropline::engine
