#include "models/equipment/ShiftCalendar.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>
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

ShiftCalendar ShiftCalendar::both(const ShiftCalendar& a, const ShiftCalendar& b) {
  const Time::rep pa = a.period_.ticks(), pb = b.period_.ticks();
  const Time::rep g = std::gcd(pa, pb);
  const Time::rep la = pb / g;  // repeats of a in the common period
  const Time::rep lb = pa / g;
  if (la > Time::rep(kMaxWindows) || lb > Time::rep(kMaxWindows) ||
      (std::uint64_t(la) * a.windows_.size() + std::uint64_t(lb) * b.windows_.size()) >
          kMaxWindows) {
    throw std::invalid_argument(fmt::format(
        "calendars of periods {} and {} repeat together only every {} periods of the first, "
        "more windows than the {} cropline follows",
        a.period_, b.period_, la, kMaxWindows));
  }
  const Time::rep p = pa * la;
  auto unrolled = [p](const ShiftCalendar& c) {
    std::vector<Window> out;
    for (Time::rep base = 0; base < p; base += c.period_.ticks()) {
      for (const auto& [s, e] : c.windows_) {
        out.emplace_back(Time::from_ticks(base) + s, Time::from_ticks(base) + e);
      }
    }
    return out;
  };
  const std::vector<Window> wa = unrolled(a), wb = unrolled(b);
  std::vector<Window> out;
  for (std::size_t i = 0, j = 0; i < wa.size() && j < wb.size();) {
    const Time s = std::max(wa[i].first, wb[j].first);
    const Time e = std::min(wa[i].second, wb[j].second);
    if (s < e) out.emplace_back(s, e);
    if (wa[i].second < wb[j].second) {
      ++i;
    } else {
      ++j;
    }
  }
  if (out.empty()) {
    throw std::invalid_argument(fmt::format(
        "the calendars of periods {} and {} never work at the same time", a.period_, b.period_));
  }
  return ShiftCalendar(Time::from_ticks(p), std::move(out));
}

ShiftCalendar ShiftCalendar::except_every(Time every, Time duration, Time from) {
  if (!(duration > Time::zero()) || !(duration < every) || from < Time::zero() || !(from < every)) {
    throw std::invalid_argument(fmt::format(
        "a planned stop of {} every {} from {} needs 0 < duration < every and 0 <= from < every",
        duration, every, from));
  }
  std::vector<Window> w;
  const Time end = from + duration;
  if (end <= every) {
    if (from > Time::zero()) w.emplace_back(Time::zero(), from);
    if (end < every) w.emplace_back(end, every);
  } else {
    w.emplace_back(end - every, from);
  }
  return ShiftCalendar(every, std::move(w));
}

double ShiftCalendar::working_share() const {
  Time total;
  for (const auto& [s, e] : windows_) total += e - s;
  return total / period_;
}

}  // namespace cropline::models
