// Workcells whose steps are the same share one table of them, and each still runs as its own.

#include <cmath>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "models/cells/Workcell.hpp"
#include "models/cells/WorkcellStepTables.hpp"
#include "models/equipment/Sink.hpp"
#include "models/equipment/Source.hpp"
#include "models/line/Line.hpp"
#include "tests/models/cells/CellTestSupport.hpp"

namespace cropline::models {
namespace {

using namespace engine::literals;

// Three steps over two resources, every field of the first set to something other than its
// default; the fields not named are zero and false.
WorkcellSteps two_resources() {
  using engine::Time;
  const WorkcellStep grasp{.fixed = Time::seconds(0.5),
                           .retry_time = Time::seconds(0.2),
                           .clearing_time = Time::seconds(3),
                           .operation = 2,
                           .cycle = 1,
                           .items = 2,
                           .waits_begin = 1,
                           .waits_end = 2,
                           .raises_end = 3,
                           .retries = 1,
                           .shift = true,
                           .takes = true,
                           .outcome = true,
                           .delivers = true,
                           .constant = true,
                           .clears = true};
  WorkcellStep carry{};
  carry.operation = 1;
  carry.items = 2;
  carry.waits_begin = carry.waits_end = 3;
  carry.raises_end = 4;
  carry.delivers = true;
  WorkcellStep shift{};
  shift.fixed = Time::seconds(0.25);
  shift.cycle = 1;
  shift.shift = shift.constant = true;
  return {{grasp, shift, carry}, {carry}};
}

TEST(WorkcellStepTables, EqualStepsShareOneTableAndEveryFieldTellsTablesApart) {
  WorkcellStepTables tables;
  const auto first = tables.share(two_resources());
  EXPECT_EQ(tables.share(two_resources()), first);
  EXPECT_EQ(tables.size(), 1u);
  // Each field of one step changed in turn, and one resource more: a table of its own each,
  // and the same one when shared again.
  const std::vector<void (*)(WorkcellStep&)> changes = {
      [](WorkcellStep& s) { s.fixed = s.fixed + engine::Time::from_ticks(1); },
      [](WorkcellStep& s) { s.retry_time = s.retry_time + engine::Time::from_ticks(1); },
      [](WorkcellStep& s) { s.clearing_time = s.clearing_time + engine::Time::from_ticks(1); },
      [](WorkcellStep& s) { ++s.operation; },
      [](WorkcellStep& s) { ++s.cycle; },
      [](WorkcellStep& s) { ++s.items; },
      [](WorkcellStep& s) { --s.waits_begin; },
      [](WorkcellStep& s) { ++s.waits_end; },
      [](WorkcellStep& s) { ++s.raises_end; },
      [](WorkcellStep& s) { ++s.retries; },
      [](WorkcellStep& s) { s.shift = !s.shift; },
      [](WorkcellStep& s) { s.takes = !s.takes; },
      [](WorkcellStep& s) { s.outcome = !s.outcome; },
      [](WorkcellStep& s) { s.delivers = !s.delivers; },
      [](WorkcellStep& s) { s.constant = !s.constant; },
      [](WorkcellStep& s) { s.clears = !s.clears; },
  };
  std::vector<std::shared_ptr<const WorkcellSteps>> changed;
  for (const auto change : changes) {
    WorkcellSteps steps = two_resources();
    change(steps[0][0]);
    changed.push_back(tables.share(steps));
    EXPECT_NE(changed.back(), first);
    EXPECT_EQ(tables.share(steps), changed.back());
  }
  WorkcellSteps more = two_resources();
  more.emplace_back();
  EXPECT_NE(tables.share(more), first);
  EXPECT_EQ(tables.size(), 1 + changes.size() + 1);
  EXPECT_EQ(tables.share(two_resources()), first);
}

// Cells `a` and `b` side by side, each fed by a saturated source of its own into a sink of its
// own.
LineSpec side_by_side(WorkcellSpec a, WorkcellSpec b) {
  LineSpec s;
  s.add<Source>({"feed_a", Source::Mode::saturated, {}, {}, {}});
  s.add<Source>({"feed_b", Source::Mode::saturated, {}, {}, {}});
  s.add<Workcell>(std::move(a));
  s.add<Workcell>(std::move(b));
  s.add<Sink>({"out_a"});
  s.add<Sink>({"out_b"});
  s.connect("feed_a", "a").connect("a", "out_a").connect("feed_b", "b").connect("b", "out_b");
  return s;
}

TEST(WorkcellStepTables, CellsSharingStepsDrawEachFromItsOwnDistribution) {
  // Two transplanters (grasp 0.5 s, transfer, plant 0.4 s, return 1 s), transfers uniform on
  // 0.8..1.6 s and on 2..3 s: the same steps (a drawn transfer is no constant), so one table,
  // but cycles of 3.1 s and 4.4 s. Run deterministic (every seedling planted), each sink
  // receives W / cycle items in W = 4 h, a renewal count of standard deviation
  // sqrt(W s2 / cycle^3) (s2 = 0.64 / 12 and 1 / 12): 5.1 and 3.8 items. A cell that drew from
  // the other's distribution would be a thousand items away.
  struct Transfer {
    double lo, hi;
    double cycle() const { return 0.5 + (lo + hi) / 2 + 0.4 + 1.0; }
    double variance() const { return (hi - lo) * (hi - lo) / 12; }
  };
  const Transfer a{0.8, 1.6}, b{2.0, 3.0};
  const LineSpec s =
      side_by_side(testing::transplanter(engine::Distribution::uniform(a.lo, a.hi), "a"),
                   testing::transplanter(engine::Distribution::uniform(b.lo, b.hi), "b"));
  RunOptions ideal;
  ideal.deterministic = true;
  engine::Simulation sim(7, 0);
  Line line(sim, s, ideal);
  EXPECT_EQ(line.step_tables().size(), 1u);
  const LineResult r = line.run({0_s, 4_h, std::nullopt});
  const double w = 4 * 3600.0;
  for (const auto& [sink, t] : {std::pair{"out_a", a}, std::pair{"out_b", b}}) {
    const double sd = std::sqrt(w * t.variance() / std::pow(t.cycle(), 3));
    EXPECT_NEAR(double(r.counts.at(sink)), w / t.cycle(), 4 * sd + 1) << sink;
  }
}

TEST(WorkcellStepTables, CellsWithOtherStepsKeepTheirOwn) {
  // A constant transfer is in the steps: 1.2 s and 1.3 s make two tables.
  const LineSpec s = side_by_side(testing::transplanter(engine::Distribution::constant(1.2), "a"),
                                  testing::transplanter(engine::Distribution::constant(1.3), "b"));
  engine::Simulation sim(7, 0);
  Line line(sim, s);
  EXPECT_EQ(line.step_tables().size(), 2u);
}

}  // namespace
}  // namespace cropline::models
