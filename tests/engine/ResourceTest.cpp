#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/Resource.hpp"
#include "engine/Simulation.hpp"

namespace cropline::engine {
namespace {

using namespace literals;

TEST(Resource, FifoServesInArrivalOrder) {
  Simulation sim;
  Resource arm(sim, "arm", 1);
  std::vector<std::string> log;
  auto user = [&](std::string name, Time arrive) -> Process {
    co_await sim.delay(arrive);
    auto lease = co_await arm.acquire();
    log.push_back(name + "@" + sim.now().to_string());
    co_await sim.delay(2_s);
  };
  sim.start(user("a", 0_s));
  sim.start(user("b", 1_s));
  sim.start(user("c", 0.5_s));
  sim.run();
  EXPECT_EQ(log, (std::vector<std::string>{"a@0 s", "c@2 s", "b@4 s"}));
}

TEST(Resource, PriorityServesLowestValueFirstThenFifo) {
  Simulation sim;
  Resource arm(sim, "arm", 1, Resource::Discipline::priority);
  std::string order;
  auto user = [&](char name, int prio) -> Process {
    auto lease = co_await arm.acquire(prio);
    order += name;
    co_await sim.delay(1_s);
  };
  sim.start(user('h', 0));  // holds the arm first
  sim.start(user('x', 5));
  sim.start(user('y', 1));
  sim.start(user('z', 5));
  sim.start(user('w', 1));
  sim.run();
  EXPECT_EQ(order, "hywxz");
}

TEST(Resource, CapacityAllowsConcurrentHolders) {
  Simulation sim;
  Resource heads(sim, "heads", 2);
  std::vector<double> starts;
  auto user = [&]() -> Process {
    auto lease = co_await heads.acquire();
    starts.push_back(sim.now().to_seconds());
    co_await sim.delay(3_s);
  };
  for (int i = 0; i < 5; ++i) sim.start(user());
  sim.run();
  EXPECT_EQ(starts, (std::vector<double>{0, 0, 3, 3, 6}));
  EXPECT_EQ(sim.now(), 9_s);
}

TEST(Resource, LeaseCanBeReleasedEarly) {
  Simulation sim;
  Resource arm(sim, "arm");
  Time second = Time::max();
  auto first = [&]() -> Process {
    auto lease = co_await arm.acquire();
    co_await sim.delay(1_s);
    lease.release();
    EXPECT_FALSE(lease.held());
    co_await sim.delay(10_s);
  };
  auto other = [&]() -> Process {
    auto lease = co_await arm.acquire();
    second = sim.now();
  };
  sim.start(first());
  sim.start(other());
  sim.run();
  EXPECT_EQ(second, 1_s);
}

TEST(Resource, ZeroCapacityIsRefused) {
  Simulation sim;
  try {
    Resource r(sim, "ghost", 0);
    FAIL();
  } catch (const SimulationError& e) {
    EXPECT_STREQ(e.what(), "resource 'ghost' needs a capacity of at least 1");
  }
}

}  // namespace
}  // namespace cropline::engine
