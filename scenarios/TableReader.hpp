#pragma once

#include <climits>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "engine/Distribution.hpp"
#include "scenarios/Diagnostic.hpp"
#include "scenarios/Dimension.hpp"

namespace cropline::scenarios {

// Reads one TOML table of a scenario: typed getters that report what was expected, where,
// and a final check that every key was one the reader asked for (with a "did you mean").
// Errors are collected, not thrown, so that one load reports every problem it can.
class TableReader {
 public:
  enum class Need { required, optional };
  enum class Sign { positive, non_negative, any };

  TableReader(const toml::table& table, std::string context, std::vector<Diagnostic>& out,
              std::string file);

  const toml::node* node(std::string_view key);
  std::optional<std::string> string(std::string_view key, Need need);
  // A name (of a scenario, component, study): 1 to kMaxName characters, none of them a
  // control character, so that it prints on one line and fits in any output.
  std::optional<std::string> name(std::string_view key, Need need);
  static constexpr std::size_t kMaxName = 100;
  std::optional<std::int64_t> integer(std::string_view key, Need need, std::int64_t min,
                                      std::int64_t max = INT64_MAX);
  std::optional<bool> boolean(std::string_view key, Need need);
  std::optional<double> number(std::string_view key, Need need);
  // A quantity with a unit, converted to SI; `positive` refuses zero and negative values.
  std::optional<double> quantity(std::string_view key, Dimension d, Need need,
                                 bool positive = true) {
    return quantity(key, d, need, positive ? Sign::positive : Sign::non_negative);
  }
  std::optional<double> quantity(std::string_view key, Dimension d, Need need, Sign sign);
  // A quantity given as a node (an element of an array), reported as the value of `key`.
  std::optional<double> quantity_of(const toml::node& n, std::string_view key, Dimension d,
                                    Sign sign);
  // One of `choices`, written as a string.
  std::optional<std::string> choice(std::string_view key, const std::vector<std::string>& choices,
                                    Need need);
  // A quantity (constant) or an inline table { distribution = "...", ... }. Time-valued
  // distributions are truncated at zero.
  std::optional<engine::Distribution> distribution(std::string_view key, Dimension d, Need need);
  const toml::table* table(std::string_view key, Need need);
  const toml::array* array(std::string_view key, Need need);

  // Reports keys nobody asked for. Call once, after every getter.
  void finish();

  void error_at(const toml::source_region& where, std::string message);
  void error_at(const toml::node& where, std::string message) {
    error_at(where.source(), std::move(message));
  }
  void error_here(std::string message) { error_at(table_.source(), std::move(message)); }
  const std::string& context() const { return context_; }
  const std::string& file() const { return file_; }
  std::vector<Diagnostic>& diagnostics() { return out_; }
  const std::vector<Diagnostic>& diagnostics() const { return out_; }
  const toml::table& raw() const { return table_; }

  static std::string type_name(const toml::node& n);

 private:
  const toml::node* get(std::string_view key, Need need, std::string_view what);

  const toml::table& table_;
  std::string context_;
  std::vector<Diagnostic>& out_;
  std::string file_;
  std::set<std::string, std::less<>> known_;
};

}  // namespace cropline::scenarios
