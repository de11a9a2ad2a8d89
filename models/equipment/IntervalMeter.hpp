#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "engine/Counter.hpp"
#include "engine/Time.hpp"
#include "engine/TimeWeighted.hpp"

namespace cropline::models {

// A run from its start in equal intervals: each interval's time-average WIP and the items
// completed in it, carried across the warm-up's reset of the flow statistics.
//
// It takes no event of its own. WIP is constant between its changes, and an item is completed
// only with one (the sink's), so the meter hears each change before it is made
// (FlowStats::add_wip) and closes every interval that ended before it on the WIP so far. A run
// read in intervals is then the same run, event for event, as one that is not; only the
// changes at an interval's end count in the interval that ends there.
class IntervalMeter {
 public:
  struct Interval {
    double wip = 0;
    std::uint64_t completed = 0;
  };

  // The run from `start` to `end` in `n` intervals of WIP `wip` and items `completed`.
  IntervalMeter(const engine::TimeWeighted& wip, const engine::Counter& completed,
                engine::Time start, engine::Time end, std::uint32_t n);

  // Before WIP changes at `now`.
  void before_change(engine::Time now) {
    if (now > next_end_) [[unlikely]]
      close_before(now);
  }
  // Before the flow statistics start a new window at `now` (the warm-up's end).
  void before_reset(engine::Time now);
  // The intervals, once the run has reached `end`.
  std::vector<Interval> finish(engine::Time end);

 private:
  // Interval k's end (k = 0 is the start), to the nanosecond, the remainder of the division
  // spread over them.
  engine::Time end_of(std::uint32_t k) const;
  // Closes every interval that ends before `now`.
  void close_before(engine::Time now);
  // The WIP area and the items completed from the start to `t`, no change since the last one
  // being later than `t`.
  std::pair<double, std::uint64_t> so_far(engine::Time t) const;

  const engine::TimeWeighted& wip_;
  const engine::Counter& completed_;
  engine::Time start_, span_;
  std::uint32_t n_;
  engine::Time next_end_;
  double area_ = 0;                                      // before the last reset
  std::uint64_t completed_before_ = 0;                   // before the last reset
  std::vector<std::pair<double, std::uint64_t>> marks_;  // at each interval's end so far
};

}  // namespace cropline::models
