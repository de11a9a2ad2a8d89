#pragma once

#include <string_view>

namespace cropline::reports {

// The charting libraries (Vega, Vega-Lite, vega-embed, installed from the npm registry into
// reports/web by scripts/setup.sh) compiled into the program, so that every report inlines
// them and opens offline.
class ReportAssets {
 public:
  static std::string_view vega();
  static std::string_view vega_lite();
  static std::string_view vega_embed();
  static std::string_view versions();  // "vega 6.2.0, vega-lite 6.4.1, vega-embed 7.1.0"
  // The page (reports/web/report.html, with {{placeholders}}), its style sheet and script.
  static std::string_view page();
  static std::string_view style();
  static std::string_view script();
  // The replay of `cropline animate` (reports/web/animation.html, .css, .js).
  static std::string_view replay_page();
  static std::string_view replay_style();
  static std::string_view replay_script();
};

}  // namespace cropline::reports
