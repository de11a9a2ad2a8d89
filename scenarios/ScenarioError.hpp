#pragma once

#include <string>
#include <vector>

#include "engine/InputError.hpp"
#include "scenarios/Diagnostic.hpp"

namespace cropline::scenarios {

// A scenario that failed validation: every problem found, each with its place in the file.
// Nothing runs and nothing is stored for such a scenario.
class ScenarioError : public InputError {
 public:
  explicit ScenarioError(std::vector<Diagnostic> diagnostics)
      : InputError(join(diagnostics)), diagnostics_(std::move(diagnostics)) {}

  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  static std::string join(const std::vector<Diagnostic>& ds) {
    std::string out;
    for (const Diagnostic& d : ds) {
      if (!out.empty()) out += '\n';
      out += d.to_string();
    }
    return out;
  }
  std::vector<Diagnostic> diagnostics_;
};

}  // namespace cropline::scenarios
