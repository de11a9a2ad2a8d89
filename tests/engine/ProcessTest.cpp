#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/Condition.hpp"
#include "engine/Interrupt.hpp"
#include "engine/Resource.hpp"
#include "engine/Simulation.hpp"

namespace cropline::engine {
namespace {

using namespace literals;

Process ticker(Simulation& sim, std::vector<double>& log, Time step, int n) {
  for (int i = 0; i < n; ++i) {
    co_await sim.delay(step);
    log.push_back(sim.now().to_seconds());
  }
}

TEST(Process, DelaysAdvanceTheClock) {
  Simulation sim;
  std::vector<double> log;
  sim.start(ticker(sim, log, 1.5_s, 3));
  sim.run();
  EXPECT_EQ(log, (std::vector<double>{1.5, 3.0, 4.5}));
  EXPECT_EQ(sim.live_processes(), 0u);
}

TEST(Process, StartsRunAtTheCurrentTimeInStartOrder) {
  Simulation sim;
  std::string order;
  auto body = [&](char c) -> Process {
    order += c;
    co_return;
  };
  sim.schedule(1_s, [&] { order += 'x'; });
  sim.start(body('a'));
  sim.start(body('b'));
  sim.run();
  EXPECT_EQ(order, "abx");
}

Process child_work(Simulation& sim, Time d, int& done) {
  co_await sim.delay(d);
  ++done;
}

TEST(Process, WaitingForAnotherProcess) {
  Simulation sim;
  int done = 0;
  Time joined_at;
  Process worker = child_work(sim, 4_s, done);
  sim.start(worker, "worker");
  auto parent = [&]() -> Process {
    co_await worker;
    joined_at = sim.now();
  };
  sim.start(parent());
  sim.run();
  EXPECT_EQ(done, 1);
  EXPECT_EQ(joined_at, 4_s);
  EXPECT_TRUE(worker.finished());
  EXPECT_EQ(worker.name(), "worker");
}

TEST(Process, WaitingForAFinishedProcessContinuesAtOnce) {
  Simulation sim;
  int done = 0;
  Process worker = child_work(sim, 1_s, done);
  sim.start(worker);
  Time joined_at = Time::max();
  auto parent = [&]() -> Process {
    co_await sim.delay(5_s);
    co_await worker;  // finished at 1 s
    joined_at = sim.now();
  };
  sim.start(parent());
  sim.run();
  EXPECT_EQ(joined_at, 5_s);
}

TEST(Process, AwaitingAnUnstartedProcessRunsItAsASubprocess) {
  Simulation sim;
  int done = 0;
  auto parent = [&]() -> Process {
    co_await child_work(sim, 2_s, done);
    co_await child_work(sim, 3_s, done);
  };
  sim.start(parent());
  sim.run();
  EXPECT_EQ(done, 2);
  EXPECT_EQ(sim.now(), 5_s);
}

TEST(Process, ExceptionEscapingAProcessReachesRun) {
  Simulation sim;
  auto failing = [&]() -> Process {
    co_await sim.delay(2_s);
    throw std::runtime_error("gripper jammed");
  };
  sim.start(failing());
  try {
    sim.run();
    FAIL() << "run() must rethrow";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "gripper jammed");
  }
  EXPECT_EQ(sim.now(), 2_s);
}

TEST(Process, ExceptionReachesTheProcessWaitingForIt) {
  Simulation sim;
  std::string caught;
  auto failing = [&]() -> Process {
    co_await sim.delay(1_s);
    throw std::runtime_error("stalk stuck");
  };
  auto parent = [&]() -> Process {
    try {
      co_await failing();
    } catch (const std::runtime_error& e) {
      caught = e.what();
    }
  };
  sim.start(parent());
  EXPECT_NO_THROW(sim.run());
  EXPECT_EQ(caught, "stalk stuck");
}

TEST(Process, InterruptDuringADelay) {
  Simulation sim;
  Time interrupted_at = Time::max();
  std::string cause;
  bool resumed_normally = false;
  auto worker_body = [&]() -> Process {
    try {
      co_await sim.delay(10_s);
      resumed_normally = true;
    } catch (const Interrupt& i) {
      interrupted_at = sim.now();
      cause = *i.cause_as<std::string>();
    }
    co_await sim.delay(1_s);  // the stale 10 s wake-up must not resume this wait
  };
  Process worker = worker_body();
  sim.start(worker);
  sim.schedule(3_s, [&] { worker.interrupt(std::string("breakdown")); });
  sim.run();
  EXPECT_FALSE(resumed_normally);
  EXPECT_EQ(interrupted_at, 3_s);
  EXPECT_EQ(cause, "breakdown");
  EXPECT_TRUE(worker.finished());
  EXPECT_EQ(sim.now(), 10_s);  // the stale entry still surfaces, and is dropped
}

TEST(Process, InterruptDuringAResourceWaitLeavesTheQueue) {
  Simulation sim;
  Resource arm(sim, "arm");
  std::vector<std::string> log;
  auto holder = [&]() -> Process {
    auto lease = co_await arm.acquire();
    co_await sim.delay(5_s);
    log.push_back("holder done " + sim.now().to_string());
  };
  auto waiter_body = [&]() -> Process {
    try {
      auto lease = co_await arm.acquire();
      log.push_back("waiter got arm");
    } catch (const Interrupt&) {
      log.push_back("waiter interrupted " + sim.now().to_string());
    }
  };
  Process waiter = waiter_body();
  auto third = [&]() -> Process {
    auto lease = co_await arm.acquire();
    log.push_back("third got arm " + sim.now().to_string());
  };
  sim.start(holder());
  sim.start(waiter);
  sim.start(third());
  sim.schedule(2_s, [&] {
    EXPECT_EQ(arm.queue_length(), 2u);
    waiter.interrupt();
    EXPECT_EQ(arm.queue_length(), 1u);
  });
  sim.run();
  EXPECT_EQ(log, (std::vector<std::string>{"waiter interrupted 2 s", "holder done 5 s",
                                           "third got arm 5 s"}));
  EXPECT_EQ(arm.in_use(), 0u);
}

TEST(Process, InterruptReleasesTheLeaseOfTheInterruptedScope) {
  Simulation sim;
  Resource arm(sim, "arm");
  Time second_got = Time::max();
  auto worker_body = [&]() -> Process {
    try {
      auto lease = co_await arm.acquire();
      co_await sim.delay(10_s);
    } catch (const Interrupt&) {
    }
    co_await sim.delay(100_s);
  };
  Process worker = worker_body();
  auto other = [&]() -> Process {
    auto lease = co_await arm.acquire();
    second_got = sim.now();
  };
  sim.start(worker);
  sim.start(other());
  sim.schedule(4_s, [&] { worker.interrupt(); });
  sim.run();
  EXPECT_EQ(second_got, 4_s);
}

TEST(Process, InterruptAfterAGrantIsDeliveredAtTheNextWait) {
  Simulation sim;
  Resource arm(sim, "arm");
  std::vector<std::string> log;
  Process waiter;
  auto holder = [&]() -> Process {
    {
      auto lease = co_await arm.acquire();
      co_await sim.delay(1_s);
    }
    // The waiter has been granted the arm but has not run yet: the interrupt must not lose it.
    waiter.interrupt();
  };
  auto waiter_body = [&]() -> Process {
    auto lease = co_await arm.acquire();
    log.push_back("granted, in use " + std::to_string(arm.in_use()));
    try {
      co_await sim.delay(3_s);
    } catch (const Interrupt&) {
      log.push_back("interrupted at " + sim.now().to_string());
    }
  };
  waiter = waiter_body();
  sim.start(holder());
  sim.start(waiter);
  sim.run();
  EXPECT_EQ(log, (std::vector<std::string>{"granted, in use 1", "interrupted at 1 s"}));
  EXPECT_EQ(arm.in_use(), 0u);
}

TEST(Process, InterruptsQueuedTogetherAreDeliveredOneAWaitInOrder) {
  Simulation sim;
  std::vector<std::string> log;
  auto worker_body = [&]() -> Process {
    for (int i = 0; i < 3; ++i) {
      try {
        co_await sim.delay(10_s);
        log.push_back("slept to " + sim.now().to_string());
      } catch (const Interrupt& e) {
        log.push_back(*e.cause_as<std::string>() + " at " + sim.now().to_string());
      }
    }
  };
  Process worker = worker_body();
  sim.start(worker, "press");
  sim.schedule(3_s, [&] {
    worker.interrupt(std::string("first"));
    worker.interrupt(std::string("second"));
  });
  sim.run();
  // The second waits in the queue and stops the next wait before it starts; the third wait,
  // with nothing queued, runs its whole delay.
  EXPECT_EQ(log, (std::vector<std::string>{"first at 3 s", "second at 3 s", "slept to 13 s"}));
  EXPECT_EQ(worker.name(), "press");
}

TEST(Process, InterruptErrorsNameTheProcess) {
  Simulation sim;
  auto p_body = [&]() -> Process { co_await sim.delay(1_s); };
  Process p = p_body();
  try {
    p.interrupt();
    FAIL();
  } catch (const SimulationError& e) {
    EXPECT_STREQ(e.what(), "cannot interrupt a process that has not been started");
  }
  sim.start(p, "gantry");
  sim.run();
  try {
    p.interrupt();
    FAIL();
  } catch (const SimulationError& e) {
    EXPECT_STREQ(e.what(), "cannot interrupt process 'gantry': it has finished");
  }
  Process self;
  auto self_body = [&]() -> Process {
    self.interrupt();
    co_return;
  };
  self = self_body();
  sim.start(self, "selfish");
  try {
    sim.run();
    FAIL();
  } catch (const SimulationError& e) {
    EXPECT_STREQ(e.what(), "process 'selfish' cannot interrupt itself");
  }
  EXPECT_THROW(sim.start(p), SimulationError);
}

TEST(Process, DestroyingASimulationWithSuspendedProcessesFreesThem) {
  // Coroutine lambdas are named so that their captures outlive the frames that use them.
  // Run under AddressSanitizer, this leaks nothing and touches nothing freed.
  auto sim = std::make_unique<Simulation>();
  Resource arm(*sim, "arm");
  auto holder = [&]() -> Process {
    auto lease = co_await arm.acquire();
    co_await sim->delay(100_s);
  };
  auto waiter = [&]() -> Process {
    auto lease = co_await arm.acquire();
    std::vector<int> big(1000, 1);
    co_await sim->delay(1_s);
  };
  auto sleeper = [&]() -> Process {
    auto e = sim->event();
    co_await e;
  };
  for (int i = 0; i < 3; ++i) sim->start(holder());
  for (int i = 0; i < 3; ++i) sim->start(waiter());
  sim->start(sleeper());
  sim->schedule(500_s, [] {});
  sim->run_until(10_s);
  EXPECT_EQ(sim->live_processes(), 7u);
  sim.reset();
}

TEST(Process, UnstartedProcessIsFreedWithItsHandle) {
  Simulation sim;
  bool ran = false;
  {
    auto p_body = [&]() -> Process {
      ran = true;
      co_return;
    };
    Process p = p_body();
  }
  sim.run();
  EXPECT_FALSE(ran);
}

}  // namespace
}  // namespace cropline::engine
