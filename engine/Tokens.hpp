#pragma once

#include <cstdint>

#include "engine/Process.hpp"
#include "engine/Simulation.hpp"
#include "engine/detail/IntrusiveList.hpp"
#include "engine/detail/WaitBase.hpp"

namespace cropline::engine {

// A count of tokens, as on a timed event graph's arc: `give()` adds one and never waits,
// `co_await take()` waits for one. Takers are served in arrival order. A Container of
// unbounded capacity does the same with any amounts; this is its whole-token case, with both
// sides inline, for the synchronisations a workcell makes at every operation. It has no name:
// a workcell holds one per counter of its plan's waits, which nothing reports by name, and
// without one they are 32 bytes.
class Tokens {
 public:
  explicit Tokens(std::uint64_t initial = 0) : count_(initial) {}
  Tokens(const Tokens&) = delete;
  Tokens& operator=(const Tokens&) = delete;

  class Awaiter;
  Awaiter take();
  // One more token; the longest-waiting taker, if any, takes it and resumes now.
  inline void give();

  // Tokens held; never more than zero while anyone waits.
  std::uint64_t count() const { return count_; }
  bool awaited() const { return !takers_.empty(); }

 private:
  std::uint64_t count_;
  detail::IntrusiveList<Awaiter> takers_;
};

class Tokens::Awaiter : public detail::IntrusiveListNode, detail::WaitBase {
 public:
  explicit Awaiter(Tokens& t) : t_(t) {}
  Awaiter(const Awaiter&) = delete;
  Awaiter& operator=(const Awaiter&) = delete;
  ~Awaiter() {
    if (linked() && !tearing_down()) t_.takers_.remove(*this);
  }

  bool await_ready() {
    if (t_.count_ == 0) return false;
    --t_.count_;
    return true;
  }
  bool await_suspend(detail::ProcessPromise::Handle h) {
    return suspend(h, this, [&] { t_.takers_.push_back(*this); });
  }
  void await_resume() { finish(); }

 private:
  friend class Tokens;
  friend class detail::WaitBase;
  // An interrupted taker leaves the queue having taken nothing.
  void leave() { t_.takers_.remove(*this); }

  Tokens& t_;
};

inline Tokens::Awaiter Tokens::take() {
  return Awaiter(*this);
}

inline void Tokens::give() {
  if (Awaiter* head = takers_.front()) {
    takers_.remove(*head);
    head->grant();
  } else {
    ++count_;
  }
}

}  // namespace cropline::engine
