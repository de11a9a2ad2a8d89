#include "models/equipment/ShiftCalendar.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

namespace cropline::models {

using engine::Time;

ShiftCalendar::ShiftCalendar(Time period, std::vector<Window> windows)
    : period_(period), windows_(std::move(windows)) {
  if (!(period_ > Time::zero())) throw std::invalid_argument("a shift period must be positive");
  if (windows_.empty()) throw std::invalid_argument("a shift calendar needs at least one window");
  std::sort(windows_.begin(), windows_.end());
  for (std::size_t i = 0; i < windows_.size(); ++i) {
    const auto& [s, e] = windows_[i];
    if (s < Time::zero() || e > period_ || !(s < e)) {
      throw std::invalid_argument(
          fmt::format("shift window {} .. {} does not lie within the period of {}", s, e, period_));
    }
    if (i > 0 && s < windows_[i - 1].second) {
      throw std::invalid_argument(fmt::format("shift windows {} .. {} and {} .. {} overlap",
                                              windows_[i - 1].first, windows_[i - 1].second, s, e));
    }
  }
}

bool ShiftCalendar::working(Time t) const {
  return next_start(t) == t;
}

Time ShiftCalendar::next_start(Time t) const {
  const Time::rep p = period_.ticks();
  const Time::rep cycle = t.ticks() >= 0 ? t.ticks() / p : (t.ticks() - p + 1) / p;
  const Time base = Time::from_ticks(cycle * p);
  const Time phase = t - base;
  for (const auto& [s, e] : windows_) {
    if (phase < e) return phase >= s ? t : base + s;
  }
  return base + period_ + windows_.front().first;
}

Time ShiftCalendar::next_end(Time t) const {
  if (working_share() >= 1.0) return Time::max();  // always working: no stretch ends
  Time at = next_start(t);
  for (;;) {
    const Time::rep p = period_.ticks();
    const Time::rep cycle = at.ticks() >= 0 ? at.ticks() / p : (at.ticks() - p + 1) / p;
    const Time base = Time::from_ticks(cycle * p);
    const Time phase = at - base;
    Time end = at;
    for (const auto& [s, e] : windows_) {
      if (s <= phase && phase < e) end = base + e;
    }
    if (!working(end)) return end;
    at = end;  // the next window starts where this one ends
  }
}

double ShiftCalendar::working_share() const {
  Time total;
  for (const auto& [s, e] : windows_) total += e - s;
  return total / period_;
}

}  // namespace cropline::models
