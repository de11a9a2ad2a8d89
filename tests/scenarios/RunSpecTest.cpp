#include <gtest/gtest.h>

#include "engine/Time.hpp"
#include "scenarios/RunSpec.hpp"

namespace cropline::scenarios {
namespace {

using namespace engine::literals;

RunSpec of(std::optional<engine::Time> horizon, engine::Time warmup) {
  RunSpec r;
  r.horizon = horizon;
  r.warmup = warmup;
  return r;
}

// Each duration in the largest unit that holds it whole, so that the window reads as the
// scenario's author wrote it; a duration no unit holds whole keeps its nanoseconds.
TEST(RunSpec, TheWindowReadsInTheLargestWholeUnit) {
  EXPECT_EQ(of(8_h, 5_min).window(), "8 h after a warm-up of 5 min");
  EXPECT_EQ(of(90_min, 120_s).window(), "90 min after a warm-up of 2 min");
  EXPECT_EQ(of(50000_s, 5000_s).window(), "50000 s after a warm-up of 5000 s");
  EXPECT_EQ(of(2.5_s, 0.25_s).window(), "2.5 s after a warm-up of 0.25 s");
  EXPECT_EQ(of(engine::Time::from_ticks(1), engine::Time{}).window(), "0.000000001 s");
  EXPECT_EQ(of(std::nullopt, 1_h).window(), "to the last event after a warm-up of 1 h");
  RunSpec items = of(std::nullopt, engine::Time{});
  items.items = 1000;
  EXPECT_EQ(items.window(), "1000 items");
}

}  // namespace
}  // namespace cropline::scenarios
