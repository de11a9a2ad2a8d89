#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/Container.hpp"
#include "engine/Interrupt.hpp"
#include "engine/Tokens.hpp"

namespace cropline::engine {
namespace {

using namespace literals;

TEST(Tokens, TakeWaitsForAGiveAndTakersAreServedInArrivalOrder) {
  Simulation sim;
  Tokens t(1);
  std::vector<std::string> log;
  auto taker = [&](std::string who, Time after) -> Process {
    co_await sim.delay(after);
    co_await t.take();
    log.push_back(who + " @" + std::to_string(sim.now().to_seconds()));
  };
  sim.start(taker("a", 1_s));  // takes the initial token at once
  sim.start(taker("b", 2_s));
  sim.start(taker("c", 3_s));
  sim.schedule(5_s, [&] {
    EXPECT_EQ(t.count(), 0u);
    EXPECT_TRUE(t.awaited());
    t.give();
    t.give();
    t.give();  // nobody left to take it
  });
  sim.run();
  EXPECT_EQ(log, (std::vector<std::string>{"a @1.000000", "b @5.000000", "c @5.000000"}));
  EXPECT_EQ(t.count(), 1u);
  EXPECT_FALSE(t.awaited());
}

TEST(Tokens, AnInterruptedTakerLeavesTheQueueHavingTakenNothing) {
  Simulation sim;
  Tokens t;
  bool interrupted = false, second_took = false;
  auto first = [&]() -> Process {
    try {
      co_await t.take();
    } catch (const Interrupt&) {
      interrupted = true;
    }
  };
  auto second = [&]() -> Process {
    co_await sim.delay(1_s);
    co_await t.take();
    second_took = true;
  };
  Process p = first();
  sim.start(p);
  sim.start(second());
  sim.schedule(2_s, [&] { p.interrupt(); });
  sim.schedule(3_s, [&] { t.give(); });
  sim.run();
  EXPECT_TRUE(interrupted);
  EXPECT_TRUE(second_took);  // the token went past the one who left
  EXPECT_EQ(t.count(), 0u);
}

// The workcell's waits were containers of unbounded capacity: the same order of events.
TEST(Tokens, ResumeAtTheSameEventsAsAContainerOfWholeUnits) {
  auto run = [](bool tokens) {
    Simulation sim;
    Tokens t(2);
    Container c(sim, "c", 1e18, 2);
    std::vector<double> at;
    auto taker = [&](double every) -> Process {
      for (int i = 0; i < 5; ++i) {
        co_await sim.delay(Time::seconds(every));
        if (tokens) {
          co_await t.take();
        } else {
          co_await c.get(1);
        }
        at.push_back(sim.now().to_seconds());
      }
    };
    auto giver = [&]() -> Process {
      for (int i = 0; i < 10; ++i) {
        co_await sim.delay(1.5_s);
        if (tokens) {
          t.give();
        } else {
          co_await c.put(1);
        }
      }
    };
    sim.start(taker(0.5));
    sim.start(taker(0.7));
    sim.start(giver());
    sim.run();
    return at;
  };
  const std::vector<double> by_tokens = run(true);
  EXPECT_EQ(by_tokens, run(false));
  ASSERT_EQ(by_tokens.size(), 10u);
  // Two initial tokens, then one every 1.5 s to the takers in turn.
  EXPECT_EQ(by_tokens[0], 0.5);
  EXPECT_EQ(by_tokens[1], 0.7);
  EXPECT_EQ(by_tokens[2], 1.5);
  EXPECT_EQ(by_tokens.back(), 12.0);
}

}  // namespace
}  // namespace cropline::engine
