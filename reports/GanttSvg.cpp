#include "reports/GanttSvg.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "reports/Markup.hpp"

namespace cropline::reports {
namespace {

constexpr double kLeft = 230, kWidth = 900, kRow = 22, kTitle = 44, kAxis = 30, kGap = 24,
                 kLegend = 40;

// A round step for about eight ticks over `span` seconds.
double tick_step(double span) {
  const double raw = span / 8;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

// Where an operation starts within the cycle [0, cycle).
double start_in_cycle(const scheduling::CellSchedule& c, std::size_t v) {
  const double s = std::fmod(c.offsets()[v], c.cycle_time());
  return s < 0 ? s + c.cycle_time() : s;
}

// The timed operations in cycle order: by where they start within the cycle.
std::vector<std::size_t> in_cycle_order(const scheduling::CellSchedule& c) {
  std::vector<std::size_t> order;
  const auto& ops = c.graph().operations();
  for (std::size_t v = 0; v < ops.size(); ++v) {
    if (ops[v].duration > 0) order.push_back(v);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return start_in_cycle(c, a) < start_in_cycle(c, b);
  });
  return order;
}

// One row per resource, in the order their first operation of the cycle starts.
std::vector<std::string> resources_of(const scheduling::CellSchedule& c) {
  std::vector<std::string> rows;
  for (const std::size_t v : in_cycle_order(c)) {
    const std::string& r = c.graph().operations()[v].resource;
    if (std::find(rows.begin(), rows.end(), r) == rows.end()) rows.push_back(r);
  }
  return rows;
}

// About the width a label takes at the chart's 11 px font.
double label_width(const std::string& text) {
  return 6.2 * static_cast<double>(text.size()) + 6;
}

}  // namespace

std::string GanttSvg::render(const std::vector<scheduling::CellSchedule>& cells) {
  double height = 0;
  for (const scheduling::CellSchedule& c : cells) {
    height += kTitle + kRow * static_cast<double>(resources_of(c).size()) + kAxis + kGap;
  }
  // The legend, once at the top.
  std::string body = fmt::format(
      "<rect x=\"{0:.1f}\" y=\"6\" width=\"14\" height=\"10\" fill=\"#b2182b\"/>"
      "<text x=\"{1:.1f}\" y=\"15\">critical operation (on the bottleneck circuit)</text>\n"
      "<rect x=\"{0:.1f}\" y=\"22\" width=\"14\" height=\"10\" fill=\"#4393c3\"/>"
      "<text x=\"{1:.1f}\" y=\"31\">other operation</text>\n",
      kLeft + kWidth - 300, kLeft + kWidth - 280);
  height += kLegend;
  double y0 = kLegend;
  for (const scheduling::CellSchedule& c : cells) {
    const auto& ops = c.graph().operations();
    const std::vector<std::string> rows = resources_of(c);
    const double lambda = c.cycle_time();
    const double scale = kWidth / lambda;
    body += fmt::format(
        "<text x=\"10\" y=\"{:.1f}\" font-weight=\"bold\">{} ({}): cycle {:.6f} s for {} {}, "
        "{:.6f} s per {}</text>\n",
        y0 + 18, escape_markup(c.cell()), c.kind(), lambda, c.items_per_cycle(), c.item(),
        c.time_per_item(), c.item());
    body += fmt::format(
        "<text x=\"10\" y=\"{:.1f}\" fill=\"#b2182b\">bottleneck: {} (critical operations in "
        "red)</text>\n",
        y0 + 36, escape_markup(fmt::format("{}", fmt::join(c.bottleneck(), ", "))));
    const double top = y0 + kTitle;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const double y = top + kRow * static_cast<double>(r);
      body += fmt::format(
          "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\"/>\n"
          "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n",
          kLeft, y, kWidth, kRow, r % 2 ? "#f7f7f7" : "#eeeeee", kLeft - 6, y + 15,
          escape_markup(rows[r]));
    }
    const std::set<std::size_t> critical(c.critical().operations.begin(),
                                         c.critical().operations.end());
    for (const std::size_t v : in_cycle_order(c)) {
      const auto r =
          static_cast<double>(std::find(rows.begin(), rows.end(), ops[v].resource) - rows.begin());
      // Wrap the operation into [0, cycle): it may start in one cycle and end in the next.
      const double start = start_in_cycle(c, v);
      for (const double shift : {0.0, -lambda}) {
        const double a = std::max(0.0, start + shift),
                     b = std::min(lambda, start + shift + ops[v].duration);
        if (b - a <= 1e-9) continue;  // ends where the cycle begins
        body += fmt::format(
            "<rect x=\"{:.2f}\" y=\"{:.1f}\" width=\"{:.2f}\" height=\"{:.1f}\" fill=\"{}\" "
            "stroke=\"#ffffff\" stroke-width=\"0.5\"><title>{}{}: {:.6f} s from {:.6f} s{}"
            "</title></rect>\n",
            kLeft + a * scale, top + kRow * r + 3, std::max(0.5, (b - a) * scale), kRow - 6,
            critical.contains(v) ? "#b2182b" : "#4393c3", escape_markup(ops[v].name),
            ops[v].detail.empty() ? "" : " (" + escape_markup(ops[v].detail) + ")", ops[v].duration,
            c.offsets()[v], critical.contains(v) ? ", critical" : "");
        // The operation's name on its bar, where the bar is wide enough to hold it.
        if ((b - a) * scale >= label_width(ops[v].name)) {
          body += fmt::format(
              "<text x=\"{:.2f}\" y=\"{:.1f}\" text-anchor=\"middle\" fill=\"#ffffff\" "
              "font-size=\"11\" pointer-events=\"none\">{}</text>\n",
              kLeft + (a + b) / 2 * scale, top + kRow * r + 15, escape_markup(ops[v].name));
        }
      }
    }
    const double axis = top + kRow * static_cast<double>(rows.size());
    const double step = tick_step(lambda);
    for (double t = 0; t <= lambda + 1e-9; t += step) {
      const double x = kLeft + t * scale;
      body += fmt::format(
          "<line x1=\"{0:.2f}\" y1=\"{1:.1f}\" x2=\"{0:.2f}\" y2=\"{2:.1f}\" stroke=\"#999999\" "
          "stroke-width=\"0.5\"/>\n<text x=\"{0:.2f}\" y=\"{3:.1f}\" "
          "text-anchor=\"middle\">{4:g}</text>\n",
          x, top, axis + 4, axis + 16, t);
    }
    body += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">s</text>\n",
                        kLeft + kWidth + 20, axis + 16);
    y0 += kTitle + kRow * static_cast<double>(rows.size()) + kAxis + kGap;
  }
  return fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n{}</svg>\n",
      kLeft + kWidth + 40, height, body);
}

}  // namespace cropline::reports
