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
  return reader_.integer(key, need_of(need), min, max);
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

std::optional<engine::Time> TomlParameters::time(std::string_view key, Need need, Bound bound) {
  const auto v = reader_.quantity(key, Dimension::time, need_of(need), sign_of(bound));
  if (!v) return std::nullopt;
  return engine::Time::seconds(*v);
}

std::optional<std::vector<engine::Time>> TomlParameters::times(std::string_view key, Need need) {
  const toml::array* a = reader_.array(key, need_of(need));
  if (a == nullptr) return std::nullopt;
  std::vector<engine::Time> out;
  bool ok = true;
  for (const toml::node& n : *a) {
    std::optional<double> v;
    if (n.is_string()) {
      v = reader_.quantity_of(n, key, Dimension::time, TableReader::Sign::non_negative);
    } else {
      reader_.error_at(
          n, fmt::format("'{}' of {} holds times such as \"2.5 s\"", key, reader_.context()));
    }
    if (!v) {
      ok = false;
      continue;
    }
    out.push_back(engine::Time::seconds(*v));
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<std::array<double, 3>> TomlParameters::point(std::string_view key, Need need) {
  const toml::array* a = reader_.array(key, need_of(need));
  if (a == nullptr) return std::nullopt;
  if (a->size() != 3) {
    reader_.error_at(*a, fmt::format("'{}' of {} is a point of three lengths (x, y, z), such as "
                                     "[\"0.55 m\", \"0.35 m\", \"-0.1 m\"]; found {} values",
                                     key, reader_.context(), a->size()));
    return std::nullopt;
  }
  std::array<double, 3> out{};
  bool ok = true;
  for (std::size_t i = 0; i < 3; ++i) {
    const toml::node& n = *a->get(i);
    std::optional<double> v;
    if (n.is_string()) {
      v = reader_.quantity_of(n, key, Dimension::length, TableReader::Sign::any);
    } else {
      reader_.error_at(
          n, fmt::format("'{}' of {} holds lengths such as \"0.55 m\"", key, reader_.context()));
    }
    if (v) {
      out[i] = *v;
    } else {
      ok = false;
    }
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

std::vector<std::unique_ptr<models::ParameterReader>> TomlParameters::tables(std::string_view key,
                                                                             Need need) {
  std::vector<std::unique_ptr<models::ParameterReader>> out;
  const toml::node* n = reader_.node(key);
  if (n == nullptr) {
    if (need == Need::required) {
      reader_.error_here(
          fmt::format("{} needs '{}', written [[component.{}]]", reader_.context(), key, key));
    }
    return out;
  }
  if (!n->is_array_of_tables()) {
    reader_.error_at(*n, fmt::format("'{}' of {} must be an array of tables, written "
                                     "[[component.{}]]",
                                     key, reader_.context(), key));
    return out;
  }
  std::size_t i = 0;
  for (const toml::node& t : *n->as_array()) {
    ++i;
    out.push_back(std::make_unique<TomlParameters>(
        *t.as_table(), fmt::format("{} {} of {}", key, i, reader_.context()), reader_.diagnostics(),
        reader_.file(), warnings_));
  }
  return out;
}

std::optional<std::vector<std::string>> TomlParameters::strings(std::string_view key, Need need) {
  const toml::array* a = reader_.array(key, need_of(need));
  if (a == nullptr) return std::nullopt;
  std::vector<std::string> out;
  bool ok = true;
  for (const toml::node& n : *a) {
    if (const auto* s = n.as_string()) {
      out.push_back(s->get());
    } else {
      reader_.error_at(
          n, fmt::format("'{}' of {} holds names, written as strings", key, reader_.context()));
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return out;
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
