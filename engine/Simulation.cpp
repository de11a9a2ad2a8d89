#include "engine/Simulation.hpp"

#include <fmt/format.h>

#include "engine/RunawayError.hpp"

namespace cropline::engine {

Simulation::Simulation(std::uint64_t seed, std::uint64_t replication)
    : seed_(seed), replication_(replication) {
  events_.limit_growth(max_pending_);
}

Simulation::~Simulation() {
  tearing_down_ = true;
  // Release what pending entries hold before the frames go, so no entry outlives its target.
  while (!events_.empty()) {
    const detail::EventEntry e = events_.pop();
    switch (e.kind()) {
      case kProcessTag: {
        auto* p = process_of(e);
        CROPLINE_ASSERT(p->pending_wakes_ > 0, "a wake-up nobody counted");
        --p->pending_wakes_;
        if (p->state_ == detail::ProcessState::finished) p->destroy_if_unreferenced();
        break;
      }
      case kCallbackTag:
        callbacks_.release(static_cast<detail::CallbackPool::Slot*>(target_of(e)));
        break;
      case kJoinTag: {
        auto* p = process_of(e);
        --p->pending_wakes_;
        p->destroy_if_unreferenced();
        break;
      }
      default:
        static_cast<EventState*>(target_of(e))->release();
        break;
    }
  }
  while (detail::ProcessPromise* p = live_.pop_front()) {
    p->state_ = detail::ProcessState::finished;
    p->release_completion();
    p->handle().destroy();
  }
}

void Simulation::check_not_past(Time at) const {
  if (at.ticks() < now_) {
    throw SimulationError(fmt::format("cannot schedule an event at {}: the clock is already at {}",
                                      at, Time::from_ticks(now_)));
  }
}

void Simulation::negative_delay(Time d) {
  throw SimulationError(fmt::format("negative delay {}", d));
}

Event Simulation::event() {
  return Event(new EventState(*this));
}

Event Simulation::timeout(Time d, int prio) {
  check_delay(d);
  Event e(new EventState(*this));
  e.state()->trigger_at((now() + d).ticks(), prio);
  return e;
}

void Simulation::schedule_event(EventState& e, std::int64_t at_ticks, int prio) {
  // An entry names the block the state starts; a state allocated otherwise (or a base that is
  // not at its object's start) would be named wrongly.
  CROPLINE_ASSERT(
      detail::Arena::at(detail::Arena::index_of(&e)) == reinterpret_cast<std::byte*>(&e),
      "an event state that does not start an arena block");
  e.add_ref();
  push(at_ticks, prio, tag(&e, kEventTag));
}

void Simulation::start(const Process& process, std::string name) {
  detail::ProcessPromise* p = process.promise();
  if (p == nullptr) throw SimulationError("cannot start an empty process handle");
  if (p->state_ != detail::ProcessState::created) {
    throw SimulationError(fmt::format("process '{}' has already been started", p->name()));
  }
  p->sim_ = this;
  if (!name.empty()) p->extra().name = std::move(name);
  p->state_ = detail::ProcessState::resuming;
  live_.push_back(*p);
  wake(*p, now(), priority::urgent);
}

// The hook of a wait is read only while the process waits (by an interrupt), so resuming
// leaves it as it is.
[[gnu::always_inline]] inline void Simulation::resume(detail::ProcessPromise& p) {
  p.state_ = detail::ProcessState::running;
  p.handle().resume();
}

// Inlined into the event loop: a call per event is a tenth of a bare event's cost.
[[gnu::always_inline]] inline void Simulation::dispatch(const detail::EventEntry& e) {
  CROPLINE_ASSERT(e.time >= now_, "the clock would run backwards");
  if (e.time == now_) {
    if (++at_instant_ > max_at_one_instant_) [[unlikely]]
      stands_still(e);
  } else {
    at_instant_ = 0;
  }
  now_ = e.time;
  switch (e.kind()) {
    case kProcessTag: {
      auto* p = process_of(e);
      CROPLINE_ASSERT(p->pending_wakes_ > 0, "a wake-up nobody counted");
      --p->pending_wakes_;
      if (p->wake_order_ == e.order && p->state_ != detail::ProcessState::finished) {
        ++processed_;
        resume(*p);
      } else if (p->state_ == detail::ProcessState::finished) {
        p->destroy_if_unreferenced();
      }
      break;
    }
    case kCallbackTag: {
      auto* slot = static_cast<detail::CallbackPool::Slot*>(target_of(e));
      ++processed_;
      struct Release {
        detail::CallbackPool& pool;
        detail::CallbackPool::Slot* slot;
        ~Release() { pool.release(slot); }
      } release{callbacks_, slot};
      slot->invoke(*slot);
      break;
    }
    case kJoinTag: {
      // As an event's processing: the joiner, if it still waits, resumes next (urgently).
      auto* child = process_of(e);
      ++processed_;
      --child->pending_wakes_;
      if (detail::ProcessPromise* joiner = std::exchange(child->joiner_, nullptr)) {
        joiner->end_wait();
        wake(*joiner, now(), priority::urgent);
      }
      child->destroy_if_unreferenced();
      break;
    }
    default: {
      auto* state = static_cast<EventState*>(target_of(e));
      ++processed_;
      struct Release {
        EventState* s;
        ~Release() { s->release(); }
      } release{state};
      state->process();
      break;
    }
  }
}

void Simulation::run() {
  run_until(Time::max());
}

void Simulation::stop() {
  stop_ = true;
  attention_ = true;
  run_end_ = kNoRunOn;
}

bool Simulation::attend() {
  attention_ = false;
  if (unhandled_) std::rethrow_exception(std::exchange(unhandled_, nullptr));
  return std::exchange(stop_, false);
}

void Simulation::run_until(Time end) {
  const std::int64_t end_ticks = end.ticks();
  stop_ = false;  // a stop asked for outside a run is not this run's
  attention_ = unhandled_ != nullptr;
  // An error waiting from before the run is rethrown at its first event. No guard resets
  // run_end_ when an exception leaves the loop: processes run only here and in step(), and
  // each sets it first.
  run_end_ = attention_ ? kNoRunOn : end_ticks;
  while (!events_.empty() && events_.top().time < end_ticks) {
    const detail::EventEntry e = events_.pop();
    // With many events pending, what the next one runs (a callback's slot, a process's frame)
    // was last touched many events ago and has left the first-level cache: fetch it while
    // this one runs. PHOLD with 1000 pending runs 3 % faster for it; a small line, whose
    // targets stay in the cache, pays no more than this test.
    events_.prefetch_next(kPrefetchAbove);
    dispatch(e);
    if (attention_) [[unlikely]] {
      if (attend()) return;
    }
  }
  run_end_ = kNoRunOn;
  if (!end.is_max() && now_ < end_ticks) now_ = end_ticks;
}

bool Simulation::step() {
  run_end_ = kNoRunOn;  // one event a step: a delay is not taken at once
  if (events_.empty()) return false;
  dispatch(events_.pop());
  if (attention_) [[unlikely]]
    (void)attend();
  return true;
}

void Simulation::flooded() const {
  throw RunawayError(fmt::format(
      "{} events are pending at once at {}: something schedules events faster than they run "
      "(cropline stops a run at {})",
      events_.size(), Time::from_ticks(now_), max_pending_));
}

void Simulation::too_many_pending(std::size_t pending) {
  throw SimulationError(
      fmt::format("a limit of {} pending events is above the most the kernel can hold, {}", pending,
                  kMaxPendingLimit));
}

void Simulation::renumber() {
  events_.renumber([this](std::vector<detail::EventEntry>& all) {
    // Which entries are the current wake-up of their process, decided before anything
    // changes. A process's other entries are stale; its wake order is first set to one that no
    // entry has, so that no stale entry's new order can match it.
    std::vector<bool> current(all.size());
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (all[i].kind() != kProcessTag) continue;
      detail::ProcessPromise* p = process_of(all[i]);
      current[i] = p->wake_order_ == all[i].order;
    }
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (all[i].kind() == kProcessTag) process_of(all[i])->wake_order_ = kNoWake;
      all[i].order = (all[i].order & ~detail::EventEntry::kSequenceMask) |
                     (std::uint64_t(i) << detail::EventEntry::kTargetBits);
    }
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (current[i]) process_of(all[i])->wake_order_ = all[i].order;
    }
    seq_ = all.size();
  });
}

void Simulation::stands_still(const detail::EventEntry& e) const {
  std::string who;
  if (e.kind() == kProcessTag) {
    const auto* p = process_of(e);
    if (!p->name().empty()) who = fmt::format(" (process '{}' among them)", p->name());
  }
  throw RunawayError(fmt::format(
      "time stands still at {}: {} events ran without the clock advancing{}; a duration that "
      "rounds to zero, or a loop of components handing items on in no time?",
      Time::from_ticks(now_), at_instant_, who));
}

void Simulation::report_unhandled(std::exception_ptr error) {
  if (!unhandled_) unhandled_ = std::move(error);
  attention_ = true;
  run_end_ = kNoRunOn;
}

void Simulation::interrupt(detail::ProcessPromise& p, std::any cause) {
  // Named only for an error: a breakdown interrupts often, and the name may need an allocation.
  const auto who = [&p] {
    return p.name().empty() ? std::string("unnamed") : "'" + p.name() + "'";
  };
  switch (p.state_) {
    case detail::ProcessState::created:
      throw SimulationError(
          fmt::format("cannot interrupt process {}: it has not been started", who()));
    case detail::ProcessState::finished:
      throw SimulationError(fmt::format("cannot interrupt process {}: it has finished", who()));
    case detail::ProcessState::running:
      throw SimulationError(fmt::format("process {} cannot interrupt itself", who()));
    case detail::ProcessState::resuming:
      p.queue_interrupt(std::move(cause));
      break;
    case detail::ProcessState::waiting: {
      p.queue_interrupt(std::move(cause));
      const detail::WaitHook hook = p.hook_;
      p.end_wait();
      if (hook.cancel) hook.cancel(hook.ctx);
      wake(p, now(), priority::urgent);
      break;
    }
  }
}

void Simulation::finish(detail::ProcessPromise& p) noexcept {
  p.state_ = detail::ProcessState::finished;
  live_.remove(p);
  EventState* c = p.completion();
  const bool joined = p.joiner_ != nullptr;
  if (joined) {
    // The joiner receives the error, if any, when it resumes.
    push(now_, priority::normal, tag(&p, kJoinTag));
    ++p.pending_wakes_;
  }
  if (c && c->status() == EventState::Status::pending) {
    if (p.error_) {
      c->fail(p.error_);
    } else {
      c->succeed();
    }
  } else if (p.error_ && !joined) {
    report_unhandled(p.error_);
  }
}

}  // namespace cropline::engine

namespace cropline::engine {

RandomStream Simulation::random_stream(std::string_view name) {
  if (!stream_names_.emplace(name).second) {
    throw SimulationError(
        fmt::format("random stream '{}' is already taken in this simulation", name));
  }
  return RandomStream(seed_, replication_, name);
}

}  // namespace cropline::engine
