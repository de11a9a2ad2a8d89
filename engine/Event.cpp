#include "engine/Event.hpp"

#include "engine/Simulation.hpp"
#include "engine/detail/Kernel.hpp"

namespace cropline::engine {

void EventState::ensure_pending(const char* action) const {
  if (status_ != Status::pending) {
    throw SimulationError(
        fmt::format("cannot {} an event that has already been triggered", action));
  }
}

void EventState::succeed() {
  ensure_pending("succeed");
  status_ = Status::triggered;
  detail::Kernel::schedule_event(*sim_, *this, sim_->now().ticks(), priority::normal);
}

void EventState::fail(std::exception_ptr error) {
  ensure_pending("fail");
  if (!error) throw SimulationError("an event must fail with an exception");
  status_ = Status::triggered;
  error_ = std::move(error);
  detail::Kernel::schedule_event(*sim_, *this, sim_->now().ticks(), priority::normal);
}

void EventState::trigger_at(std::int64_t at_ticks, int priority) {
  ensure_pending("trigger");
  status_ = Status::triggered;
  detail::Kernel::schedule_event(*sim_, *this, at_ticks, priority);
}

void EventState::process() {
  status_ = Status::processed;
  if (error_ && waiters_.empty()) {
    detail::Kernel::report_unhandled(*sim_, error_);
    return;
  }
  // Waiters may leave (interrupts) or finish while others are being told: take them one by one.
  while (EventWaiter* w = waiters_.pop_front()) w->notify(*w, *this);
}

Event::Awaiter::~Awaiter() {
  if (linked()) event_.state()->remove_waiter(*this);
}

bool Event::Awaiter::await_suspend(std::coroutine_handle<detail::ProcessPromise> h) {
  return suspend(h, this, [&] { event_.state()->add_waiter(*this); });
}

void Event::Awaiter::await_resume() {
  finish();
  if (!event_.ok()) std::rethrow_exception(event_.state()->error());
}

void Event::Awaiter::on_notify(EventWaiter& waiter, EventState&) {
  // Wake through the event list, at once: the waiters of one event resume in the order they
  // began waiting, each after the event's processing is complete.
  static_cast<Awaiter&>(waiter).grant(priority::urgent);
}

void Event::Awaiter::leave() {
  if (linked()) event_.state()->remove_waiter(*this);
}

}  // namespace cropline::engine
