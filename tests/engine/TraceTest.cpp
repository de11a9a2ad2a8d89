#include <gtest/gtest.h>

#include "engine/Simulation.hpp"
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

}  // namespace
}  // namespace cropline::engine
