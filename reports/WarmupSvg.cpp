#include "reports/WarmupSvg.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "reports/Markup.hpp"

namespace cropline::reports {

std::string WarmupSvg::render(const scenarios::WarmupStudy& w) {
  const double pad = 16, left = 70, plot_w = 640, panel_h = 150, gap = 56, top = 56;
  const double width = left + plot_w + 2 * pad;
  const double height = top + double(w.series.size()) * (panel_h + gap) + 10;
  const double run_s = w.interval_s * double(w.intervals);
  const auto x = [&](double t) { return left + (run_s > 0 ? t / run_s : 0) * plot_w; };
  std::string out = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n"
      "<text x=\"{:.0f}\" y=\"20\" font-size=\"14\" font-weight=\"bold\">{}: where the runs "
      "settle</text>\n"
      "<text x=\"{:.0f}\" y=\"38\" fill=\"#555\">the mean of {} runs by batch of five intervals "
      "of {:.4g} s; dashed: the warm-up; red: MSER-5's cut; verdict: {}</text>\n",
      width, height, pad, escape_markup(w.scenario), pad, w.runs, w.interval_s,
      escape_markup(w.verdict()));
  double y0 = top;
  for (const auto& s : w.series) {
    // The batch means MSER works on, one point a batch at the batch's middle.
    std::vector<double> means;
    for (std::size_t b = 0; b + 5 <= s.values.size(); b += 5) {
      double sum = 0;
      for (std::size_t i = b; i < b + 5; ++i) sum += s.values[i];
      means.push_back(sum / 5);
    }
    double lo = 0, hi = 1;
    if (!means.empty()) {
      lo = std::min(0.0, *std::min_element(means.begin(), means.end()));
      hi = *std::max_element(means.begin(), means.end());
      if (!(hi > lo)) hi = lo + 1;
    }
    const auto y = [&](double v) { return y0 + panel_h - (v - lo) / (hi - lo) * panel_h; };
    out += fmt::format(
        "<text x=\"{:.0f}\" y=\"{:.1f}\" font-weight=\"bold\">{}</text>\n"
        "<rect x=\"{:.0f}\" y=\"{:.1f}\" width=\"{:.0f}\" height=\"{:.0f}\" fill=\"none\" "
        "stroke=\"#bbb\"/>\n"
        "<text x=\"{:.0f}\" y=\"{:.1f}\" text-anchor=\"end\" fill=\"#555\">{:.4g}</text>\n"
        "<text x=\"{:.0f}\" y=\"{:.1f}\" text-anchor=\"end\" fill=\"#555\">{:.4g}</text>\n",
        left, y0 - 8, escape_markup(s.name), left, y0, plot_w, panel_h, left - 6, y0 + 10, hi,
        left - 6, y0 + panel_h, lo);
    std::string points;
    for (std::size_t b = 0; b < means.size(); ++b) {
      points += fmt::format("{}{:.1f},{:.1f}", b ? " " : "",
                            x((double(b) * 5 + 2.5) * w.interval_s), y(means[b]));
    }
    out += fmt::format(
        "<polyline points=\"{}\" fill=\"none\" stroke=\"#4c78a8\" stroke-width=\"1.5\"/>\n",
        points);
    out += fmt::format(
        "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#555\" "
        "stroke-dasharray=\"4 4\"><title>warm-up: {3:.4g} s</title></line>\n",
        x(w.warmup_s), y0, y0 + panel_h, w.warmup_s);
    if (s.mser.settled) {
      out += fmt::format(
          "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#b2182b\" "
          "stroke-width=\"2\"><title>settles after {3:.4g} s: {4}</title></line>\n",
          x(s.settles_s), y0, y0 + panel_h, s.settles_s, escape_markup(s.verdict(w.warmup_s)));
    }
    out += fmt::format(
        "<text x=\"{:.0f}\" y=\"{:.1f}\" fill=\"#555\">0 s</text>\n"
        "<text x=\"{:.0f}\" y=\"{:.1f}\" text-anchor=\"end\" fill=\"#555\">{:.4g} s</text>\n",
        left, y0 + panel_h + 16, left + plot_w, y0 + panel_h + 16, run_s);
    y0 += panel_h + gap;
  }
  out += "</svg>\n";
  return out;
}

}  // namespace cropline::reports
