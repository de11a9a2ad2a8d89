// The warm-up chart: a panel a series, its batch means, the warm-up and MSER's cut.

#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "engine/Mser.hpp"
#include "reports/WarmupSvg.hpp"
#include "tests/reports/Occurrences.hpp"

namespace cropline::reports {
namespace {

using testing::occurrences;

// 100 intervals of 2 s: a series climbing for its first 40 intervals, then level; the other
// level throughout.
scenarios::WarmupStudy study() {
  scenarios::WarmupStudy w;
  w.scenario = "a <line> & co";
  w.runs = 2;
  w.intervals = 100;
  w.interval_s = 2;
  w.warmup_s = 20;
  std::vector<double> climbing, level(100, 3.0);
  for (int i = 0; i < 100; ++i) climbing.push_back(i < 40 ? i * 0.25 : 10.0);
  for (auto& [name, values] : {std::pair{"wip", climbing}, std::pair{"throughput_per_h", level}}) {
    scenarios::WarmupStudy::Series s;
    s.name = name;
    s.values = values;
    s.mser = engine::Mser::of(values);
    s.settles_s = double(s.mser.truncated_observations()) * w.interval_s;
    // What starting at the cut moves the climbing series' mean by, past its noise.
    s.shift.mean = name == std::string("wip") ? 1.5 : 0.0;
    s.shift.half_width = 0.1;
    w.series.push_back(s);
  }
  return w;
}

TEST(WarmupSvg, APanelASeriesWithTheWarmupAndTheCut) {
  const scenarios::WarmupStudy w = study();
  ASSERT_EQ(w.series[0].settles_s, 80.0);  // the climb's 40 intervals
  const std::string svg = WarmupSvg::render(w);
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  EXPECT_NE(svg.find(">a &lt;line&gt; &amp; co: where the runs settle</text>"), std::string::npos);
  // One line a series, a point a batch of five intervals.
  EXPECT_EQ(occurrences(svg, "<polyline points=\""), 2u);
  const auto first = svg.find("<polyline points=\"") + 18;
  const std::string points = svg.substr(first, svg.find('"', first) - first);
  EXPECT_EQ(occurrences(points, ","), 20u);
  // The warm-up dashed in both panels; the cut where the climb ends (80 s of 200 s, on a
  // plot 640 wide from x = 70), and at 0 s for the level series.
  EXPECT_EQ(occurrences(svg, "<title>warm-up: 20 s</title>"), 2u);
  EXPECT_NE(svg.find(fmt::format("<line x1=\"{:.1f}\"", 70 + 80.0 / 200 * 640) +
                     " y1=\"56.0\" x2=\"326.0\" y2=\"206.0\" stroke=\"#b2182b\""),
            std::string::npos);
  EXPECT_EQ(occurrences(svg, "stroke=\"#b2182b\""), 2u);
  EXPECT_NE(svg.find("<title>settles after 80 s: short</title>"), std::string::npos);
  EXPECT_NE(svg.find("verdict: short</text>"), std::string::npos);
}

// A series that has not settled has no cut to draw.
TEST(WarmupSvg, NoCutWhereASeriesHasNotSettled) {
  scenarios::WarmupStudy w = study();
  for (int i = 0; i < 100; ++i) w.series[1].values[std::size_t(i)] = i;
  w.series[1].mser = engine::Mser::of(w.series[1].values);
  ASSERT_FALSE(w.series[1].mser.settled);
  const std::string svg = WarmupSvg::render(w);
  EXPECT_EQ(occurrences(svg, "stroke=\"#b2182b\""), 1u);
  EXPECT_NE(svg.find("verdict: not settled</text>"), std::string::npos);
}

}  // namespace
}  // namespace cropline::reports
