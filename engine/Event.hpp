#pragma once

#include <coroutine>
#include <exception>
#include <utility>

#include "engine/EventState.hpp"
#include "engine/detail/WaitBase.hpp"

namespace cropline::engine {

namespace detail {
class ProcessPromise;
}

// A handle to a one-shot event that processes can wait for (`co_await event`), combine with
// any_of / all_of, or trigger. Copies share one state.
class Event {
 public:
  Event() = default;
  explicit Event(EventState* state) : state_(state) {
    if (state_) state_->add_ref();
  }
  Event(const Event& o) : Event(o.state_) {}
  Event(Event&& o) noexcept : state_(std::exchange(o.state_, nullptr)) {}
  Event& operator=(Event o) noexcept {
    std::swap(state_, o.state_);
    return *this;
  }
  ~Event() {
    if (state_) state_->release();
  }

  bool valid() const { return state_ != nullptr; }
  bool triggered() const { return state_->status() != EventState::Status::pending; }
  bool processed() const { return state_->status() == EventState::Status::processed; }
  bool ok() const { return state_->ok(); }

  void succeed() { state_->succeed(); }
  void fail(std::exception_ptr error) { state_->fail(std::move(error)); }
  template <class E>
  void fail(E error) {
    state_->fail(std::make_exception_ptr(std::move(error)));
  }

  EventState* state() const { return state_; }

  class Awaiter;
  Awaiter operator co_await() const;

 private:
  EventState* state_ = nullptr;
};

}  // namespace cropline::engine

namespace cropline::engine {

// Waits until the event is processed; rethrows the event's error if it failed.
class Event::Awaiter : public EventWaiter, detail::WaitBase {
 public:
  explicit Awaiter(Event event) : EventWaiter(&on_notify), event_(std::move(event)) {}
  Awaiter(const Awaiter&) = delete;
  Awaiter& operator=(const Awaiter&) = delete;
  ~Awaiter();

  bool await_ready() const noexcept { return event_.processed(); }
  bool await_suspend(std::coroutine_handle<detail::ProcessPromise> h);
  void await_resume();

 private:
  friend class detail::WaitBase;
  static void on_notify(EventWaiter& waiter, EventState& state);
  void leave();

  Event event_;
};

inline Event::Awaiter Event::operator co_await() const {
  return Awaiter(*this);
}

}  // namespace cropline::engine
