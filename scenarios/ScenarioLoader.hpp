#pragma once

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
  // `path` is only used in messages.
  static Scenario load_string(std::string_view text, const std::string& path);
};

}  // namespace cropline::scenarios
