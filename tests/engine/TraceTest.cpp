#include <gtest/gtest.h>

#include "engine/Simulation.hpp"
#include "engine/StateTimer.hpp"
#include "engine/Trace.hpp"

namespace cropline::engine {
namespace {

using namespace literals;

Process station(Simulation& sim, int parts) {
  for (int i = 0; i < parts; ++i) {
    const Time start = sim.now();
    co_await sim.delay(2_s);
    if (Trace* t = sim.trace()) t->record(start, sim.now(), "arm", "grasp", i);
  }
}

TEST(Trace, OffByDefaultAndRecordsWhenAttached) {
  Simulation quiet;
  EXPECT_EQ(quiet.trace(), nullptr);
  quiet.start(station(quiet, 3));
  quiet.run();

  Simulation sim;
  Trace trace;
  sim.set_trace(&trace);
  sim.start(station(sim, 3));
  sim.run();
  ASSERT_EQ(trace.records().size(), 3u);
  EXPECT_EQ(trace.records()[1].start, 2_s);
  EXPECT_EQ(trace.records()[1].end, 4_s);
  EXPECT_EQ(trace.records()[1].resource, "arm");
  EXPECT_EQ(trace.records()[1].activity, "grasp");
  EXPECT_EQ(trace.records()[2].item, 2u);
}

TEST(Trace, ASinkTakesEachRecordAsItComesAndNoneIsKept) {
  Simulation sim;
  std::vector<Time> ends;
  Trace trace([&](const TraceRecord& r) { ends.push_back(r.end); });
  sim.set_trace(&trace);
  sim.start(station(sim, 3));
  sim.run();
  EXPECT_EQ(ends, (std::vector<Time>{2_s, 4_s, 6_s}));
  EXPECT_TRUE(trace.records().empty());
}

TEST(Trace, AStateTimerMarksEachChangeOfState) {
  Trace trace;
  StateTimer timer({"busy", "idle"}, 1, 0_s);
  timer.set(1_s, 0);  // not traced yet
  timer.trace_as(&trace, "press", 2_s);
  timer.set(3_s, 0);  // no change: no mark
  timer.set(4_s, 1);
  ASSERT_EQ(trace.records().size(), 2u);
  EXPECT_EQ(trace.records()[0].activity, "state busy");
  EXPECT_EQ(trace.records()[0].start, 2_s);
  EXPECT_EQ(trace.records()[1].activity, "state idle");
  EXPECT_EQ(trace.records()[1].start, 4_s);
  EXPECT_EQ(trace.records()[1].end, 4_s);
  EXPECT_EQ(trace.records()[1].resource, "press");
  // The timer's shares are as without a trace.
  EXPECT_DOUBLE_EQ(timer.share(0, 4_s), 0.75);
}

}  // namespace
}  // namespace cropline::engine
