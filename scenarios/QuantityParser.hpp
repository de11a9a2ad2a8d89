#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "scenarios/Dimension.hpp"

namespace cropline::scenarios {

// A number with a unit, as written in a scenario ("100 mm", "3.4 m/s", "40 deg/s", "15 /min"),
// converted once to its canonical unit (SI; degrees for angles, see engine/Quantity.hpp).
class QuantityParser {
 public:
  // Parses `text` as a quantity of dimension `expected`. On failure returns nullopt and sets
  // `error` to a sentence saying what was expected and what was found.
  static std::optional<double> parse(std::string_view text, Dimension expected, std::string& error);

  // The dimension of a unit symbol, if it is one cropline knows.
  static std::optional<Dimension> dimension_of_unit(std::string_view unit);
  // The units accepted for a dimension, for error messages: "m, mm, cm, km".
  static std::string units_for(Dimension d);

  // Why a time of `seconds` cannot be a kernel time, as the end of a sentence about it
  // ("is beyond the longest time cropline represents (about 292 years)"); empty if it can.
  // Every time becomes int64 nanoseconds, and with `positive` it must not round to zero (a
  // clock that never advances).
  static std::string time_problem(double seconds, bool positive);
};

}  // namespace cropline::scenarios
