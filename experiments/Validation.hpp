#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenarios/Diagnostic.hpp"

namespace cropline::experiments {

// What `cropline validate` finds in a file: a scenario, or a sweep with every point it makes
// checked as a scenario. Every problem is a located diagnostic; the JSON form is for editors
// and CI checks that mark the lines.
struct Validation {
  std::string file;
  std::string kind;  // "scenario" or "sweep": a file with a [sweep] table is a sweep
  std::string name;  // the scenario's or the sweep's, when valid
  // A valid scenario's components and transfers; a valid sweep's studies and points.
  std::size_t components = 0, transfers = 0, studies = 0, points = 0;
  std::vector<scenarios::Diagnostic> diagnostics;  // empty when valid

  bool valid() const { return diagnostics.empty(); }
  // Checks `path`. A problem in the file is a diagnostic; what is not the file's (an
  // internal failure) still throws.
  static Validation of_file(const std::string& path);
  // Whether a file is a sweep (it has a [sweep] table) rather than a scenario, read as the
  // loaders read it.
  static bool is_sweep_file(const std::string& path);
  // "FILE: valid: ..." for a valid file; for an invalid one the diagnostics, one a line.
  std::string text() const;
  // {"file", "kind", "valid", and when valid "name" and the counts, else "diagnostics":
  // [{"file", "line", "column", "message"}]}.
  nlohmann::json json() const;
  // Several files' outcomes: one file's object as above, or for several {"valid": whether
  // every one is, "files": [each one's object]}.
  static nlohmann::json json(const std::vector<Validation>& all);
};

}  // namespace cropline::experiments
