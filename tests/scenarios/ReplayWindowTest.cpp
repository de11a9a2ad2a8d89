// What a replay keeps of a trace: the window, and from before it only what still shows.

#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "scenarios/ReplayWindow.hpp"
#include "scenarios/ScenarioLoader.hpp"

namespace cropline::scenarios {
namespace {

using engine::Time;

engine::TraceRecord rec(double s, double e, std::string who, std::string what) {
  return {Time::seconds(s), Time::seconds(e), std::move(who), std::move(what), 0};
}

TEST(ReplayWindow, KeepsTheWindowAndWhatStillShowsOfTheTimeBefore) {
  const auto s =
      ScenarioLoader::load_file(fmt::format("{}/kale_pipeline.toml", CROPLINE_SCENARIOS_DIR));
  ReplayWindow w(s.line, Time::seconds(10), Time::seconds(20));
  EXPECT_FALSE(w.take(rec(1, 1, "harvester/arm", "state busy")));
  EXPECT_FALSE(w.take(rec(4, 4, "harvester/arm", "state starved")));  // the later state wins
  EXPECT_FALSE(w.take(rec(2, 3, "harvester/arm", "swing to belt")));  // a move: places the arm
  EXPECT_FALSE(w.take(rec(3, 4, "harvester/arm", "release")));        // not a move: dropped
  EXPECT_FALSE(w.take(rec(5, 5, "collector", "out")));                // counted in its window
  EXPECT_TRUE(w.take(rec(8, 11, "harvester/arm", "return")));         // overlaps the window
  EXPECT_TRUE(w.take(rec(10, 10, "harvester/arm", "state busy")));
  EXPECT_TRUE(w.take(rec(20, 22, "belt", "ride")));
  EXPECT_FALSE(w.take(rec(21, 23, "belt", "ride")));  // after it
  const auto before = w.before();
  ASSERT_EQ(before.size(), 2u);
  std::set<std::string> kept;
  for (const auto& r : before) kept.insert(r.activity);
  EXPECT_EQ(kept, (std::set<std::string>{"state starved", "swing to belt"}));
}

}  // namespace
}  // namespace cropline::scenarios
