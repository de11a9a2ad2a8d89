#include <vector>

#include <gtest/gtest.h>

#include "engine/Container.hpp"
#include "engine/Simulation.hpp"

namespace cropline::engine {
namespace {

using namespace literals;

TEST(Container, GetWaitsForEnoughAndPutWaitsForRoom) {
  Simulation sim;
  Container hopper(sim, "hopper", 10.0, 2.0);
  std::vector<double> at;
  auto taker = [&]() -> Process {
    co_await hopper.get(5.0);
    at.push_back(sim.now().to_seconds());
  };
  auto filler = [&]() -> Process {
    for (int i = 0; i < 4; ++i) {
      co_await sim.delay(1_s);
      co_await hopper.put(3.0);
    }
  };
  sim.start(taker());
  sim.start(filler());
  sim.run();
  // 2 + 3 = 5 at 1 s: the taker leaves 0; then 3, 6, 9.
  EXPECT_EQ(at, (std::vector<double>{1.0}));
  EXPECT_DOUBLE_EQ(hopper.level(), 9.0);

  Time put_at = Time::max();
  auto overfill = [&]() -> Process {
    co_await hopper.put(4.0);
    put_at = sim.now();
  };
  auto drain = [&]() -> Process {
    co_await sim.delay(2_s);
    co_await hopper.get(3.0);
  };
  sim.start(overfill());
  sim.start(drain());
  sim.run();
  EXPECT_EQ(put_at, sim.now());
  EXPECT_DOUBLE_EQ(hopper.level(), 10.0);
}

TEST(Container, QueueIsStrictlyFirstComeFirstServed) {
  Simulation sim;
  Container c(sim, "c", 100.0);
  std::vector<int> order;
  auto taker = [&](int id, double amount) -> Process {
    co_await c.get(amount);
    order.push_back(id);
  };
  sim.start(taker(1, 50.0));
  sim.start(taker(2, 1.0));  // small, but behind the large one
  auto filler = [&]() -> Process {
    co_await sim.delay(1_s);
    co_await c.put(10.0);
    co_await sim.delay(1_s);
    co_await c.put(45.0);
  };
  sim.start(filler());
  sim.run();
  EXPECT_EQ(order, (std::vector<int>{1, 2}));
  EXPECT_DOUBLE_EQ(c.level(), 4.0);
}

TEST(Container, BadAmountsAreRefused) {
  Simulation sim;
  EXPECT_THROW(Container(sim, "c", 0.0), SimulationError);
  Container c(sim, "c", 5.0);
  try {
    (void)c.put(6.0);
    FAIL();
  } catch (const SimulationError& e) {
    EXPECT_STREQ(e.what(), "container 'c': cannot put 6 (capacity 5)");
  }
  EXPECT_THROW((void)c.get(-1.0), SimulationError);
}

}  // namespace
}  // namespace cropline::engine
