#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "engine/Quantity.hpp"
#include "engine/QuantityDistribution.hpp"
#include "engine/Time.hpp"

namespace cropline::models {

// How a component reads its parameters, without knowing the file they come from: the scenario
// loader implements it over a TOML table (scenarios/TomlParameters), and every problem a
// component reports through it lands at the key's own file:line:column. Getters return
// nothing, having reported why, for a missing required key, a value of the wrong type or
// unit, or one outside the bound asked for; a component then reports what only it can judge
// (a speed outside its calibrated data, a cycle it cannot reach) with error().
class ParameterReader {
 public:
  enum class Need { required, optional };
  enum class Bound { any, non_negative, positive };

  virtual ~ParameterReader() = default;

  virtual std::optional<std::string> string(std::string_view key, Need need) = 0;
  virtual std::optional<std::string> choice(std::string_view key,
                                            const std::vector<std::string>& choices, Need need) = 0;
  virtual std::optional<std::int64_t> integer(std::string_view key, Need need, std::int64_t min,
                                              std::int64_t max) = 0;
  virtual std::optional<bool> boolean(std::string_view key, Need need) = 0;
  virtual std::optional<double> number(std::string_view key, Need need) = 0;
  // A list of numbers each at least `min`, reported element by element.
  virtual std::optional<std::vector<double>> numbers(std::string_view key, Need need,
                                                     double min) = 0;
  // A duration: representable in the kernel's nanoseconds, and with Bound::positive not
  // rounded to zero.
  virtual std::optional<engine::Time> time(std::string_view key, Need need, Bound bound) = 0;
  // A list of durations, such as a schedule of arrivals.
  virtual std::optional<std::vector<engine::Time>> times(std::string_view key, Need need) = 0;
  // A point: three lengths of any sign, in metres, such as ["0.55 m", "0.35 m", "-0.1 m"].
  virtual std::optional<std::array<double, 3>> point(std::string_view key, Need need) = 0;
  // The string a key holds, if it holds one; reports nothing (for keys that take either a
  // word or a quantity, such as arm_speed = "calibrated").
  virtual std::optional<std::string> string_if_any(std::string_view key) = 0;
  virtual bool has(std::string_view key) = 0;

  // A number from `low` to `high`, such as a factor; reported at the key outside them.
  std::optional<double> number_between(std::string_view key, Need need, double low, double high) {
    const std::optional<double> v = number(key, need);
    if (v && !(*v >= low && *v <= high)) {
      error(key, fmt::format("'{}' of {} must be from {} to {}, found {}", key, context(), low,
                             high, *v));
      return std::nullopt;
    }
    return v;
  }

  template <engine::Dimension D>
  std::optional<engine::Quantity<D>> quantity(std::string_view key, Need need,
                                              Bound bound = Bound::positive) {
    const std::optional<double> v = quantity_in(key, D, need, bound);
    if (!v) return std::nullopt;
    return engine::Quantity<D>::canonical(*v);
  }
  // A quantity, or a distribution written as { distribution = "...", ... }; distributions of
  // durations are truncated at zero.
  template <engine::Dimension D>
  std::optional<engine::QuantityDistribution<D>> distribution(std::string_view key, Need need) {
    std::optional<engine::Distribution> d = distribution_in(key, D, need);
    if (!d) return std::nullopt;
    return engine::QuantityDistribution<D>::canonical(std::move(*d));
  }

  // The sub-table at `key` (such as a station's breakdowns), or nullptr; its unknown keys are
  // reported when the returned reader is destroyed.
  virtual std::unique_ptr<ParameterReader> table(std::string_view key, Need need) = 0;
  // Each table of the array of tables at `key` (written [[component.KEY]]), in order; empty
  // when absent (and reported when required).
  virtual std::vector<std::unique_ptr<ParameterReader>> tables(std::string_view key, Need need) = 0;
  // A list of strings, such as the operations one waits for.
  virtual std::optional<std::vector<std::string>> strings(std::string_view key, Need need) = 0;

  // A problem with the value at `key` (or, when the key is absent, with the table).
  virtual void error(std::string_view key, std::string message) = 0;
  // A problem with element `index` of the list at `key`.
  virtual void error_at_element(std::string_view key, std::size_t index, std::string message) = 0;
  // A problem with the table as a whole.
  virtual void error_here(std::string message) = 0;
  // Something the results must carry with them, such as a model used outside its data.
  virtual void warn(std::string message) = 0;
  // How messages name the table: "station 'press'", "'breakdowns' of station 'press'".
  virtual const std::string& context() const = 0;
  // Whether any problem has been reported through this reader (and its sub-tables).
  virtual bool failed() const = 0;

 protected:
  virtual std::optional<double> quantity_in(std::string_view key, engine::Dimension d, Need need,
                                            Bound bound) = 0;
  virtual std::optional<engine::Distribution> distribution_in(std::string_view key,
                                                              engine::Dimension d, Need need) = 0;
};

}  // namespace cropline::models
