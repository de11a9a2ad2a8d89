// Where a replay draws each component: no two boxes overlap, a chain runs left to right,
// conveyors are drawn to length, positions given in the scenario are kept.

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "reports/LineLayout.hpp"
#include "scenarios/ScenarioLoader.hpp"

namespace cropline::reports {
namespace {

bool overlap(const LineLayout::Box& a, const LineLayout::Box& b) {
  return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}

TEST(LineLayout, NoTwoComponentsOverlapInAnyScenarioWithoutPositions) {
  std::size_t scenarios = 0;
  for (const std::string dir : {CROPLINE_SCENARIOS_DIR, CROPLINE_EXAMPLES_DIR}) {
    for (const auto& f : std::filesystem::directory_iterator(dir)) {
      if (f.path().extension() != ".toml") continue;
      const auto s = scenarios::ScenarioLoader::load_file(f.path().string());
      ASSERT_TRUE(s.line.positions.empty()) << f.path();
      const LineLayout layout(s.line);
      const auto& boxes = layout.boxes();
      ASSERT_EQ(boxes.size(), s.line.components.size());
      for (std::size_t i = 0; i < boxes.size(); ++i) {
        EXPECT_GT(boxes[i].w, 0);
        EXPECT_LE(boxes[i].x + boxes[i].w, layout.width());
        EXPECT_LE(boxes[i].y + boxes[i].h, layout.height());
        for (std::size_t j = i + 1; j < boxes.size(); ++j) {
          EXPECT_FALSE(overlap(boxes[i], boxes[j]))
              << f.path().filename() << ": " << boxes[i].name << " and " << boxes[j].name;
        }
      }
      ++scenarios;
    }
  }
  EXPECT_GE(scenarios, 25u);
}

TEST(LineLayout, AChainRunsLeftToRightWithItsBeltToLength) {
  const auto s = scenarios::ScenarioLoader::load_file(
      fmt::format("{}/kale_pipeline.toml", CROPLINE_SCENARIOS_DIR));
  const LineLayout layout(s.line);
  const auto& b = layout.boxes();
  ASSERT_EQ(b.size(), 4u);  // pipeline, harvester, belt, collector
  for (std::size_t i = 1; i < b.size(); ++i) EXPECT_GE(b[i].x, b[i - 1].x + b[i - 1].w);
  EXPECT_EQ(b[2].kind, "conveyor");
  EXPECT_NEAR(b[2].w, *b[2].length_m * LineLayout::kPixelsPerMetre * 1.5, 1e-9);
  // The harvester's places, inside its box.
  ASSERT_TRUE(b[1].cell.has_value());
  ASSERT_EQ(b[1].places.size(), b[1].cell->places.size());
  for (const auto& p : b[1].places) {
    EXPECT_GE(p.x, b[1].x);
    EXPECT_LE(p.x, b[1].x + b[1].w);
    EXPECT_GE(p.y, b[1].y);
    EXPECT_LE(p.y, b[1].y + b[1].h);
  }
}

TEST(LineLayout, APositionGivenIsKept) {
  auto s = scenarios::ScenarioLoader::load_file(
      fmt::format("{}/examples/cell_to_packer.toml", CROPLINE_SCENARIOS_DIR));
  s.line.positions["packer"] = {4.0, 0.5, 0};
  const LineLayout layout(s.line);
  const auto& b = layout.boxes();
  const auto packer =
      std::find_if(b.begin(), b.end(), [](const auto& x) { return x.name == "packer"; });
  EXPECT_DOUBLE_EQ(packer->x, 30 + 400);
  EXPECT_DOUBLE_EQ(packer->y, 30 + 50);
  for (const auto& other : b) {
    if (other.name != "packer") {
      EXPECT_FALSE(overlap(other, *packer)) << other.name;
    }
  }
}

}  // namespace
}  // namespace cropline::reports
