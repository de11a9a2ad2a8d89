#include <stdexcept>

#include <gtest/gtest.h>

#include "models/equipment/MachineState.hpp"
#include "models/equipment/ShiftCalendar.hpp"
#include "models/line/Components.hpp"
#include "models/line/Line.hpp"

namespace cropline::models {
namespace {

using namespace engine::literals;
using engine::Time;

ShiftCalendar two_shifts() {
  return ShiftCalendar(24_h, {{6_h, 14_h}, {14_h, 22_h}});
}

TEST(ShiftCalendar, WorkingAndNextStart) {
  const ShiftCalendar c = two_shifts();
  EXPECT_FALSE(c.working(5_h));
  EXPECT_TRUE(c.working(6_h));
  EXPECT_TRUE(c.working(21_h));
  EXPECT_FALSE(c.working(22_h));
  EXPECT_EQ(c.next_start(3_h), 6_h);
  EXPECT_EQ(c.next_start(23_h), 30_h);
  EXPECT_EQ(c.next_start(24_h + 10_h), 34_h);
  EXPECT_DOUBLE_EQ(c.working_share(), 16.0 / 24.0);
}

TEST(ShiftCalendar, AdjacentWindowsEndTogether) {
  const ShiftCalendar c = two_shifts();
  EXPECT_EQ(c.next_end(7_h), 22_h);   // the 6-14 and 14-22 shifts are one stretch
  EXPECT_EQ(c.next_end(22_h), 46_h);  // off shift: the end of the next stretch
  EXPECT_EQ(c.next_end(3_h), 22_h);
  const ShiftCalendar wrap(24_h, {{0_h, 6_h}, {18_h, 24_h}});
  EXPECT_EQ(wrap.next_end(20_h), 30_h);  // runs on into the next day's first window
  EXPECT_EQ(ShiftCalendar(24_h, {{0_h, 24_h}}).next_end(5_h), Time::max());
}

TEST(ShiftCalendar, BadWindowsAreRefused) {
  try {
    ShiftCalendar(24_h, {{6_h, 14_h}, {13_h, 20_h}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "shift windows 21600 s .. 50400 s and 46800 s .. 72000 s overlap");
  }
  EXPECT_THROW(ShiftCalendar(24_h, {{20_h, 25_h}}), std::invalid_argument);
}

TEST(ShiftCalendar, AMachineWorksOnlyInItsShifts) {
  // A saturated 1 s machine working 06:00-22:00 makes 16 h x 3600 parts a day, and is idle
  // the other 8 h.
  LineSpec s;
  s.components = {
      Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}},
      Station::Spec{"m", engine::in_seconds(engine::Distribution::constant(1.0)), 1, {}, {}},
      Sink::Spec{"out"}};
  s.transfers = {{"feed", "m"}, {"m", "out"}};
  s.shifts = two_shifts();
  engine::Simulation sim(1);
  Line line(sim, s);
  const LineResult r = line.run({0_s, 48_h, std::nullopt});
  EXPECT_EQ(r.completed, 2u * 16 * 3600);
  EXPECT_NEAR(r.machines[1].shares[MachineState::idle], 8.0 / 24.0, 1e-9);
}

}  // namespace
}  // namespace cropline::models
