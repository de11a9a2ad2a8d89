#include "scenarios/QuantityParser.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "engine/Time.hpp"

namespace cropline::scenarios {
namespace {

struct Unit {
  std::string_view symbol;
  Dimension dimension;
  double to_si;
};

// Angles are held in degrees (see engine/Quantity.hpp).
constexpr double kRad = 180.0 / std::numbers::pi;
constexpr double kRev = 360.0;

constexpr std::array kUnits = {
    Unit{"m", Dimension::length, 1.0},
    Unit{"mm", Dimension::length, 1e-3},
    Unit{"cm", Dimension::length, 1e-2},
    Unit{"km", Dimension::length, 1e3},
    Unit{"s", Dimension::time, 1.0},
    Unit{"ms", Dimension::time, 1e-3},
    Unit{"min", Dimension::time, 60.0},
    Unit{"h", Dimension::time, 3600.0},
    Unit{"d", Dimension::time, 86400.0},
    Unit{"m/s", Dimension::speed, 1.0},
    Unit{"mm/s", Dimension::speed, 1e-3},
    Unit{"m/min", Dimension::speed, 1.0 / 60},
    Unit{"km/h", Dimension::speed, 1.0 / 3.6},
    Unit{"m/s^2", Dimension::acceleration, 1.0},
    Unit{"mm/s^2", Dimension::acceleration, 1e-3},
    Unit{"m/s^3", Dimension::jerk, 1.0},
    Unit{"mm/s^3", Dimension::jerk, 1e-3},
    Unit{"deg", Dimension::angle, 1.0},
    Unit{"rad", Dimension::angle, kRad},
    Unit{"deg/s", Dimension::angular_speed, 1.0},
    Unit{"rad/s", Dimension::angular_speed, kRad},
    Unit{"r/min", Dimension::angular_speed, kRev / 60},
    Unit{"rpm", Dimension::angular_speed, kRev / 60},
    Unit{"deg/s^2", Dimension::angular_acceleration, 1.0},
    Unit{"rad/s^2", Dimension::angular_acceleration, kRad},
    Unit{"/s", Dimension::frequency, 1.0},
    Unit{"/min", Dimension::frequency, 1.0 / 60},
    Unit{"/h", Dimension::frequency, 1.0 / 3600},
    Unit{"Hz", Dimension::frequency, 1.0},
    Unit{"N", Dimension::force, 1.0},
    Unit{"kg", Dimension::mass, 1.0},
    Unit{"g", Dimension::mass, 1e-3},
    Unit{"%", Dimension::ratio, 0.01},
};

const Unit* find_unit(std::string_view symbol) {
  for (const Unit& u : kUnits) {
    if (u.symbol == symbol) return &u;
  }
  return nullptr;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

std::string_view dimension_name(Dimension d) {
  switch (d) {
    case Dimension::length:
      return "a length";
    case Dimension::time:
      return "a time";
    case Dimension::speed:
      return "a speed";
    case Dimension::acceleration:
      return "an acceleration";
    case Dimension::jerk:
      return "a jerk";
    case Dimension::angle:
      return "an angle";
    case Dimension::angular_speed:
      return "an angular speed";
    case Dimension::angular_acceleration:
      return "an angular acceleration";
    case Dimension::frequency:
      return "a frequency";
    case Dimension::force:
      return "a force";
    case Dimension::mass:
      return "a mass";
    case Dimension::ratio:
      return "a ratio";
  }
  return "a quantity";
}

std::string_view dimension_example(Dimension d) {
  switch (d) {
    case Dimension::length:
      return "100 mm";
    case Dimension::time:
      return "2.5 s";
    case Dimension::speed:
      return "0.5 m/s";
    case Dimension::acceleration:
      return "2 m/s^2";
    case Dimension::jerk:
      return "20 m/s^3";
    case Dimension::angle:
      return "30 deg";
    case Dimension::angular_speed:
      return "40 deg/s";
    case Dimension::angular_acceleration:
      return "400 deg/s^2";
    case Dimension::frequency:
      return "15 /min";
    case Dimension::force:
      return "1.2 N";
    case Dimension::mass:
      return "65 g";
    case Dimension::ratio:
      return "95 %";
  }
  return "";
}

std::optional<Dimension> QuantityParser::dimension_of_unit(std::string_view unit) {
  if (const Unit* u = find_unit(unit)) return u->dimension;
  return std::nullopt;
}

std::string QuantityParser::units_for(Dimension d) {
  std::string out;
  for (const Unit& u : kUnits) {
    if (u.dimension != d) continue;
    if (!out.empty()) out += ", ";
    out += u.symbol;
  }
  return out;
}

std::optional<double> QuantityParser::parse(std::string_view text, Dimension expected,
                                            std::string& error) {
  const std::string_view s = trim(text);
  double value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end == s.data()) {
    error = fmt::format("expected {} such as \"{}\", found \"{}\"", dimension_name(expected),
                        dimension_example(expected), text);
    return std::nullopt;
  }
  if (!std::isfinite(value)) {
    error = fmt::format("expected a finite number in \"{}\"", text);
    return std::nullopt;
  }
  const std::string_view unit = trim(s.substr(static_cast<std::size_t>(end - s.data())));
  if (unit.empty()) {
    if (expected == Dimension::ratio) return value;
    error = fmt::format("expected {} with a unit, such as \"{}\", found the bare number \"{}\"",
                        dimension_name(expected), dimension_example(expected), text);
    return std::nullopt;
  }
  const Unit* u = find_unit(unit);
  if (u == nullptr) {
    error = fmt::format("unknown unit '{}' in \"{}\"; units for {}: {}", unit, text,
                        dimension_name(expected), units_for(expected));
    return std::nullopt;
  }
  if (u->dimension != expected) {
    error = fmt::format("expected {} such as \"{}\", found \"{}\", which is {}",
                        dimension_name(expected), dimension_example(expected), text,
                        dimension_name(u->dimension));
    return std::nullopt;
  }
  return value * u->to_si;
}

std::string QuantityParser::time_problem(double seconds, bool positive) {
  constexpr double kRangeSeconds =
      engine::Time::kRangeTicks / static_cast<double>(engine::Time::kTicksPerSecond);
  if (!(std::abs(seconds) < kRangeSeconds)) {
    return "is beyond the longest time cropline represents (about 292 years)";
  }
  if (positive && seconds * static_cast<double>(engine::Time::kTicksPerSecond) < 0.5) {
    return "is shorter than the kernel's tick of 1 ns";
  }
  return {};
}

}  // namespace cropline::scenarios
