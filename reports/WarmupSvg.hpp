#pragma once

#include <string>

#include "scenarios/WarmupStudy.hpp"

namespace cropline::reports {

// A warm-up study as a chart in SVG, the picture by which the practice judges a warm-up
// (Welch's): for each series a panel of the runs' mean by batch of five intervals over the
// whole run, the scenario's warm-up as a dashed line and MSER's cut as a solid red one.
class WarmupSvg {
 public:
  static std::string render(const scenarios::WarmupStudy& w);
};

}  // namespace cropline::reports
