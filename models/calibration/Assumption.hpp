#pragma once

#include <string>
#include <vector>

namespace cropline::models {

// A number (or a modelling choice) that no paper gives: a scenario key of a component kind,
// its default as the scenario would write it, the alternatives that bound what is plausible,
// and why the default is what it is. `cropline sensitivity` runs each alternative.
struct Assumption {
  std::string kind;                       // the component kind whose key it is: "kale_harvester"
  std::string key;                        // "inclination_weights"
  std::string default_value;              // TOML, as a scenario writes it: "[0.02, 0.08, 0.4, 0.5]"
  std::vector<std::string> alternatives;  // TOML values: the ends of the plausible range
  std::string source;                     // why the default, and why that range
};

}  // namespace cropline::models
