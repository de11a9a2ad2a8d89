#include "reports/TornadoSvg.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "reports/Markup.hpp"

namespace cropline::reports {

std::string TornadoSvg::render(const experiments::Sensitivity& s) {
  const double label_w = 300, plot_w = 420, row_h = 28, top = 48, pad = 16;
  const double height =
      top + row_h * static_cast<double>(std::max<std::size_t>(s.bars.size(), 1)) + 40;
  const double width = label_w + plot_w + 2 * pad;
  double extent = 0;
  for (const auto& b : s.bars) extent = std::max({extent, std::abs(b.low), std::abs(b.high)});
  if (!(extent > 0)) extent = 1;
  const double x0 = pad + label_w + plot_w / 2;
  // Room at both ends for the values written beside the bars.
  const auto x = [&](double d) { return x0 + d / extent * (plot_w / 2 - 50); };
  std::string out = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n"
      "<text x=\"{:.0f}\" y=\"20\" font-size=\"14\" font-weight=\"bold\">{}: {} against each "
      "assumption</text>\n"
      "<text x=\"{:.0f}\" y=\"38\" fill=\"#555\">difference from {:.4g}, paired by replication; "
      "one assumption at a time at its alternatives</text>\n",
      width, height, pad, escape_markup(s.scenario), escape_markup(s.kpi), pad, s.base.mean);
  double y = top;
  for (const auto& b : s.bars) {
    // The alternative at each end of the bar.
    std::string at_low, at_high;
    for (const auto& v : s.variants) {
      if (v.refused || v.component != b.component || v.key != b.key) continue;
      if (v.difference.mean == b.low) at_low = v.alternative;
      if (v.difference.mean == b.high) at_high = v.alternative;
    }
    out += fmt::format("<text x=\"{:.0f}\" y=\"{:.1f}\" text-anchor=\"end\">{}.{}{}</text>\n",
                       pad + label_w - 8, y + row_h / 2 + 4, escape_markup(b.component),
                       escape_markup(b.key),
                       b.refused ? fmt::format(" ({} refused)", b.refused) : std::string());
    const double a = x(b.low), c = x(b.high);
    out += fmt::format(
        "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" "
        "fill=\"#4c78a8\"><title>{}.{}: "
        "{:+.4g} ({}) .. {:+.4g} ({})</title></rect>\n",
        a, y + 4, std::max(1.0, c - a), row_h - 8, escape_markup(b.component), escape_markup(b.key),
        b.low, escape_markup(at_low.empty() ? "the default" : at_low), b.high,
        escape_markup(at_high.empty() ? "the default" : at_high));
    out += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\" font-size=\"10\" "
        "fill=\"#333\">{:+.3g}</text>\n"
        "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\" fill=\"#333\">{:+.3g}</text>\n",
        a - 3, y + row_h / 2 + 3, b.low, c + 3, y + row_h / 2 + 3, b.high);
    y += row_h;
  }
  if (s.bars.empty()) {
    out += fmt::format(
        "<text x=\"{:.0f}\" y=\"{:.1f}\">no named assumption applies to this scenario's "
        "components</text>\n",
        pad, top + 16);
  }
  out += fmt::format(
      "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#888\" "
      "stroke-dasharray=\"4 4\"/>\n<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" "
      "fill=\"#555\">0</text>\n</svg>\n",
      x0, top - 4, x0, y + 4, x0, y + 18);
  return out;
}

}  // namespace cropline::reports
