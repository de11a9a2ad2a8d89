#pragma once

#include <cmath>
#include <compare>
#include <concepts>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace cropline::engine {

// Simulated time, as a point or a duration, held as a whole number of nanoseconds.
// Integer ticks make every sum exact and associative, so a run does not depend on the
// order in which durations happen to be added; 2^63 ns is about 292 years of horizon.
class Time {
 public:
  using rep = std::int64_t;
  static constexpr rep kTicksPerSecond = 1'000'000'000;

  constexpr Time() = default;

  static constexpr Time from_ticks(rep ticks) { return Time(ticks); }

  // Ticks a time from seconds may reach, just under 2^63.
  static constexpr double kRangeTicks = 9.2e18;

  // Rounds to the nearest nanosecond. Throws std::domain_error for NaN and for values outside
  // the representable range, so that a bad draw never becomes a silently wrapped time.
  static Time seconds(double s) {
    const double ticks = s * static_cast<double>(kTicksPerSecond);
    if (std::isnan(ticks) || std::abs(ticks) >= kRangeTicks) {
      throw std::domain_error(fmt::format(
          "a time of {:.6g} s is beyond the clock's range of 2^63 ns (about 292 years)", s));
    }
    return Time(round_half_away(ticks));
  }
  // A drawn duration: as seconds(), but one past the clock's range is its end, max(), as a
  // sum past it is (a heavy tail's rare draw from a mean within the range). NaN still throws.
  static Time drawn_seconds(double s) {
    const double ticks = s * static_cast<double>(kTicksPerSecond);
    if (ticks >= kRangeTicks) [[unlikely]]
      return max();
    return seconds(s);
  }
  static Time minutes(double m) { return seconds(m * 60.0); }
  static Time hours(double h) { return seconds(h * 3600.0); }

  static constexpr Time zero() { return Time(0); }
  static constexpr Time max() { return Time(std::numeric_limits<rep>::max()); }

  constexpr rep ticks() const { return ticks_; }
  constexpr double to_seconds() const {
    return static_cast<double>(ticks_) / static_cast<double>(kTicksPerSecond);
  }
  constexpr bool is_max() const { return ticks_ == std::numeric_limits<rep>::max(); }

  constexpr auto operator<=>(const Time&) const = default;

  // A sum past the clock's range is its end, max() (or its start, for a negative one): each
  // duration is below 2^63 ns, but a time and a duration, or a few durations, need not be.
  // No run reaches max(), so an event due there never runs, where a wrapped sum would have
  // put it in the past.
  constexpr Time operator+(Time o) const { return Time(saturating_add(ticks_, o.ticks_)); }
  constexpr Time operator-(Time o) const { return Time(ticks_ - o.ticks_); }
  constexpr Time operator-() const { return Time(-ticks_); }
  constexpr Time& operator+=(Time o) {
    ticks_ = saturating_add(ticks_, o.ticks_);
    return *this;
  }
  constexpr Time& operator-=(Time o) {
    ticks_ -= o.ticks_;
    return *this;
  }
  // As a sum, a product past the clock's range is its end (or its start).
  template <std::integral I>
  constexpr Time operator*(I k) const {
    rep product = 0;
    if (__builtin_mul_overflow(ticks_, static_cast<rep>(k), &product)) [[unlikely]] {
      return Time((ticks_ > 0) == (static_cast<rep>(k) > 0) ? std::numeric_limits<rep>::max()
                                                            : std::numeric_limits<rep>::min());
    }
    return Time(product);
  }
  template <std::floating_point F>
  Time operator*(F k) const {
    return seconds(to_seconds() * static_cast<double>(k));
  }
  // Ratio of two durations, e.g. busy time over elapsed time.
  constexpr double operator/(Time o) const {
    return static_cast<double>(ticks_) / static_cast<double>(o.ticks_);
  }

  // "2.5 s", "1 s", "0.000000001 s": exact, with trailing zeros dropped.
  std::string to_string() const;

 private:
  // std::llround's rounding (halves away from zero), inline: the library call was 3 % of a
  // farm's run. Exact for |x| < 9.2e18: below 2^53 the truncation and the fraction are exact,
  // above it every double is an integer. Without a branch: a drawn time's fraction is random,
  // so a branch on it was mispredicted every other draw.
  static constexpr rep round_half_away(double x) {
    const rep r = static_cast<rep>(x);
    const double fraction = x - static_cast<double>(r);
    return r + static_cast<rep>(fraction >= 0.5) - static_cast<rep>(fraction <= -0.5);
  }

  static constexpr rep saturating_add(rep a, rep b) {
    rep sum = 0;
    if (__builtin_add_overflow(a, b, &sum)) [[unlikely]] {
      return b > 0 ? std::numeric_limits<rep>::max() : std::numeric_limits<rep>::min();
    }
    return sum;
  }

  constexpr explicit Time(rep ticks) : ticks_(ticks) {}
  rep ticks_ = 0;
};

// Outside `literals`: a `using namespace literals` must bring in the literals only.
namespace detail {
constexpr Time::rep round_ticks(long double v, long double scale) {
  const long double t = v * scale;
  return static_cast<Time::rep>(t >= 0 ? t + 0.5L : t - 0.5L);
}
}  // namespace detail

namespace literals {

constexpr Time operator""_ns(unsigned long long v) {
  return Time::from_ticks(static_cast<Time::rep>(v));
}
constexpr Time operator""_ms(unsigned long long v) {
  return Time::from_ticks(static_cast<Time::rep>(v) * 1'000'000);
}
constexpr Time operator""_ms(long double v) {
  return Time::from_ticks(detail::round_ticks(v, 1e6L));
}
constexpr Time operator""_s(unsigned long long v) {
  return Time::from_ticks(static_cast<Time::rep>(v) * Time::kTicksPerSecond);
}
constexpr Time operator""_s(long double v) {
  return Time::from_ticks(detail::round_ticks(v, 1e9L));
}
constexpr Time operator""_min(unsigned long long v) {
  return Time::from_ticks(static_cast<Time::rep>(v) * 60 * Time::kTicksPerSecond);
}
constexpr Time operator""_min(long double v) {
  return Time::from_ticks(detail::round_ticks(v, 60e9L));
}
constexpr Time operator""_h(unsigned long long v) {
  return Time::from_ticks(static_cast<Time::rep>(v) * 3600 * Time::kTicksPerSecond);
}
constexpr Time operator""_h(long double v) {
  return Time::from_ticks(detail::round_ticks(v, 3600e9L));
}
}  // namespace literals

}  // namespace cropline::engine

template <>
struct fmt::formatter<cropline::engine::Time> : fmt::formatter<std::string> {
  auto format(const cropline::engine::Time& t, format_context& ctx) const {
    return fmt::formatter<std::string>::format(t.to_string(), ctx);
  }
};
