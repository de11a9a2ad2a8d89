#include "engine/Process.hpp"

#include "engine/Interrupt.hpp"
#include "engine/Simulation.hpp"
#include "engine/detail/Kernel.hpp"

namespace cropline::engine {
namespace detail {

void ProcessPromise::FinalAwaiter::await_suspend(Handle h) noexcept {
  ProcessPromise& p = h.promise();
  Kernel::finish(*p.sim_, p);
  p.destroy_if_unreferenced();
}

const std::string ProcessPromise::kUnnamed;

void ProcessPromise::throw_interrupt() {
  std::vector<std::any>& queued = extra_->interrupts;
  std::any cause = std::move(queued.front());
  queued.erase(queued.begin());
  interrupts_queued_ = !queued.empty();
  throw Interrupt(std::move(cause));
}

void ProcessPromise::release_completion() {
  if (completion() != nullptr) std::exchange(extra_->completion, nullptr)->release();
}

void ProcessPromise::destroy_if_unreferenced() {
  if (handles_ == 0 && pending_wakes_ == 0 && state_ == ProcessState::finished) {
    release_completion();
    handle().destroy();
  }
}

}  // namespace detail

void Process::reset() {
  if (p_ == nullptr) return;
  promise_type* p = std::exchange(p_, nullptr);
  CROPLINE_ASSERT(p->handles_ > 0, "a process handle released twice");
  if (--p->handles_ != 0) return;
  if (p->state_ == detail::ProcessState::created) {
    p->handle().destroy();  // never started: nobody else knows of it
  } else {
    p->destroy_if_unreferenced();
  }
}

void Process::interrupt(std::any cause) {
  if (p_->sim_ == nullptr) {
    throw SimulationError("cannot interrupt a process that has not been started");
  }
  detail::Kernel::interrupt(*p_->sim_, *p_, std::move(cause));
}

Event Process::completion() const {
  if (p_->sim_ == nullptr) {
    throw SimulationError("a process that has not been started has no completion event");
  }
  EventState*& c = p_->extra().completion;
  if (c == nullptr) {
    c = new EventState(*p_->sim_);
    c->add_ref();
    if (p_->state_ == detail::ProcessState::finished) c->set_processed(p_->error_);
  }
  return Event(c);
}

bool Process::JoinAwaiter::await_ready() const noexcept {
  return child_->state() == detail::ProcessState::finished;
}

bool Process::JoinAwaiter::await_suspend(promise_type::Handle h) {
  if (child_->state() == detail::ProcessState::created) {
    h.promise().sim().start(Process(child_));
  }
  if (child_->completion() == nullptr && child_->joiner_ == nullptr) {
    return suspend(h, this, [&] { child_->joiner_ = &h.promise(); });
  }
  inner_.emplace(Process(child_).completion());
  return inner_->await_suspend(h);
}

void Process::JoinAwaiter::await_resume() {
  if (inner_) {
    inner_->await_resume();
    return;
  }
  finish();
  if (child_->error_) std::rethrow_exception(child_->error_);
}

}  // namespace cropline::engine
