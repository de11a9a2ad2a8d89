#pragma once

#include <cstdint>
#include <exception>

#include "engine/detail/Arena.hpp"
#include "engine/detail/Assert.hpp"
#include "engine/detail/IntrusiveList.hpp"

namespace cropline::engine {

class Simulation;
class EventState;

// Something that waits for an event to be processed: a process's awaiter or a condition.
struct EventWaiter : detail::IntrusiveListNode {
  using Notify = void (*)(EventWaiter&, EventState&);
  explicit EventWaiter(Notify fn) : notify(fn) {}
  Notify notify;
};

// The shared, reference-counted state behind an Event handle, with SimPy's life cycle:
// pending -> triggered (succeed or fail, which schedules its processing now) -> processed (the
// waiters are told, in the order they started waiting). A failed event that nobody waits for
// when it is processed makes Simulation::run throw, so that no error is silently lost.
class EventState {
 public:
  enum class Status : std::uint8_t { pending, triggered, processed };

  explicit EventState(Simulation& sim) : sim_(&sim) {}
  EventState(const EventState&) = delete;
  EventState& operator=(const EventState&) = delete;
  virtual ~EventState() = default;
  // In the arena, so that the event that processes it can name it by index.
  static void* operator new(std::size_t bytes) { return detail::Arena::allocate(bytes); }
  static void operator delete(void* state, std::size_t bytes) noexcept {
    detail::Arena::deallocate(state, bytes);
  }

  void add_ref() { ++refs_; }
  void release() {
    CROPLINE_ASSERT(refs_ > 0, "an event released more often than referenced");
    if (--refs_ == 0) delete this;
  }

  Status status() const { return status_; }
  bool ok() const { return error_ == nullptr; }
  const std::exception_ptr& error() const { return error_; }
  Simulation& sim() const { return *sim_; }

  // Trigger now; processing (and waking the waiters) follows as an event at the current time.
  void succeed();
  void fail(std::exception_ptr error);
  // Trigger now, to be processed at `at` (a timeout is triggered from its creation).
  void trigger_at(std::int64_t at_ticks, int priority);

  // Marks the event processed at once, with no processing event (for the completion of a
  // process that finished before anybody asked for it).
  void set_processed(std::exception_ptr error) {
    status_ = Status::processed;
    error_ = std::move(error);
  }

  // Called by the simulation when the processing event comes due.
  void process();

  void add_waiter(EventWaiter& w) { waiters_.push_back(w); }
  void remove_waiter(EventWaiter& w) { waiters_.remove(w); }
  bool has_waiters() const { return !waiters_.empty(); }

 private:
  void ensure_pending(const char* action) const;

  Simulation* sim_;
  std::uint32_t refs_ = 0;
  Status status_ = Status::pending;
  std::exception_ptr error_;
  detail::IntrusiveList<EventWaiter> waiters_;
};

}  // namespace cropline::engine
