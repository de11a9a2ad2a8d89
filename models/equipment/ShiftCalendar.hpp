#pragma once

#include <utility>
#include <vector>

#include "engine/Time.hpp"

namespace cropline::models {

// Working hours that repeat every period (a day or a week): windows [start, end) measured
// from the start of the period. Outside them machines are idle: a machine starts an operation
// only inside a window, and finishes the one it is doing when a window closes.
class ShiftCalendar {
 public:
  using Window = std::pair<engine::Time, engine::Time>;

  // Throws std::invalid_argument for empty, overlapping or out-of-period windows.
  ShiftCalendar(engine::Time period, std::vector<Window> windows);

  bool working(engine::Time t) const;
  // The earliest time >= t inside a window.
  engine::Time next_start(engine::Time t) const;
  // The end of the working stretch that contains t, or of the next one (adjacent windows
  // make one stretch); Time::max() for a calendar that is always working.
  engine::Time next_end(engine::Time t) const;
  // Share of the period inside windows.
  double working_share() const;
  engine::Time period() const { return period_; }
  // Working when both are: over the least common multiple of their periods. Throws
  // std::invalid_argument when that period would need more than kMaxWindows windows.
  static ShiftCalendar both(const ShiftCalendar& a, const ShiftCalendar& b);
  // Working except in a planned stop of `duration` every `every`, the first at `from`.
  static ShiftCalendar except_every(engine::Time every, engine::Time duration, engine::Time from);
  static constexpr std::size_t kMaxWindows = 100'000;
  const std::vector<Window>& windows() const { return windows_; }

 private:
  engine::Time period_;
  std::vector<Window> windows_;
};

}  // namespace cropline::models
