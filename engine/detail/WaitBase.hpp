#pragma once

#include "engine/Priority.hpp"
#include "engine/detail/ProcessPromise.hpp"

namespace cropline::engine::detail {

// The interrupt-aware wait protocol, written once for every awaiter (a delay, an event, a
// resource, a container, a store), as SimPy's one put/get base serves all its resources:
// - suspend: if an interrupt is already queued the process does not suspend and await_resume
//   throws it; otherwise the awaiter enqueues itself and declares the wait, with
//   `Derived::leave()` as what an interrupt does to cancel it (leave a queue);
// - grant: the wait is over and its outcome decided; the process resumes now, through the
//   event list, and an interrupt arriving meanwhile is kept for its next wait;
// - finish: in await_resume, throws the interrupt that ended the wait, if one did.
class WaitBase {
 public:
  WaitBase() = default;
  WaitBase(const WaitBase&) = delete;
  WaitBase& operator=(const WaitBase&) = delete;

 protected:
  template <class Derived, class Enqueue>
  bool suspend(ProcessPromise::Handle h, Derived* self, Enqueue&& enqueue) {
    promise_ = &h.promise();
    if (promise_->interrupt_pending()) {
      interrupted_ = true;
      return false;
    }
    enqueue();
    promise_->begin_wait({&cancel<Derived>, self});
    return true;
  }
  void finish() const {
    if (interrupted_) promise_->throw_interrupt();
  }
  inline void grant(int prio = priority::normal);  // defined in Simulation.hpp
  // Only a frame destroyed with its simulation ends while still queued; the queue's owner
  // may be gone by then and must not be touched.
  inline bool tearing_down() const;

  ProcessPromise* promise_ = nullptr;
  bool interrupted_ = false;

 private:
  template <class Derived>
  static void cancel(void* self) {
    auto* d = static_cast<Derived*>(self);
    d->interrupted_ = true;
    d->leave();
  }
};

}  // namespace cropline::engine::detail
