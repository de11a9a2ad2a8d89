#pragma once

#include <any>
#include <coroutine>
#include <cstdint>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "engine/EventState.hpp"
#include "engine/detail/Arena.hpp"
#include "engine/detail/IntrusiveList.hpp"

namespace cropline::engine {

class Simulation;
class Process;

namespace detail {

enum class ProcessState : std::uint8_t {
  created,   // constructed, not started
  resuming,  // a wake-up is scheduled whose outcome is decided (start, grant, hand-over)
  running,   // executing now
  waiting,   // suspended in a wait that an interrupt cancels
  finished,
};

// How an interrupt cancels the wait a process is in (leaves a queue, stops waiting for an
// event). Set by the awaiter when it suspends.
struct WaitHook {
  void (*cancel)(void*) = nullptr;
  void* ctx = nullptr;
};

// Promise of a cropline process. The frame lives while the process runs, while a Process
// handle refers to it, and while an entry in the event list still points at it.
class ProcessPromise : public IntrusiveListNode {
 public:
  using Handle = std::coroutine_handle<ProcessPromise>;

  Process get_return_object() noexcept;
  std::suspend_always initial_suspend() noexcept { return {}; }
  struct FinalAwaiter {
    bool await_ready() noexcept { return false; }
    void await_suspend(Handle h) noexcept;
    void await_resume() noexcept {}
  };
  FinalAwaiter final_suspend() noexcept { return {}; }
  void return_void() noexcept {}
  void unhandled_exception() noexcept { error_ = std::current_exception(); }

  static void* operator new(std::size_t bytes) { return Arena::allocate(bytes); }
  static void operator delete(void* frame, std::size_t bytes) noexcept {
    Arena::deallocate(frame, bytes);
  }

  Handle handle() { return Handle::from_promise(*this); }

  // Awaiter protocol. An awaiter that is about to suspend first asks whether an interrupt is
  // queued (then it does not suspend and throws it from await_resume); otherwise it declares
  // the wait with the hook that cancels it.
  bool interrupt_pending() const { return interrupts_queued_; }
  void begin_wait(WaitHook hook) {
    state_ = ProcessState::waiting;
    hook_ = hook;
  }
  [[noreturn]] void throw_interrupt();
  // The wait is over and its outcome decided; the process resumes at a wake-up already
  // scheduled. An interrupt arriving now is kept for the next wait.
  void end_wait() { state_ = ProcessState::resuming; }

  Simulation& sim() const { return *sim_; }
  const std::string& name() const { return extra_ ? extra_->name : kUnnamed; }
  ProcessState state() const { return state_; }

 private:
  friend class cropline::engine::Simulation;
  friend class cropline::engine::Process;

  void destroy_if_unreferenced();
  void release_completion();

  // What a process seldom needs, kept out of its frame. The coroutine's locals follow the
  // promise, so a small promise puts them nearer the frame's hot words (resume point, wake
  // order, state, wait hook): fewer cache lines for a resume, and a smaller frame. Made at a
  // named start, at the first interrupt or when the completion event is first asked for.
  struct Extra {
    std::string name;
    std::vector<std::any> interrupts;  // queued, oldest first
    EventState* completion = nullptr;  // made when asked for
  };
  Extra& extra() {
    if (!extra_) extra_ = std::make_unique<Extra>();
    return *extra_;
  }
  EventState* completion() const { return extra_ ? extra_->completion : nullptr; }
  void queue_interrupt(std::any cause) {
    extra().interrupts.push_back(std::move(cause));
    interrupts_queued_ = true;
  }
  static const std::string kUnnamed;

  Simulation* sim_ = nullptr;
  std::uint64_t wake_order_ = 0;
  std::uint32_t handles_ = 0;
  std::uint32_t pending_wakes_ = 0;
  ProcessState state_ = ProcessState::created;
  bool interrupts_queued_ = false;  // whether extra_->interrupts has any, asked at every wait
  WaitHook hook_;
  std::unique_ptr<Extra> extra_;
  std::exception_ptr error_;
  // The one process that waits for this one to finish, when it waits by co_await alone.
  ProcessPromise* joiner_ = nullptr;
};

}  // namespace detail

}  // namespace cropline::engine
