#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "engine/Interrupt.hpp"
#include "engine/Store.hpp"

namespace cropline::engine {
namespace {

using namespace literals;

TEST(Store, PutWaitsWhileFullGetWaitsWhileEmpty) {
  Simulation sim;
  Store<int> buffer(sim, "buffer", 2);
  std::vector<std::string> log;
  auto producer = [&]() -> Process {
    for (int i = 0; i < 4; ++i) {
      co_await buffer.put(i);
      log.push_back("put " + std::to_string(i) + " @" + sim.now().to_string());
    }
  };
  auto consumer = [&]() -> Process {
    co_await sim.delay(5_s);
    for (int i = 0; i < 4; ++i) {
      const int v = co_await buffer.get();
      log.push_back("got " + std::to_string(v) + " @" + sim.now().to_string());
      co_await sim.delay(1_s);
    }
  };
  sim.start(producer());
  sim.start(consumer());
  sim.run();
  EXPECT_EQ(log,
            (std::vector<std::string>{"put 0 @0 s", "put 1 @0 s", "got 0 @5 s", "put 2 @5 s",
                                      "got 1 @6 s", "put 3 @6 s", "got 2 @7 s", "got 3 @8 s"}));
}

TEST(Store, ItemsGoStraightToAWaitingGetter) {
  Simulation sim;
  Store<std::unique_ptr<std::string>> belt(sim, "belt", 1);
  std::string got;
  Time at = Time::max();
  auto consumer = [&]() -> Process {
    auto item = co_await belt.get();
    got = *item;
    at = sim.now();
  };
  auto producer = [&]() -> Process {
    co_await sim.delay(3_s);
    co_await belt.put(std::make_unique<std::string>("kale 17"));
    EXPECT_TRUE(belt.empty());  // handed over, never stored
  };
  sim.start(consumer());
  sim.start(producer());
  sim.run();
  EXPECT_EQ(got, "kale 17");
  EXPECT_EQ(at, 3_s);
}

TEST(Store, InterruptedPutterLeavesTheQueueAndKeepsOrder) {
  Simulation sim;
  Store<int> s(sim, "s", 1);
  std::vector<int> got;
  auto filler = [&]() -> Process { co_await s.put(0); };
  auto blocked_body = [&]() -> Process {
    try {
      co_await s.put(1);
    } catch (const Interrupt&) {
    }
  };
  Process blocked = blocked_body();
  auto late = [&]() -> Process { co_await s.put(2); };
  auto consumer = [&]() -> Process {
    co_await sim.delay(5_s);
    for (int i = 0; i < 2; ++i) got.push_back(co_await s.get());
  };
  sim.start(filler());
  sim.start(blocked);
  sim.start(late());
  sim.start(consumer());
  sim.schedule(1_s, [&] {
    EXPECT_EQ(s.waiting_putters(), 2u);
    blocked.interrupt();
  });
  sim.run();
  EXPECT_EQ(got, (std::vector<int>{0, 2}));
}

// A put into several stores: the first that accepts now, in their order; else the first to
// accept later, leaving the other stores' queues at once.
TEST(Store, PutIntoSeveralTakesTheFirstThatAccepts) {
  Simulation sim;
  Store<int> a(sim, "a", 1), b(sim, "b", 1);
  const std::array<Store<int>*, 2> both{&a, &b};
  std::vector<std::string> log;
  auto producer = [&]() -> Process {
    for (int i = 0; i < 4; ++i) {
      auto put = Store<int>::PutAwaiter(std::span<Store<int>* const>(both), i);
      co_await put;
      log.push_back(fmt::format("{} into {} @{}", i, put.chosen()->name(), sim.now().to_string()));
    }
  };
  auto drain_b = [&]() -> Process {
    co_await sim.delay(2_s);
    (void)co_await b.get();
    EXPECT_EQ(a.waiting_putters(), 0u);  // the put that b took has left a's queue
    co_await sim.delay(1_s);
    (void)co_await b.get();
  };
  auto drain_a = [&]() -> Process {
    co_await sim.delay(5_s);
    (void)co_await a.get();
  };
  sim.start(producer());
  sim.start(drain_b());
  sim.start(drain_a());
  sim.run();
  EXPECT_EQ(log, (std::vector<std::string>{"0 into a @0 s", "1 into b @0 s", "2 into b @2 s",
                                           "3 into b @3 s"}));
  EXPECT_EQ(a.size(), 0u);
  EXPECT_EQ(b.size(), 1u);
}

TEST(Store, InterruptedPutIntoSeveralLeavesEveryQueue) {
  Simulation sim;
  Store<int> a(sim, "a", 0), b(sim, "b", 0);
  const std::array<Store<int>*, 2> both{&a, &b};
  bool interrupted = false;
  auto body = [&]() -> Process {
    try {
      co_await Store<int>::PutAwaiter(std::span<Store<int>* const>(both), 7);
    } catch (const Interrupt&) {
      interrupted = true;
    }
  };
  Process p = body();
  sim.start(p);
  sim.schedule(1_s, [&] {
    EXPECT_EQ(a.waiting_putters(), 1u);
    EXPECT_EQ(b.waiting_putters(), 1u);
    p.interrupt();
  });
  sim.run();
  EXPECT_TRUE(interrupted);
  EXPECT_EQ(a.waiting_putters(), 0u);
  EXPECT_EQ(b.waiting_putters(), 0u);
}

// A put_made item is stamped once, when the store takes it, and the getter receives it as
// stamped, whichever way it goes in: into room (at 0 s), to a waiting getter (at 2 s), from a
// full store's queue when a get makes room (at 5 s), and handed over at a rendezvous (at 9 s).
TEST(Store, APutMadeItemIsStampedWhenTheStoreTakesIt) {
  struct Tagged {
    int serial = 0;
    Time stamped = Time::max();
    int stamps = 0;
  };
  Simulation sim;
  Store<Tagged> buffer(sim, "buffer", 1), rendezvous(sim, "rendezvous", 0);
  std::vector<Tagged> got;
  int next = 0;
  const auto stamp = [&](Tagged& t) {
    t.serial = ++next;
    t.stamped = sim.now();
    ++t.stamps;
  };
  auto producer = [&]() -> Process {
    co_await buffer.put_made(Tagged{}, stamp);  // room: taken at once, at 0 s
    co_await sim.delay(2_s);
    co_await buffer.put_made(Tagged{}, stamp);      // the getter waits since 1 s: at 2 s
    co_await buffer.put_made(Tagged{}, stamp);      // room at once, at 2 s
    co_await buffer.put_made(Tagged{}, stamp);      // full: waits for the get at 5 s
    co_await rendezvous.put_made(Tagged{}, stamp);  // waits for the getter at 9 s
  };
  auto consumer = [&]() -> Process {
    got.push_back(co_await buffer.get());  // at 0 s
    co_await sim.delay(1_s);
    got.push_back(co_await buffer.get());  // waits to 2 s
    co_await sim.delay(3_s);
    got.push_back(co_await buffer.get());  // at 5 s, letting the waiting put in
    got.push_back(co_await buffer.get());
    co_await sim.delay(4_s);
    got.push_back(co_await rendezvous.get());  // at 9 s
  };
  sim.start(producer());
  sim.start(consumer());
  sim.run();
  ASSERT_EQ(got.size(), 5u);
  const Time expected[] = {0_s, 2_s, 2_s, 5_s, 9_s};
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].serial, static_cast<int>(i) + 1) << i;
    EXPECT_EQ(got[i].stamped, expected[i]) << i;
    EXPECT_EQ(got[i].stamps, 1) << i;
  }
}

TEST(Store, UnboundedByDefault) {
  Simulation sim;
  Store<int> s(sim, "sink");
  auto producer = [&]() -> Process {
    for (int i = 0; i < 1000; ++i) co_await s.put(i);
  };
  sim.start(producer());
  sim.run();
  EXPECT_EQ(s.size(), 1000u);
  EXPECT_EQ(sim.now(), 0_s);
}

TEST(Store, CapacityZeroHandsOverDirectly) {
  Simulation sim;
  Store<int> handover(sim, "handover", 0);
  std::vector<std::string> log;
  auto giver = [&]() -> Process {
    for (int i = 0; i < 2; ++i) {
      co_await handover.put(i);
      log.push_back("given " + std::to_string(i) + " @" + sim.now().to_string());
    }
  };
  auto taker = [&]() -> Process {
    for (int i = 0; i < 2; ++i) {
      co_await sim.delay(3_s);
      const int v = co_await handover.get();
      log.push_back("taken " + std::to_string(v) + " @" + sim.now().to_string());
    }
  };
  sim.start(giver());
  sim.start(taker());
  sim.run();
  EXPECT_EQ(log, (std::vector<std::string>{"taken 0 @3 s", "given 0 @3 s", "taken 1 @6 s",
                                           "given 1 @6 s"}));
  EXPECT_EQ(handover.size(), 0u);
}

// A get is supplied by an item held or, in a hand-over store, by a putter waiting there.
TEST(Store, SuppliedByAnItemOrAWaitingPutter) {
  Simulation sim;
  Store<int> buffer(sim, "buffer", 2), handover(sim, "handover", 0);
  EXPECT_FALSE(buffer.supplied());
  EXPECT_FALSE(handover.supplied());
  auto giver = [&]() -> Process {
    co_await buffer.put(1);
    co_await handover.put(2);
  };
  sim.start(giver());
  sim.run();  // the hand-over's put waits for a getter that never comes
  EXPECT_TRUE(buffer.supplied());
  EXPECT_EQ(handover.size(), 0u);
  EXPECT_TRUE(handover.supplied());
  auto taker = [&]() -> Process {
    EXPECT_EQ(co_await buffer.get(), 1);
    EXPECT_EQ(co_await handover.get(), 2);
  };
  sim.start(taker());
  sim.run();
  EXPECT_FALSE(buffer.supplied());
  EXPECT_FALSE(handover.supplied());
}

TEST(Store, DestroyingTheSimulationWithBlockedPuttersAndGetters) {
  auto sim = std::make_unique<Simulation>();
  auto full = std::make_unique<Store<std::string>>(*sim, "full", 1);
  auto empty = std::make_unique<Store<std::string>>(*sim, "empty", 1);
  auto putter = [&]() -> Process {
    for (;;) co_await full->put(std::string(100, 'x'));
  };
  auto getter = [&]() -> Process { (void)co_await empty->get(); };
  sim->start(putter());
  sim->start(getter());
  sim->run();
  full.reset();  // the stores go first: teardown must not touch them
  empty.reset();
  sim.reset();
}

}  // namespace
}  // namespace cropline::engine
