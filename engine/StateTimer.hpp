#pragma once

#include <cstddef>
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
// Durations are kept in exact ticks, so the shares of a window always add up to one.
class StateTimer {
 public:
  StateTimer(std::vector<std::string> names, std::size_t initial, Time start = Time::zero())
      : names_(std::move(names)),
        totals_(names_.size()),
        state_(initial),
        since_(start),
        start_(start) {
    check(initial);
  }

  // Inlined even into large coroutines: cells call it at every change of state.
  [[gnu::always_inline]] void set(Time now, std::size_t state) {
    check(state);
    totals_[state_] += now - since_;
    since_ = now;
    if (traced_ != nullptr) [[unlikely]]
      mark(now, state);
    state_ = state;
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
  std::size_t state_count() const { return names_.size(); }

  Time time_in(std::size_t state, Time now) const {
    check(state);
    return totals_[state] + (state == state_ ? now - since_ : Time::zero());
  }
  // Share of the window [start, now] spent in `state`; 0 for an empty window.
  double share(std::size_t state, Time now) const {
    const Time span = now - start_;
    return span > Time::zero() ? time_in(state, now) / span : 0.0;
  }

  // Every state's share, in the order of the names.
  std::vector<double> shares(Time now) const {
    std::vector<double> out;
    out.reserve(names_.size());
    for (std::size_t k = 0; k < names_.size(); ++k) out.push_back(share(k, now));
    return out;
  }

  // Starts a new observation window at `now` in the current state.
  void reset(Time now) {
    for (Time& t : totals_) t = Time::zero();
    since_ = start_ = now;
  }

 private:
  void check(std::size_t state) const {
    if (state >= names_.size()) {
      throw std::out_of_range(
          fmt::format("state {} out of range: the timer has {} states", state, names_.size()));
    }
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

  std::vector<std::string> names_;
  std::vector<Time> totals_;
  std::unique_ptr<Traced> traced_;
  std::size_t state_;
  Time since_, start_;
};

}  // namespace cropline::engine
