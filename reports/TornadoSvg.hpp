#pragma once

#include <string>

#include "experiments/Sensitivity.hpp"

namespace cropline::reports {

// A sensitivity study as a tornado chart in SVG: one bar per assumption of a component, from
// its smallest to its largest paired difference from the scenario, widest on top, a zero line,
// and each bar's alternatives named at its ends.
class TornadoSvg {
 public:
  static std::string render(const experiments::Sensitivity& s);
};

}  // namespace cropline::reports
