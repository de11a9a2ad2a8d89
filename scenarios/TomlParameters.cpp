#include "scenarios/TomlParameters.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "scenarios/QuantityParser.hpp"

namespace cropline::scenarios {

TomlParameters::TomlParameters(const toml::table& table, std::string context,
                               std::vector<Diagnostic>& out, std::string file,
                               std::vector<std::string>& warnings)
    : reader_(table, std::move(context), out, std::move(file)),
      warnings_(warnings),
      errors_before_(out.size()) {}

TomlParameters::~TomlParameters() {
  reader_.finish();
}

TableReader::Sign TomlParameters::sign_of(Bound b) {
  switch (b) {
    case Bound::positive:
      return TableReader::Sign::positive;
    case Bound::non_negative:
      return TableReader::Sign::non_negative;
    case Bound::any:
      break;
  }
  return TableReader::Sign::any;
}

std::optional<std::string> TomlParameters::string(std::string_view key, Need need) {
  return reader_.string(key, need_of(need));
}

std::optional<std::string> TomlParameters::choice(std::string_view key,
                                                  const std::vector<std::string>& choices,
                                                  Need need) {
  return reader_.choice(key, choices, need_of(need));
}

std::optional<std::int64_t> TomlParameters::integer(std::string_view key, Need need,
                                                    std::int64_t min, std::int64_t max) {
  const auto v = reader_.integer(key, need_of(need), min);
  if (v && *v > max) {
    reader_.error_at(*reader_.node(key), fmt::format("'{}' of {} must be at most {}, found {}", key,
                                                     reader_.context(), max, *v));
    return std::nullopt;
  }
  return v;
}

std::optional<bool> TomlParameters::boolean(std::string_view key, Need need) {
  return reader_.boolean(key, need_of(need));
}

std::optional<double> TomlParameters::number(std::string_view key, Need need) {
  return reader_.number(key, need_of(need));
}

std::optional<std::vector<double>> TomlParameters::numbers(std::string_view key, Need need,
                                                           double min) {
  const toml::array* a = reader_.array(key, need_of(need));
  if (a == nullptr) return std::nullopt;
  std::vector<double> out;
  bool ok = true;
  for (const toml::node& x : *a) {
    const std::optional<double> v =
        x.is_integer() || x.is_floating_point() ? x.value<double>() : std::nullopt;
    if (!v || !(*v >= min)) {
      reader_.error_at(x, min == 0 ? fmt::format("'{}' of {} must be non-negative numbers", key,
                                                 reader_.context())
                                   : fmt::format("'{}' of {} must be numbers of at least {}", key,
                                                 reader_.context(), min));
      ok = false;
      continue;
    }
    out.push_back(*v);
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<engine::Time> TomlParameters::time_of(TableReader& reader, const toml::node& where,
                                                    std::string_view key, double seconds,
                                                    std::string_view text, Bound bound) {
  if (bound != Bound::any && seconds < 0) {
    reader.error_at(where, fmt::format("'{}' of {} must not be negative, found \"{}\"", key,
                                       reader.context(), text));
    return std::nullopt;
  }
  // The kernel counts int64 nanoseconds: 2^63 ns is about 292 years.
  if (!(std::abs(seconds) < 9.2e9)) {
    reader.error_at(where, fmt::format("'{}' of {}: \"{}\" is beyond the longest time cropline "
                                       "represents (about 292 years)",
                                       key, reader.context(), text));
    return std::nullopt;
  }
  const engine::Time t = engine::Time::seconds(seconds);
  if (bound == Bound::positive && t <= engine::Time::zero()) {
    reader.error_at(where, fmt::format("'{}' of {}: \"{}\" is shorter than the kernel's tick of "
                                       "1 ns",
                                       key, reader.context(), text));
    return std::nullopt;
  }
  return t;
}

std::optional<engine::Time> TomlParameters::time(std::string_view key, Need need, Bound bound) {
  const auto v = reader_.quantity(key, Dimension::time, need_of(need), sign_of(bound));
  if (!v) return std::nullopt;
  const toml::node& n = *reader_.node(key);
  return time_of(reader_, n, key, *v, n.is_string() ? n.as_string()->get() : "", bound);
}

std::optional<std::vector<engine::Time>> TomlParameters::times(std::string_view key, Need need) {
  const toml::array* a = reader_.array(key, need_of(need));
  if (a == nullptr) return std::nullopt;
  std::vector<engine::Time> out;
  bool ok = true;
  for (const toml::node& n : *a) {
    std::string problem;
    const auto v = n.is_string()
                       ? QuantityParser::parse(n.as_string()->get(), Dimension::time, problem)
                       : std::nullopt;
    std::optional<engine::Time> t;
    if (!v) {
      reader_.error_at(n, fmt::format("'{}' of {} holds times such as \"2.5 s\"{}", key,
                                      reader_.context(), problem.empty() ? "" : ": " + problem));
    } else {
      t = time_of(reader_, n, key, *v, n.as_string()->get(), Bound::non_negative);
    }
    if (!t) {
      ok = false;
      continue;
    }
    out.push_back(*t);
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<std::string> TomlParameters::string_if_any(std::string_view key) {
  const toml::node* n = reader_.node(key);
  if (n == nullptr || !n->is_string()) return std::nullopt;
  return n->as_string()->get();
}

bool TomlParameters::has(std::string_view key) {
  return reader_.node(key) != nullptr;
}

std::unique_ptr<models::ParameterReader> TomlParameters::table(std::string_view key, Need need) {
  const toml::table* t = reader_.table(key, need_of(need));
  if (t == nullptr) return nullptr;
  return std::make_unique<TomlParameters>(*t, fmt::format("'{}' of {}", key, reader_.context()),
                                          reader_.diagnostics(), reader_.file(), warnings_);
}

void TomlParameters::error(std::string_view key, std::string message) {
  if (const toml::node* n = reader_.node(key)) {
    reader_.error_at(*n, std::move(message));
  } else {
    reader_.error_here(std::move(message));
  }
}

void TomlParameters::error_at_element(std::string_view key, std::size_t index,
                                      std::string message) {
  const toml::node* n = reader_.node(key);
  const toml::array* a = n ? n->as_array() : nullptr;
  if (a && index < a->size()) {
    reader_.error_at((*a)[index], std::move(message));
  } else {
    error(key, std::move(message));
  }
}

std::optional<double> TomlParameters::quantity_in(std::string_view key, engine::Dimension d,
                                                  Need need, Bound bound) {
  return reader_.quantity(key, d, need_of(need), sign_of(bound));
}

std::optional<engine::Distribution> TomlParameters::distribution_in(std::string_view key,
                                                                    engine::Dimension d,
                                                                    Need need) {
  return reader_.distribution(key, d, need_of(need));
}

}  // namespace cropline::scenarios
