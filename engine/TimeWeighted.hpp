#pragma once

#include <limits>

#include "engine/Time.hpp"

namespace cropline::engine {

// The time average of a piecewise-constant quantity (work in process, queue length, units
// busy): the integral of the level over time, divided by the time observed.
class TimeWeighted {
 public:
  explicit TimeWeighted(Time start = Time::zero(), double initial = 0.0)
      : start_(start), last_(start), value_(initial), max_(initial) {}

  void set(Time now, double value) {
    area_ += value_ * (now - last_).to_seconds();
    last_ = now;
    value_ = value;
    if (value > max_) max_ = value;
  }
  void add(Time now, double delta) { set(now, value_ + delta); }

  double current() const { return value_; }
  double max() const { return max_; }
  // Mean level over [start, now]; the current level for an empty window.
  double mean(Time now) const {
    const double span = (now - start_).to_seconds();
    if (span <= 0) return value_;
    return (area_ + value_ * (now - last_).to_seconds()) / span;
  }
  Time start() const { return start_; }

  // Starts a new observation window at `now`, keeping the current level.
  void reset(Time now) {
    start_ = last_ = now;
    area_ = 0;
    max_ = value_;
  }

 private:
  Time start_, last_;
  double value_;
  double area_ = 0;
  double max_;
};

}  // namespace cropline::engine
