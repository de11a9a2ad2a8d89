#pragma once

#include <memory>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "models/line/ParameterReader.hpp"
#include "scenarios/Diagnostic.hpp"
#include "scenarios/TableReader.hpp"

namespace cropline::scenarios {

// A component's parameters read from its TOML table: the file-format side of
// models::ParameterReader. Every problem becomes a Diagnostic at the key's file:line:column;
// the keys nobody asked for are reported when the reader is destroyed (with a "did you mean").
class TomlParameters final : public models::ParameterReader {
 public:
  TomlParameters(const toml::table& table, std::string context, std::vector<Diagnostic>& out,
                 std::string file, std::vector<std::string>& warnings);
  ~TomlParameters() override;

  std::optional<std::string> string(std::string_view key, Need need) override;
  std::optional<std::string> choice(std::string_view key, const std::vector<std::string>& choices,
                                    Need need) override;
  std::optional<std::int64_t> integer(std::string_view key, Need need, std::int64_t min,
                                      std::int64_t max) override;
  std::optional<bool> boolean(std::string_view key, Need need) override;
  std::optional<double> number(std::string_view key, Need need) override;
  std::optional<std::vector<double>> numbers(std::string_view key, Need need, double min) override;
  std::optional<engine::Time> time(std::string_view key, Need need, Bound bound) override;
  std::optional<std::vector<engine::Time>> times(std::string_view key, Need need) override;
  std::optional<std::array<double, 3>> point(std::string_view key, Need need) override;
  std::optional<std::string> string_if_any(std::string_view key) override;
  bool has(std::string_view key) override;
  std::unique_ptr<ParameterReader> table(std::string_view key, Need need) override;
  std::vector<std::unique_ptr<ParameterReader>> tables(std::string_view key, Need need) override;
  std::optional<std::vector<std::string>> strings(std::string_view key, Need need) override;

  void error(std::string_view key, std::string message) override;
  void error_at_element(std::string_view key, std::size_t index, std::string message) override;
  void error_here(std::string message) override { reader_.error_here(std::move(message)); }
  void warn(std::string message) override { warnings_.push_back(std::move(message)); }
  const std::string& context() const override { return reader_.context(); }
  bool failed() const override { return reader_.diagnostics().size() > errors_before_; }

 protected:
  std::optional<double> quantity_in(std::string_view key, engine::Dimension d, Need need,
                                    Bound bound) override;
  std::optional<engine::Distribution> distribution_in(std::string_view key, engine::Dimension d,
                                                      Need need) override;

 private:
  static TableReader::Need need_of(Need n) {
    return n == Need::required ? TableReader::Need::required : TableReader::Need::optional;
  }
  static TableReader::Sign sign_of(Bound b);

  TableReader reader_;
  std::vector<std::string>& warnings_;
  std::size_t errors_before_;
};

}  // namespace cropline::scenarios
