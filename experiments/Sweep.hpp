#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "scenarios/Scenario.hpp"

namespace cropline::experiments {

// A sweep: one or more studies, each a base scenario and the parameters to vary, expanded to
// the cartesian product of their values. Every point runs the same replications with the same
// master seed, so that replication r of every point uses the same random streams (common
// random numbers) and differences between points are not noise.
//
//   [sweep]
//   name = "nightly"
//   seed = 7
//   replications = 10
//   stop = { kpi = "good_per_h", half_width = 5, max_replications = 40 }   # optional
//
//   [[study]]
//   base = "kale_pipeline.toml"          # relative to the sweep file
//   [[study.parameter]]
//   path = "component.harvester.finger_speed"   # dotted path; components by name
//   values = ["40 deg/s", "60 deg/s"]            # or range = { from = 1, to = 4, step = 1 }
//   baseline = "60 deg/s"                        # optional: what the report compares with
//
// A point's scenario is its base with the values written in and [run] seed set from the sweep;
// its study and its text, re-serialised, are what identify it (its hash). The replication
// count is not part of it: more replications of a stored point add to the runs it has.
struct SweepPoint {
  std::size_t study = 0;
  std::string study_name;
  scenarios::Scenario scenario;
  std::string resolved_text;
  std::string hash;                           // 16 hex digits of FNV-1a over the text
  std::map<std::string, std::string> values;  // path -> value as written
};

struct StoppingRule {
  std::string kpi;
  double half_width = 0;
  std::uint64_t max_replications = 0;
};

struct Sweep {
  // Limits checked before any point is made (docs/limits.md).
  static constexpr std::size_t kMaxValues = 10'000;    // values of one parameter
  static constexpr std::size_t kMaxPoints = 100'000;   // points of a sweep
  static constexpr std::size_t kMaxRuns = 10'000'000;  // points x replications
  // Bytes of scenario text the points hold together, each with its parsed scenario: what
  // bounds a sweep's memory when its base is large (a long description, a big line).
  static constexpr std::size_t kMaxText = std::size_t(256) << 20;

  std::string name;
  std::string path;
  std::string text;
  std::uint64_t seed = 1;
  std::uint64_t replications = 10;
  std::optional<StoppingRule> stop;
  std::vector<SweepPoint> points;
  // The baseline value a study's parameter names ({study: {path: value as written}}); a
  // parameter without one is measured against its first value.
  std::map<std::string, std::map<std::string, std::string>> baselines;

  // Throws ScenarioError with file, line and column for the sweep and for every point.
  static Sweep load_file(const std::string& path);
  static Sweep load_string(const std::string& text, const std::string& path,
                           const std::string& base_dir);
  static std::string hash_text(const std::string& text);
};

}  // namespace cropline::experiments
