#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "models/cells/WorkcellPlan.hpp"

namespace cropline::models {
namespace {

WorkcellSpec::Operation op(std::string name, std::size_t resource, double seconds,
                           std::uint32_t every = 1) {
  WorkcellSpec::Operation o;
  o.name = std::move(name);
  o.resource = resource;
  o.duration = engine::TimeDistribution::canonical(engine::Distribution::constant(seconds));
  o.every = every;
  return o;
}

// The seedling cell of scenarios/examples/workcell_by_durations.toml.
WorkcellSpec seedling_cell() {
  WorkcellSpec s;
  s.name = "cell";
  s.resources = {"gantry", "tray_conveyor", "pot_conveyor"};
  s.operations = {op("approach", 0, 0.6),    op("grasp", 0, 0.5),  op("transfer", 0, 1.2),
                  op("plant", 0, 0.4),       op("return", 0, 1.0), op("tray_index", 1, 1.5, 8),
                  op("pot_index", 2, 0.8, 2)};
  s.operations[1].takes = true;
  s.operations[3].delivers = true;
  s.operations[5].after = {{2, 0}};  // after the transfer
  s.operations[0].after = {{5, 1}};  // holds the next approach
  s.operations[6].after = {{3, 0}};  // after the plant
  s.operations[3].after = {{6, 1}};  // holds the next plant
  return s;
}

std::string refusal(const WorkcellSpec& s) {
  try {
    (void)WorkcellPlan(s);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(WorkcellPlan, UnrollsOverTheOperationsCommonPeriod) {
  const WorkcellPlan plan(seedling_cell());
  // lcm(1, 8, 2) = 8 cycles: 5 gantry runs each, one tray index, four pot indexes.
  EXPECT_EQ(plan.cycles(), 8u);
  EXPECT_EQ(plan.instances().size(), 5u * 8 + 1 + 4);
  EXPECT_EQ(plan.items(), 8u);
  EXPECT_EQ(plan.sequence()[0].size(), 40u);
  EXPECT_EQ(plan.sequence()[1].size(), 1u);
  EXPECT_EQ(plan.instances()[plan.sequence()[1][0]].cycle, 7u);
  // The tray index follows the 8th transfer; the first approach waits for the index of the
  // plan cycle before (one token); the pot indexes follow plants 2, 4, 6, 8 and hold plants
  // 3, 5, 7 in the same plan cycle and plant 1 of the next.
  ASSERT_EQ(plan.waits().size(), 10u);
  int tokens = 0;
  for (const auto& w : plan.waits()) tokens += w.tokens;
  EXPECT_EQ(tokens, 2);
  // Every precedence: the waits, and each resource's sequence closed by one token.
  EXPECT_EQ(plan.arcs().size(), 10u + 39 + 1 + 0 + 1 + 3 + 1);
}

TEST(WorkcellPlan, WaitsRaisedInTheOrderTheyAreTakenShareACounter) {
  const WorkcellPlan plan(seedling_cell());
  const std::vector<std::size_t> counter = plan.counters();
  ASSERT_EQ(counter.size(), 10u);
  // By kind: the tray index after the 8th transfer; the first approach after the tray index
  // (one token); the four pot indexes after plants 2, 4, 6 and 8, raised and taken in that
  // order; plants 3, 5 and 7 after the pot index before them; plant 1 after the last (one
  // token, so apart from the three without).
  std::vector<std::vector<std::size_t>> by_counter(5);
  for (std::size_t a = 0; a < counter.size(); ++a) {
    ASSERT_LT(counter[a], 5u);
    by_counter[counter[a]].push_back(a);
  }
  std::vector<std::size_t> sizes;
  for (const auto& members : by_counter) {
    sizes.push_back(members.size());
    for (const std::size_t a : members) {
      const auto &w = plan.waits()[a], &first = plan.waits()[members.front()];
      EXPECT_EQ(plan.instances()[w.from].operation, plan.instances()[first.from].operation);
      EXPECT_EQ(w.tokens, first.tokens);
    }
  }
  std::sort(sizes.begin(), sizes.end());
  EXPECT_EQ(sizes, (std::vector<std::size_t>{1, 1, 1, 3, 4}));
}

TEST(WorkcellPlan, WaitsTakenInAnotherOrderThanRaisedKeepTheirOwnCounters) {
  // The belt's first operation waits for the arm's second, its second for the arm's first:
  // one counter would let the belt's first start after the arm's first.
  WorkcellSpec s;
  s.name = "c";
  s.resources = {"arm", "belt"};
  s.operations = {op("pick", 0, 1), op("turn", 0, 1), op("lift", 1, 1), op("place", 1, 1)};
  s.operations[0].takes = true;
  s.operations[3].delivers = true;
  s.operations[2].after = {{1, 0}};
  s.operations[3].after = {{0, 0}};
  const WorkcellPlan plan(s);
  ASSERT_EQ(plan.waits().size(), 2u);
  EXPECT_NE(plan.counters()[0], plan.counters()[1]);
  // In the same order they share one.
  s.operations[2].after = {{0, 0}};
  s.operations[3].after = {{1, 0}};
  EXPECT_EQ(WorkcellPlan(s).counters(), (std::vector<std::size_t>{0, 0}));
  // With different lags they do not.
  s.operations[3].after[0].lag = engine::Time::seconds(2);
  EXPECT_EQ(WorkcellPlan(s).counters(), (std::vector<std::size_t>{0, 1}));
}

TEST(WorkcellPlan, RefusesWaitsInACircle) {
  WorkcellSpec s;
  s.name = "c";
  s.resources = {"arm", "belt"};
  s.operations = {op("pick", 0, 1), op("place", 1, 1)};
  s.operations[0].takes = true;
  s.operations[1].delivers = true;
  s.operations[0].after = {{1, 0}};
  s.operations[1].after = {{0, 0}};
  EXPECT_EQ(refusal(s),
            "workcell 'c': these operations wait for each other in a circle, none of them on an "
            "earlier cycle, so none can start: place -> pick -> place");
  // Reaching one cycle back breaks the circle.
  s.operations[0].after = {{1, 1}};
  EXPECT_EQ(refusal(s), "accepted");
}

TEST(WorkcellPlan, RefusesWhatCannotRun) {
  WorkcellSpec s = seedling_cell();
  s.operations[3].delivers = false;
  EXPECT_EQ(refusal(s),
            "workcell 'cell': over its 8 cycles the cell takes 8 items and delivers 0; a "
            "workcell must deliver every item it takes, and at least one");
  s = seedling_cell();
  s.operations[5].every = 997;
  s.operations[6].every = 991;
  EXPECT_EQ(refusal(s),
            "workcell 'cell': the operations' 'every' repeat together only after 988027 cycles; "
            "a workcell's pattern may span at most 1000");
  s = seedling_cell();
  s.resources.push_back("idle_arm");
  EXPECT_EQ(refusal(s), "workcell 'cell': resource 'idle_arm' performs no operation");
}

}  // namespace
}  // namespace cropline::models
