#include "scenarios/TableReader.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "scenarios/QuantityParser.hpp"
#include "scenarios/Suggestion.hpp"

namespace cropline::scenarios {

TableReader::TableReader(const toml::table& table, std::string context,
                         std::vector<Diagnostic>& out, std::string file)
    : table_(table), context_(std::move(context)), out_(out), file_(std::move(file)) {}

std::string TableReader::type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::date:
    case toml::node_type::time:
    case toml::node_type::date_time:
      return "a date or time";
    default:
      return "nothing";
  }
}

void TableReader::error_at(const toml::source_region& where, std::string message) {
  out_.push_back({file_, where.begin.line, where.begin.column, std::move(message)});
}

const toml::node* TableReader::get(std::string_view key, Need need, std::string_view what) {
  known_.emplace(key);
  const toml::node* n = table_.get(key);
  if (n == nullptr && need == Need::required) {
    error_here(fmt::format("{} is missing '{}' ({})", context_, key, what));
  }
  return n;
}

const toml::node* TableReader::node(std::string_view key) {
  known_.emplace(key);
  return table_.get(key);
}

std::optional<std::string> TableReader::string(std::string_view key, Need need) {
  const toml::node* n = get(key, need, "a string");
  if (n == nullptr) return std::nullopt;
  if (!n->is_string()) {
    error_at(*n,
             fmt::format("'{}' of {} must be a string, found {}", key, context_, type_name(*n)));
    return std::nullopt;
  }
  return n->as_string()->get();
}

std::optional<std::string> TableReader::name(std::string_view key, Need need) {
  std::optional<std::string> v = string(key, need);
  if (!v) return v;
  const bool control = std::any_of(v->begin(), v->end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u < 0x20 || u == 0x7f;
  });
  if (v->empty() || v->size() > kMaxName || control) {
    error_at(*node(key), fmt::format("'{}' of {} must be 1 to {} characters with no control "
                                     "characters (newlines, tabs, escapes)",
                                     key, context_, kMaxName));
    return std::nullopt;
  }
  return v;
}

std::optional<std::int64_t> TableReader::integer(std::string_view key, Need need, std::int64_t min,
                                                 std::int64_t max) {
  const toml::node* n = get(key, need, "a whole number");
  if (n == nullptr) return std::nullopt;
  if (!n->is_integer()) {
    error_at(*n, fmt::format("'{}' of {} must be a whole number, found {}", key, context_,
                             type_name(*n)));
    return std::nullopt;
  }
  const std::int64_t v = n->as_integer()->get();
  if (v < min) {
    error_at(*n, fmt::format("'{}' of {} must be at least {}, found {}", key, context_, min, v));
    return std::nullopt;
  }
  if (v > max) {
    error_at(*n, fmt::format("'{}' of {} must be at most {}, found {}", key, context_, max, v));
    return std::nullopt;
  }
  return v;
}

std::optional<bool> TableReader::boolean(std::string_view key, Need need) {
  const toml::node* n = get(key, need, "true or false");
  if (n == nullptr) return std::nullopt;
  if (!n->is_boolean()) {
    error_at(*n, fmt::format("'{}' of {} must be true or false, found {}", key, context_,
                             type_name(*n)));
    return std::nullopt;
  }
  return n->as_boolean()->get();
}

std::optional<double> TableReader::number(std::string_view key, Need need) {
  const toml::node* n = get(key, need, "a number");
  if (n == nullptr) return std::nullopt;
  if (n->is_integer()) return static_cast<double>(n->as_integer()->get());
  if (n->is_floating_point()) return n->as_floating_point()->get();
  error_at(*n, fmt::format("'{}' of {} must be a number, found {}", key, context_, type_name(*n)));
  return std::nullopt;
}

std::optional<double> TableReader::quantity_of(const toml::node& n, std::string_view key,
                                               Dimension d, Sign sign) {
  if (!n.is_string()) {
    if (n.is_integer() || n.is_floating_point()) {
      const double v = n.is_integer() ? static_cast<double>(n.as_integer()->get())
                                      : n.as_floating_point()->get();
      if (d == Dimension::ratio) return v;
      error_at(n, fmt::format("'{}' of {}: expected {} with a unit, such as \"{}\", found the "
                              "bare number {}",
                              key, context_, dimension_name(d), dimension_example(d), v));
    } else {
      error_at(
          n, fmt::format("'{}' of {} must be {} written as a string such as \"{}\", found {}", key,
                         context_, dimension_name(d), dimension_example(d), type_name(n)));
    }
    return std::nullopt;
  }
  std::string problem;
  const std::string& text = n.as_string()->get();
  const std::optional<double> v = QuantityParser::parse(text, d, problem);
  if (!v) {
    error_at(n, fmt::format("'{}' of {}: {}", key, context_, problem));
    return std::nullopt;
  }
  if (sign == Sign::positive && !(*v > 0)) {
    error_at(n, fmt::format("'{}' of {} must be positive, found \"{}\"", key, context_, text));
    return std::nullopt;
  }
  if (d == Dimension::time) {
    const std::string why = QuantityParser::time_problem(*v, sign == Sign::positive);
    if (!why.empty()) {
      error_at(n, fmt::format("'{}' of {}: \"{}\" {}", key, context_, text, why));
      return std::nullopt;
    }
  }
  if (sign == Sign::non_negative && *v < 0) {
    error_at(n, fmt::format("'{}' of {} must not be negative, found \"{}\"", key, context_, text));
    return std::nullopt;
  }
  return v;
}

std::optional<double> TableReader::quantity(std::string_view key, Dimension d, Need need,
                                            Sign sign) {
  const toml::node* n =
      get(key, need, fmt::format("{} such as \"{}\"", dimension_name(d), dimension_example(d)));
  if (n == nullptr) return std::nullopt;
  return quantity_of(*n, key, d, sign);
}

std::optional<std::string> TableReader::choice(std::string_view key,
                                               const std::vector<std::string>& choices, Need need) {
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + ("'" + c + "'");
  const toml::node* n = get(key, need, "one of " + list);
  if (n == nullptr) return std::nullopt;
  if (!n->is_string()) {
    error_at(*n, fmt::format("'{}' of {} must be one of {}, found {}", key, context_, list,
                             type_name(*n)));
    return std::nullopt;
  }
  const std::string& v = n->as_string()->get();
  for (const std::string& c : choices) {
    if (c == v) return v;
  }
  const auto guess = Suggestion::closest(v, choices);
  error_at(*n, fmt::format("'{}' of {} must be one of {}, found '{}'{}", key, context_, list, v,
                           guess ? fmt::format("; did you mean '{}'?", *guess) : ""));
  return std::nullopt;
}

const toml::table* TableReader::table(std::string_view key, Need need) {
  const toml::node* n = get(key, need, "a table");
  if (n == nullptr) return nullptr;
  if (!n->is_table()) {
    error_at(*n, fmt::format("'{}' of {} must be a table, found {}", key, context_, type_name(*n)));
    return nullptr;
  }
  return n->as_table();
}

const toml::array* TableReader::array(std::string_view key, Need need) {
  const toml::node* n = get(key, need, "an array");
  if (n == nullptr) return nullptr;
  if (!n->is_array()) {
    error_at(*n,
             fmt::format("'{}' of {} must be an array, found {}", key, context_, type_name(*n)));
    return nullptr;
  }
  return n->as_array();
}

std::optional<engine::Distribution> TableReader::distribution(std::string_view key, Dimension d,
                                                              Need need) {
  const toml::node* n = get(key, need, fmt::format("a distribution or {}", dimension_name(d)));
  if (n == nullptr) return std::nullopt;
  const double floor = d == Dimension::time ? 0.0 : -engine::Distribution::inf;
  if (!n->is_table()) {
    const auto v =
        quantity_of(*n, key, d, d == Dimension::time ? Sign::positive : Sign::non_negative);
    if (!v) return std::nullopt;
    return engine::Distribution::constant(*v);
  }
  TableReader t(*n->as_table(), fmt::format("'{}' of {}", key, context_), out_, file_);
  const auto kind = t.choice("distribution",
                             {"constant", "exponential", "uniform", "normal", "lognormal",
                              "triangular", "weibull", "empirical"},
                             Need::required);
  std::optional<engine::Distribution> result;
  const std::size_t errors_before = out_.size();
  auto q = [&](std::string_view k, Need nd = Need::required, bool pos = true) {
    return t.quantity(k, d, nd, pos ? Sign::positive : Sign::non_negative);
  };
  if (!kind) {
    // Reported; the other keys cannot be judged without the kind.
    return std::nullopt;
  }
  try {
    if (*kind == "constant") {
      if (auto v = q("value")) result = engine::Distribution::constant(*v);
    } else if (*kind == "exponential") {
      if (auto m = q("mean")) result = engine::Distribution::exponential(*m);
    } else if (*kind == "uniform") {
      auto lo = q("min", Need::required, false), hi = q("max");
      if (lo && hi) {
        if (*lo >= *hi) {
          t.error_here(fmt::format("{}: 'min' must be below 'max'", t.context()));
        } else {
          result = engine::Distribution::uniform(*lo, *hi);
        }
      }
    } else if (*kind == "normal" || *kind == "lognormal") {
      auto m = q("mean"), sd = q("sd");
      auto lo = q("min", Need::optional, false), hi = q("max", Need::optional);
      if (m && sd && out_.size() == errors_before) {
        const double l = std::max(lo.value_or(floor), floor);
        const double h = hi.value_or(engine::Distribution::inf);
        if (!(l < h)) {
          t.error_here(fmt::format("{}: 'min' must be below 'max'", t.context()));
        } else if (*kind == "normal") {
          result = engine::Distribution::normal(*m, *sd, l, h);
        } else {
          result = engine::Distribution::lognormal_from_moments(*m, *sd, std::max(l, 0.0), h);
        }
      }
    } else if (*kind == "triangular") {
      auto lo = q("min", Need::required, false), mode = q("mode", Need::required, false),
           hi = q("max");
      if (lo && mode && hi) {
        if (!(*lo <= *mode && *mode <= *hi && *lo < *hi)) {
          t.error_here(fmt::format("{}: needs min <= mode <= max", t.context()));
        } else {
          result = engine::Distribution::triangular(*lo, *mode, *hi);
        }
      }
    } else if (*kind == "weibull") {
      auto shape = t.number("shape", Need::required);
      auto scale = q("scale");
      if (shape && !(*shape > 0)) {
        t.error_at(*t.node("shape"), fmt::format("'shape' of {} must be positive", t.context()));
      } else if (shape && scale) {
        result = engine::Distribution::weibull(*shape, *scale);
      }
    } else if (*kind == "empirical") {
      const toml::array* values = t.array("values", Need::required);
      const toml::array* weights = t.array("weights", Need::required);
      if (values && weights) {
        std::vector<double> vs, ws;
        for (const toml::node& v : *values) {
          if (auto x = quantity_of(v, "values", d, Sign::non_negative)) vs.push_back(*x);
        }
        for (const toml::node& w : *weights) {
          if (w.is_integer() || w.is_floating_point()) {
            ws.push_back(w.is_integer() ? static_cast<double>(w.as_integer()->get())
                                        : w.as_floating_point()->get());
          } else {
            t.error_at(w, fmt::format("'weights' of {} must be numbers, found {}", t.context(),
                                      type_name(w)));
          }
        }
        if (out_.size() == errors_before) {
          if (vs.size() != ws.size() || vs.empty()) {
            t.error_here(fmt::format("{}: needs as many weights as values, found {} and {}",
                                     t.context(), vs.size(), ws.size()));
          } else {
            result = engine::Distribution::empirical(vs, ws);
          }
        }
      }
    }
  } catch (const std::invalid_argument& e) {
    t.error_here(fmt::format("{}: {}", t.context(), e.what()));
    result.reset();
  }
  t.finish();
  return result;
}

void TableReader::finish() {
  std::vector<std::string> known(known_.begin(), known_.end());
  for (auto&& [key, value] : table_) {
    if (known_.contains(key.str())) continue;
    const auto guess = Suggestion::closest(key.str(), known);
    error_at(key.source(), fmt::format("unknown key '{}' in {}{}", key.str(), context_,
                                       guess ? fmt::format("; did you mean '{}'?", *guess) : ""));
  }
}

}  // namespace cropline::scenarios
