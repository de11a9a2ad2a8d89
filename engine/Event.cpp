#include "engine/Event.hpp"

#include "engine/Simulation.hpp"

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
  sim_->schedule_event(*this, sim_->now().ticks(), priority::normal);
}

void EventState::fail(std::exception_ptr error) {
  ensure_pending("fail");
  if (!error) throw SimulationError("an event must fail with an exception");
  status_ = Status::triggered;
  error_ = std::move(error);
  sim_->schedule_event(*this, sim_->now().ticks(), priority::normal);
}

void EventState::trigger_at(std::int64_t at_ticks, int priority) {
  ensure_pending("trigger");
  status_ = Status::triggered;
  sim_->schedule_event(*this, at_ticks, priority);
}

void EventState::process() {
  status_ = Status::processed;
  if (error_ && waiters_.empty()) {
    sim_->report_unhandled(error_);
    return;
  }
  // Waiters may leave (interrupts) or finish while others are being told: take them one by one.
  while (EventWaiter* w = waiters_.pop_front()) w->notify(*w, *this);
}

Event::Awaiter::~Awaiter() {
  if (linked()) event_.state()->remove_waiter(*this);
}

bool Event::Awaiter::await_suspend(std::coroutine_handle<detail::ProcessPromise> h) {
  promise_ = &h.promise();
  if (promise_->interrupt_pending()) {
    interrupted_ = true;
    return false;
  }
  event_.state()->add_waiter(*this);
  promise_->begin_wait({&on_cancel, this});
  return true;
}

void Event::Awaiter::await_resume() {
  if (interrupted_) promise_->throw_interrupt();
  if (!event_.ok()) std::rethrow_exception(event_.state()->error());
}

void Event::Awaiter::on_notify(EventWaiter& waiter, EventState& state) {
  auto& self = static_cast<Awaiter&>(waiter);
  self.promise_->end_wait();
  // Wake through the event list, at once: the waiters of one event resume in the order they
  // began waiting, each after the event's processing is complete.
  state.sim().wake_now(*self.promise_, priority::urgent);
}

void Event::Awaiter::on_cancel(void* self) {
  auto* a = static_cast<Awaiter*>(self);
  a->interrupted_ = true;
  if (a->linked()) a->event_.state()->remove_waiter(*a);
}

}  // namespace cropline::engine
