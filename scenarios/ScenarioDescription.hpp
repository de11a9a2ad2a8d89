#pragma once

#include <string>

#include "scenarios/Scenario.hpp"

namespace cropline::scenarios {

// What `cropline describe` writes: the scenario's own text with each preset component (a
// kale_harvester, broccoli_picker or seedling_transplanter) replaced by the workcell it is,
// written out (WorkcellToml) with the crop keys as the preset's table gives them. It loads and
// runs as the scenario does, to the same numbers, and is where a new machine can start from a
// paper's.
class ScenarioDescription {
 public:
  // `scenario` as loaded from its file (its text and line). Throws std::invalid_argument for a
  // scenario it cannot write out (one whose text it cannot find a preset's table in).
  static std::string expand(const Scenario& scenario);
};

}  // namespace cropline::scenarios
