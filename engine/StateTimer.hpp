#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "engine/Time.hpp"
#include "engine/Trace.hpp"

namespace cropline::engine {

// Time a component spends in each of its states (busy, blocked, starved, failed, idle).
// Durations are kept in exact ticks, so the shares of a window always add up to one. A timer
// starts a cache line, so that what a change of state touches is that one line.
class alignas(64) StateTimer {
 public:
  StateTimer(std::vector<std::string> names, std::size_t initial, Time start = Time::zero())
      : count_(static_cast<std::uint32_t>(names.size())),
        since_(start),
        names_(std::move(names)),
        more_(names_.size() > kInline ? names_.size() - kInline : 0),
        start_(start) {
    check(initial);
    state_ = static_cast<std::uint32_t>(initial);
  }

  // Inlined even into large coroutines: cells call it at every change of state.
  [[gnu::always_inline]] void set(Time now, std::size_t state) {
    check(state);
    total(state_) += now - since_;
    since_ = now;
    if (traced_ != nullptr) [[unlikely]]
      mark(now, state);
    state_ = static_cast<std::uint32_t>(state);
  }

  // Records each change of state in `trace` from now on, as an instant "state NAME" of
  // `resource`, starting with the current state.
  void trace_as(Trace* trace, std::string resource, Time now) {
    if (trace == nullptr) {
      traced_.reset();
      return;
    }
    traced_ = std::make_unique<Traced>(Traced{trace, std::move(resource)});
    mark(now, state_, true);
  }

  std::size_t current() const { return state_; }
  const std::vector<std::string>& names() const { return names_; }
  std::size_t state_count() const { return count_; }

  Time time_in(std::size_t state, Time now) const {
    check(state);
    return total(state) + (state == state_ ? now - since_ : Time::zero());
  }
  // Share of the window [start, now] spent in `state`; 0 for an empty window.
  double share(std::size_t state, Time now) const {
    const Time span = now - start_;
    return span > Time::zero() ? time_in(state, now) / span : 0.0;
  }

  // Every state's share, in the order of the names.
  std::vector<double> shares(Time now) const {
    std::vector<double> out;
    out.reserve(count_);
    for (std::size_t k = 0; k < count_; ++k) out.push_back(share(k, now));
    return out;
  }

  // Starts a new observation window at `now` in the current state.
  void reset(Time now) {
    inline_.fill(Time::zero());
    for (Time& t : more_) t = Time::zero();
    since_ = start_ = now;
  }

 private:
  void check(std::size_t state) const {
    if (state >= count_) [[unlikely]] {
      throw std::out_of_range(
          fmt::format("state {} out of range: the timer has {} states", state, count_));
    }
  }
  Time& total(std::size_t state) {
    return state < kInline ? inline_[state] : more_[state - kInline];
  }
  const Time& total(std::size_t state) const {
    return state < kInline ? inline_[state] : more_[state - kInline];
  }

  // Kept apart, so that a timer that is not traced stays small.
  struct Traced {
    Trace* trace;
    std::string resource;
  };

  // A change of state (from state_ to `state`), or the state tracing starts in.
  [[gnu::noinline]] void mark(Time now, std::size_t state, bool always = false) {
    if (state == state_ && !always) return;
    traced_->trace->record(now, now, traced_->resource, "state " + names_[state], 0);
  }

  // What a change of state reads and writes, in the first 64 bytes: a cell's resources change
  // state at every operation, and their timers, far apart in memory, have left the cache by
  // then. So the totals of the first five states (a machine's) are kept here, not on the heap.
  static constexpr std::size_t kInline = 5;
  std::uint32_t state_ = 0;
  std::uint32_t count_;
  Time since_;
  std::unique_ptr<Traced> traced_;
  std::array<Time, kInline> inline_{};
  std::vector<std::string> names_;
  std::vector<Time> more_;  // the totals of states beyond the first kInline
  Time start_;
};

}  // namespace cropline::engine
