#pragma once

#include <any>
#include <coroutine>
#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "engine/Event.hpp"
#include "engine/detail/ProcessPromise.hpp"
#include "engine/detail/WaitBase.hpp"

namespace cropline::engine {

class Simulation;
class Process;

// A process: a C++20 coroutine returning Process, started with Simulation::start. Like a SimPy
// process it is also an event: `co_await other` waits until `other` finishes (starting it
// first if it was never started) and rethrows what escaped it.
//
// A Process is a counted handle to the coroutine frame. Handles must not outlive their
// Simulation: destroying the Simulation destroys every unfinished process.
class [[nodiscard]] Process {
 public:
  using promise_type = detail::ProcessPromise;

  Process() = default;
  explicit Process(promise_type* p) : p_(p) {
    if (p_) ++p_->handles_;
  }
  Process(const Process& o) : Process(o.p_) {}
  Process(Process&& o) noexcept : p_(o.p_) { o.p_ = nullptr; }
  Process& operator=(Process o) noexcept {
    std::swap(p_, o.p_);
    return *this;
  }
  ~Process() { reset(); }

  bool valid() const { return p_ != nullptr; }
  bool started() const { return p_->state_ != detail::ProcessState::created; }
  bool finished() const { return p_->state_ == detail::ProcessState::finished; }
  bool failed() const { return finished() && p_->error_ != nullptr; }
  const std::string& name() const { return p_->name(); }

  // Throws Interrupt(cause) into the process at the point where it waits: a delay is cut short,
  // a resource or store wait is abandoned (the process leaves the queue). When the process
  // has already been granted what it waited for, or has been started but not yet run, the
  // interrupt is delivered at its next wait instead, so that nothing granted is lost.
  void interrupt(std::any cause = {});

  // The event that triggers when the process finishes (fails if it failed).
  Event completion() const;

  // Waits for the process to finish. The first process that waits for it alone is woken
  // directly by its end; others, or waits on its completion event, share that event.
  class JoinAwaiter : detail::WaitBase {
   public:
    explicit JoinAwaiter(promise_type* child) : child_(child) {}
    bool await_ready() const noexcept;
    bool await_suspend(promise_type::Handle h);
    void await_resume();

   private:
    friend class detail::WaitBase;
    void leave() { child_->joiner_ = nullptr; }
    promise_type* child_;
    std::optional<Event::Awaiter> inner_;
  };
  JoinAwaiter operator co_await() const { return JoinAwaiter(p_); }

  promise_type* promise() const { return p_; }

 private:
  void reset();
  promise_type* p_ = nullptr;
};

inline Process detail::ProcessPromise::get_return_object() noexcept {
  return Process(this);
}

}  // namespace cropline::engine
