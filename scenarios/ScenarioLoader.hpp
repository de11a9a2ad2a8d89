#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "scenarios/Scenario.hpp"

namespace cropline::scenarios {

// Turns a scenario file into a validated Scenario, or throws ScenarioError listing every
// problem with its file, line and column. Everything is checked before anything runs: TOML
// syntax, unknown keys (with a "did you mean"), missing keys, units and their dimensions,
// impossible values, names, and the line's structure (see models::LineGraph).
//
// The file format is documented in docs/scenario-format.md.
class ScenarioLoader {
 public:
  static Scenario load_file(const std::string& path);
  // `path` is used in messages, and its folder is where the files a scenario names (its
  // trial data) are looked for, unless `base_dir` says where.
  static Scenario load_string(std::string_view text, const std::string& path,
                              const std::optional<std::string>& base_dir = std::nullopt);
};

}  // namespace cropline::scenarios
