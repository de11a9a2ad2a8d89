// The timed event graph against hand-computed cycle ratios, firings and schedules.

#include <gtest/gtest.h>

#include "scheduling/EventGraph.hpp"
#include "scheduling/SchedulingError.hpp"

namespace cropline::scheduling {
namespace {

EventGraph::Operation op(const char* name, double d) {
  return {name, "r", d, true, ""};
}

// A(2) -> B(3) -> A with one token: a 5 s circuit; C(4) on its own with one token.
EventGraph two_circuits() {
  EventGraph g;
  const auto a = g.add(op("A", 2)), b = g.add(op("B", 3)), c = g.add(op("C", 4));
  g.arc(a, b);
  g.arc(b, a, 1);
  g.arc(c, c, 1);
  g.arc(a, c);
  return g;
}

TEST(EventGraph, CycleTimeIsTheMaximumCycleRatio) {
  const EventGraph::Cycle c = two_circuits().critical_cycle();
  EXPECT_DOUBLE_EQ(c.cycle_time, 5.0);
  EXPECT_EQ(c.operations, (std::vector<std::size_t>{0, 1}));
  EXPECT_DOUBLE_EQ(c.duration, 5.0);
  EXPECT_EQ(c.tokens, 1);
}

TEST(EventGraph, TokensDivideTheCircuitsDuration) {
  // Two items circulate between A(3) and B(5): 8 s for two cycles.
  EventGraph g;
  const auto a = g.add(op("A", 3)), b = g.add(op("B", 5));
  g.arc(a, b, 1);
  g.arc(b, a, 1);
  g.arc(a, a, 1);
  g.arc(b, b, 1);
  const EventGraph::Cycle c = g.critical_cycle();
  EXPECT_DOUBLE_EQ(c.cycle_time, 5.0);  // B alone, one token, is slower than 8 / 2
  EXPECT_EQ(c.operations, (std::vector<std::size_t>{1}));
}

TEST(EventGraph, NearTiedCircuitsAreTold) {
  // Two circuits 1 ms apart, five times closer than Boost's default tolerance of 5 ms.
  EventGraph g;
  const auto a = g.add(op("A", 2.5)), b = g.add(op("B", 2.5));
  const auto c = g.add(op("C", 2.5005)), d = g.add(op("D", 2.5005));
  g.arc(a, b);
  g.arc(b, a, 1);
  g.arc(c, d);
  g.arc(d, c, 1);
  g.arc(a, c);
  const EventGraph::Cycle cyc = g.critical_cycle();
  EXPECT_DOUBLE_EQ(cyc.cycle_time, 5.001);
  EXPECT_EQ(cyc.operations, (std::vector<std::size_t>{2, 3}));
}

TEST(EventGraph, EarliestFiringByHand) {
  const auto x = two_circuits().earliest_starts(3);
  // A at 0, 5, 10; B 2 s after A; C after A and after its own previous run (4 s).
  const double want[3][3] = {{0, 2, 2}, {5, 7, 7}, {10, 12, 12}};
  for (std::size_t k = 0; k < 3; ++k) {
    for (std::size_t v = 0; v < 3; ++v) EXPECT_DOUBLE_EQ(x[k][v].to_seconds(), want[k][v]);
  }
  const EventGraph::Regime r = two_circuits().regime(5.0, 16);
  EXPECT_EQ(r.transient, 0u);
  EXPECT_EQ(r.cyclicity, 1u);
}

TEST(EventGraph, TransientAndCyclicity) {
  // One circuit of two operations holding two tokens, both started at 0: A's starts come
  // 1 s and 3 s apart in turn, 2 s a cycle on average, so the earliest firing repeats every
  // 2 cycles, shifted by 4 s.
  EventGraph g;
  const auto a = g.add(op("A", 3)), b = g.add(op("B", 1));
  g.arc(a, b, 1);
  g.arc(b, a, 1);
  const EventGraph::Cycle c = g.critical_cycle();
  EXPECT_DOUBLE_EQ(c.cycle_time, 2.0);
  const auto x = g.earliest_starts(4);
  EXPECT_DOUBLE_EQ(x[1][0].to_seconds(), 1.0);  // A waits for B's first run (0 + 1)
  EXPECT_DOUBLE_EQ(x[1][1].to_seconds(), 3.0);  // B waits for A's first run (0 + 3)
  EXPECT_DOUBLE_EQ(x[2][0].to_seconds(), 4.0);
  EXPECT_DOUBLE_EQ(x[2][1].to_seconds(), 4.0);
  const EventGraph::Regime r = g.regime(c.cycle_time, 32);
  EXPECT_EQ(r.cyclicity, 2u);
}

TEST(EventGraph, PeriodicOffsetsMeetEveryArc) {
  const EventGraph g = two_circuits();
  const std::vector<double> t = g.periodic_offsets(5.0);
  for (const EventGraph::Arc& a : g.arcs()) {
    EXPECT_GE(t[a.to] + 1e-12, t[a.from] + g.operations()[a.from].duration - 5.0 * a.tokens);
  }
  EXPECT_DOUBLE_EQ(t[0], 0.0);
  EXPECT_DOUBLE_EQ(t[1], 2.0);
  EXPECT_THROW((void)g.periodic_offsets(4.0), SchedulingError);
}

TEST(EventGraph, CircuitWithoutTokensIsADeadlock) {
  EventGraph g;
  const auto a = g.add({"grasp", "arm", 1, true, ""}), b = g.add({"index", "tray", 1, true, ""});
  g.arc(a, b);
  g.arc(b, a);
  try {
    (void)g.critical_cycle();
    FAIL() << "no deadlock reported";
  } catch (const SchedulingError& e) {
    EXPECT_STREQ(e.what(),
                 "deadlock: the circuit grasp (arm) -> index (tray) -> grasp holds no token, so "
                 "none of its operations can ever start");
  }
}

TEST(EventGraph, RefusesBadOperationsAndArcs) {
  EventGraph g;
  EXPECT_THROW((void)g.add({"x", "r", -1, true, ""}), SchedulingError);
  const auto a = g.add(op("A", 1));
  EXPECT_THROW(g.arc(a, 7), SchedulingError);
  EXPECT_THROW((void)g.critical_cycle(), SchedulingError);  // no circuit
}

}  // namespace
}  // namespace cropline::scheduling
