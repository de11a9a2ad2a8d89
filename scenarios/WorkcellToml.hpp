#pragma once

#include <string>
#include <string_view>

#include "models/cells/WorkcellSpec.hpp"

namespace cropline::scenarios {

// A workcell description written as a scenario's `[[component]]` table of type "workcell":
// its resources, places, zones, crop and operations with their durations, waits, lags, items
// and outcomes, so that it loads back as the same machine. Durations must be constants (as a
// preset's are); they are written to the bit, so that the machine reloads exactly. A move
// between places is written as its duration, with the places in a comment, since the
// description keeps no kinematics.
class WorkcellToml {
 public:
  // `crop` is the body of the `[component.crop]` table (its keys, one a line), or empty for
  // a cell without a crop model. Throws std::invalid_argument for what it cannot write.
  static std::string write(const models::WorkcellSpec& spec, std::string_view crop);
  // A string as a TOML basic string, quoted and escaped.
  static std::string quoted(std::string_view text);
};

}  // namespace cropline::scenarios
