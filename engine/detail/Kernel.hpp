#pragma once

#include <any>
#include <cstdint>
#include <exception>

#include "engine/Simulation.hpp"

namespace cropline::engine::detail {

// The simulation's plumbing, for awaiters, resources and events only: models never call it.
// SimGrid keeps the same split between what a model calls (the public Simulation) and what
// its activities call (the kernel).
class Kernel {
 public:
  // Resumes `p` at `at`: its outcome is decided, only the wake-up is pending.
  static void wake(Simulation& sim, ProcessPromise& p, Time at, int prio = priority::normal) {
    sim.wake(p, at, prio);
  }
  static void wake_now(Simulation& sim, ProcessPromise& p, int prio = priority::normal) {
    sim.wake(p, sim.now(), prio);
  }
  // Schedules the processing of a triggered event.
  static void schedule_event(Simulation& sim, EventState& e, std::int64_t at_ticks, int prio) {
    sim.schedule_event(e, at_ticks, prio);
  }
  // A failure nobody waits for: Simulation::run rethrows it.
  static void report_unhandled(Simulation& sim, std::exception_ptr error) {
    sim.report_unhandled(std::move(error));
  }
  static void interrupt(Simulation& sim, ProcessPromise& p, std::any cause) {
    sim.interrupt(p, std::move(cause));
  }
  static void finish(Simulation& sim, ProcessPromise& p) noexcept { sim.finish(p); }
  static bool tearing_down(const Simulation& sim) { return sim.tearing_down_; }
  // For tests: the pending entries are renumbered whenever the next sequence reaches `limit`
  // (at most the entries' 26 bits), so that a short run renumbers often.
  static void limit_sequence(Simulation& sim, std::uint64_t limit) { sim.seq_limit_ = limit; }
  static std::uint64_t sequence(const Simulation& sim) { return sim.seq_; }
};

}  // namespace cropline::engine::detail
