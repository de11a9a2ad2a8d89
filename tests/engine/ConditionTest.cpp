#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "engine/Condition.hpp"
#include "engine/Simulation.hpp"

namespace cropline::engine {
namespace {

using namespace literals;

TEST(Condition, AnyOfResumesAtTheFirstEvent) {
  Simulation sim;
  Time resumed = Time::max();
  bool slow_done = true, fast_done = false;
  auto body = [&]() -> Process {
    Event slow = sim.timeout(5_s);
    Event fast = sim.timeout(2_s);
    co_await any_of(slow, fast);
    resumed = sim.now();
    slow_done = slow.processed();
    fast_done = fast.processed();
  };
  sim.start(body());
  sim.run();
  EXPECT_EQ(resumed, 2_s);
  EXPECT_TRUE(fast_done);
  EXPECT_FALSE(slow_done);
}

TEST(Condition, AllOfWaitsForTheLast) {
  Simulation sim;
  Time resumed = Time::max();
  auto body = [&]() -> Process {
    co_await all_of(sim.timeout(1_s), sim.timeout(4_s), sim.timeout(3_s));
    resumed = sim.now();
  };
  sim.start(body());
  sim.run();
  EXPECT_EQ(resumed, 4_s);
}

TEST(Condition, AnyOfWithAnAlreadyProcessedEventTriggersAtOnce) {
  Simulation sim;
  Time resumed = Time::max();
  auto body = [&]() -> Process {
    Event early = sim.timeout(1_s);
    co_await sim.delay(3_s);
    EXPECT_TRUE(early.processed());
    co_await any_of(sim.timeout(10_s), early);
    resumed = sim.now();
  };
  sim.start(body());
  sim.run();
  EXPECT_EQ(resumed, 3_s);
}

TEST(Condition, ProcessesAreEvents) {
  Simulation sim;
  Time resumed = Time::max();
  auto work = [&](Time d) -> Process { co_await sim.delay(d); };
  auto body = [&]() -> Process {
    Process a = work(6_s), b = work(2_s);
    sim.start(a);
    sim.start(b);
    co_await any_of(a.completion(), b.completion());
    resumed = sim.now();
  };
  sim.start(body());
  sim.run();
  EXPECT_EQ(resumed, 2_s);
}

TEST(Condition, AFailedChildFailsTheCondition) {
  Simulation sim;
  std::string caught;
  auto body = [&]() -> Process {
    Event bad = sim.event();
    sim.schedule(1_s, [bad]() mutable { bad.fail(std::runtime_error("no plant in hole")); });
    try {
      co_await any_of(bad, sim.timeout(5_s));
    } catch (const std::runtime_error& e) {
      caught = e.what();
    }
  };
  sim.start(body());
  sim.run();
  EXPECT_EQ(caught, "no plant in hole");
}

TEST(Condition, ManualEventsWakeEveryWaiterInOrder) {
  Simulation sim;
  Event go = sim.event();
  std::string order;
  auto waiter = [&](char c) -> Process {
    co_await go;
    order += c;
  };
  sim.start(waiter('a'));
  sim.start(waiter('b'));
  sim.schedule(2_s, [&] { go.succeed(); });
  sim.run();
  EXPECT_EQ(order, "ab");
  try {
    go.succeed();
    FAIL();
  } catch (const SimulationError& e) {
    EXPECT_STREQ(e.what(), "cannot succeed an event that has already been triggered");
  }
}

TEST(Condition, AFailedEventNobodyWaitsForStopsTheRun) {
  Simulation sim;
  Event e = sim.event();
  sim.schedule(1_s, [&] { e.fail(std::runtime_error("conveyor stopped")); });
  EXPECT_THROW(sim.run(), std::runtime_error);
}

}  // namespace
}  // namespace cropline::engine
