#pragma once

#include <string_view>

#include "engine/Quantity.hpp"

namespace cropline::scenarios {

// The dimensions a scenario quantity may have (engine::Dimension); each is converted at load
// to its canonical unit (SI, degrees for angles).
using Dimension = engine::Dimension;

std::string_view dimension_name(Dimension d);     // "a length", "a speed"
std::string_view dimension_example(Dimension d);  // "2 m", "0.5 m/s"

}  // namespace cropline::scenarios
