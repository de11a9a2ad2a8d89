#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "engine/Condition.hpp"
#include "engine/Interrupt.hpp"
#include "engine/Resource.hpp"
#include "engine/RunawayError.hpp"
#include "engine/Simulation.hpp"
#include "engine/detail/Kernel.hpp"

namespace cropline::engine {
namespace {

using namespace literals;

TEST(Simulation, CallbacksRunInTimeOrder) {
  Simulation sim;
  std::vector<int> seen;
  sim.schedule(3_s, [&] { seen.push_back(3); });
  sim.schedule(1_s, [&] { seen.push_back(1); });
  sim.schedule(2_s, [&] { seen.push_back(2); });
  sim.run();
  EXPECT_EQ(seen, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(sim.now(), 3_s);
  EXPECT_EQ(sim.events_processed(), 3u);
}

TEST(Simulation, SameTimeAndPriorityRunFirstInFirstOut) {
  Simulation sim;
  std::vector<int> seen;
  for (int i = 0; i < 100; ++i) sim.schedule(5_s, [&, i] { seen.push_back(i); });
  sim.run();
  ASSERT_EQ(seen.size(), 100u);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(seen[i], i);
}

TEST(Simulation, PriorityBreaksTiesBeforeSequence) {
  Simulation sim;
  std::string seen;
  sim.schedule(1_s, [&] { seen += 'n'; });
  sim.schedule(
      1_s, [&] { seen += 'l'; }, priority::late);
  sim.schedule(
      1_s, [&] { seen += 'u'; }, priority::urgent);
  sim.schedule(
      0.5_s, [&] { seen += 'e'; }, priority::late);
  sim.run();
  EXPECT_EQ(seen, "eunl");
}

TEST(Simulation, SchedulingIntoThePastNamesBothTimes) {
  Simulation sim;
  sim.schedule(2_s, [&] {
    try {
      sim.schedule(1.5_s, [] {});
      FAIL() << "expected an error";
    } catch (const SimulationError& e) {
      EXPECT_STREQ(e.what(), "cannot schedule an event at 1.5 s: the clock is already at 2 s");
    }
  });
  sim.run();
  EXPECT_THROW(sim.schedule_in(-1_s, [] {}), SimulationError);
  try {
    (void)sim.delay(-1_s);
  } catch (const SimulationError& e) {
    EXPECT_STREQ(e.what(), "negative delay -1 s");
  }
}

TEST(Simulation, RunUntilStopsBeforeTheEndTimeAndSetsTheClock) {
  Simulation sim;
  int fired = 0;
  sim.schedule(1_s, [&] { ++fired; });
  sim.schedule(2_s, [&] { ++fired; });
  sim.schedule(3_s, [&] { ++fired; });
  sim.run_until(2_s);
  EXPECT_EQ(fired, 1);
  EXPECT_EQ(sim.now(), 2_s);
  sim.run();
  EXPECT_EQ(fired, 3);
}

// A delay whose wake-up would be the next event anyway is taken at once, without the event
// list, within a run; step() takes every event from the list. The same model both ways must
// log the same events at the same times, in the same order, and count as many: equal times
// and priorities (the earlier scheduled first), urgent delays, zero delays, callbacks and an
// interrupt among them.
TEST(Simulation, DelaysTakenAtOnceKeepTheOrderAndCountOfEvents) {
  struct Run {
    std::vector<std::string> log;
    std::uint64_t events = 0;
    Time end;
  };
  const auto model = [](bool stepwise) {
    Simulation sim;
    Run out;
    auto note = [&](const char* who) { out.log.push_back(fmt::format("{} {}", who, sim.now())); };
    auto alone = [&]() -> Process {
      for (int i = 0; i < 12; ++i) {
        co_await sim.delay(0.25_s);
        note("alone");
      }
    };
    auto every_second = [&]() -> Process {
      for (int i = 0; i < 6; ++i) {
        co_await sim.delay(1_s);
        note("second");
      }
    };
    auto urgent = [&]() -> Process {
      for (int i = 0; i < 6; ++i) {
        co_await sim.delay(1_s, priority::urgent);
        note("urgent");
        co_await sim.delay(0_s);
        note("urgent, zero");
      }
    };
    Process interrupted;
    auto interrupted_body = [&]() -> Process {
      for (int i = 0; i < 3; ++i) {
        try {
          co_await sim.delay(2_s);
          note("slept");
        } catch (const Interrupt&) {
          note("interrupted");
        }
      }
    };
    Process a = alone(), b = every_second(), c = urgent();
    interrupted = interrupted_body();
    sim.start(a);
    sim.start(b);
    sim.start(c);
    sim.start(interrupted);
    sim.schedule(2_s, [&] { note("callback"); });
    sim.schedule(3.5_s, [&] {
      note("interrupting");
      interrupted.interrupt();
    });
    if (stepwise) {
      while (sim.step()) {
      }
    } else {
      sim.run();
    }
    out.events = sim.events_processed();
    out.end = sim.now();
    return out;
  };
  const Run run = model(false), stepped = model(true);
  EXPECT_EQ(run.log, stepped.log);
  EXPECT_EQ(run.events, stepped.events);
  EXPECT_EQ(run.end, stepped.end);
  // 12 + 6 + 12 + 3 logged by processes, 2 by callbacks; each process event is one wake-up.
  ASSERT_EQ(run.log.size(), 35u);
  EXPECT_EQ(run.log[2], "alone 0.75 s");
  EXPECT_EQ(run.log[3], "urgent 1 s");        // urgent before the normal wake-ups at 1 s
  EXPECT_EQ(run.log[4], "second 1 s");        // scheduled at 0 s
  EXPECT_EQ(run.log[5], "alone 1 s");         // scheduled at 0.75 s
  EXPECT_EQ(run.log[6], "urgent, zero 1 s");  // scheduled at 1 s
  EXPECT_EQ(run.end, 6_s);
}

// A delay to the time of an event already scheduled at its priority runs after it, as the
// later of the two; an urgent one runs before it.
TEST(Simulation, ADelayToAnEarlierEventsTimeRunsAfterItAtItsPriority) {
  for (const int prio : {priority::normal, priority::urgent}) {
    Simulation sim;
    std::vector<std::string> log;
    sim.schedule(2_s, [&] { log.push_back("callback"); });
    auto body = [&]() -> Process {
      co_await sim.delay(1_s);
      co_await sim.delay(1_s, prio);  // nothing else pending but the callback, also at 2 s
      log.push_back("process");
    };
    sim.start(body());
    sim.run();
    const std::vector<std::string> want = prio == priority::normal
                                              ? std::vector<std::string>{"callback", "process"}
                                              : std::vector<std::string>{"process", "callback"};
    EXPECT_EQ(log, want) << "priority " << prio;
    EXPECT_EQ(sim.now(), 2_s);
  }
}

// Delays of a second, each logged as the time it ends at.
Process log_each_second(Simulation& sim, std::vector<std::string>& log, int seconds) {
  for (int i = 0; i < seconds; ++i) {
    co_await sim.delay(1_s);
    log.push_back(sim.now().to_string());
  }
}

// step() takes one event, also after a run that an error ended midway.
TEST(Simulation, AStepTakesOneEventAfterARunAnErrorEnded) {
  Simulation sim;
  std::vector<std::string> log;
  sim.start(log_each_second(sim, log, 4));
  sim.schedule(0.5_s, [] { throw std::runtime_error("a failing callback"); });
  EXPECT_THROW(sim.run(), std::runtime_error);
  ASSERT_TRUE(sim.step());
  EXPECT_EQ(log, (std::vector<std::string>{"1 s"}));
  EXPECT_EQ(sim.now(), 1_s);
  ASSERT_TRUE(sim.step());
  EXPECT_EQ(log, (std::vector<std::string>{"1 s", "2 s"}));
}

// A wake-up at or past the end of run_until is left for the next run, as every event there is.
TEST(Simulation, ADelayPastTheEndOfARunWaitsForTheNextOne) {
  Simulation sim;
  std::vector<std::string> log;
  sim.start(log_each_second(sim, log, 4));
  sim.run_until(3_s);
  EXPECT_EQ(log, (std::vector<std::string>{"1 s", "2 s"}));
  EXPECT_EQ(sim.now(), 3_s);
  EXPECT_EQ(sim.pending_events(), 1u);
  sim.run_until(3.5_s);
  EXPECT_EQ(log, (std::vector<std::string>{"1 s", "2 s", "3 s"}));
  EXPECT_EQ(sim.now(), 3.5_s);
  sim.run();
  EXPECT_EQ(log.size(), 4u);
  EXPECT_EQ(sim.events_processed(), 5u);  // the start and four wake-ups
}

// A wake-up past the clock's range would wrap into the past, and the run would go round
// forever; it is due at the clock's end instead, which no run reaches.
Process delay_twice(Simulation& sim, Time d, int& done) {
  co_await sim.delay(d);
  ++done;
  co_await sim.delay(d);
  ++done;
}

TEST(Simulation, AnEventPastTheClocksRangeNeverRuns) {
  const Time years = Time::hours(150 * 8760);
  Simulation sim;
  int done = 0, called = 0;
  sim.start(delay_twice(sim, years, done));
  sim.schedule(years, [&] { sim.schedule_in(years, [&] { ++called; }); });
  sim.run_until(Time::hours(200 * 8760));
  EXPECT_EQ(done, 1);
  EXPECT_EQ(sim.now(), Time::hours(200 * 8760));
  EXPECT_EQ(sim.pending_events(), 2u);
  sim.run();
  EXPECT_EQ(done, 1);
  EXPECT_EQ(called, 0);
  EXPECT_EQ(sim.now(), Time::hours(200 * 8760));
  EXPECT_EQ(sim.events_processed(), 3u);  // the start, the first wake-up, the first callback
}

TEST(Simulation, StopEndsTheRunAfterTheEventThatAskedAndTheNextRunGoesOn) {
  Simulation sim;
  std::vector<std::string> log;
  for (int i = 1; i <= 4; ++i) {
    sim.schedule(Time::seconds(i), [&, i] {
      log.push_back(fmt::format("{} s", i));
      if (i == 2) sim.stop();
    });
  }
  // Due at the same instant as the stopping event, after it: left for the next run.
  sim.schedule(2_s, [&] { log.push_back("also 2 s"); });
  sim.run_until(10_s);
  EXPECT_EQ(log, (std::vector<std::string>{"1 s", "2 s"}));
  EXPECT_EQ(sim.now(), 2_s);  // where the event left it, not the end of the run
  EXPECT_EQ(sim.pending_events(), 3u);
  EXPECT_EQ(sim.events_processed(), 2u);
  sim.run();
  EXPECT_EQ(log, (std::vector<std::string>{"1 s", "2 s", "also 2 s", "3 s", "4 s"}));
  EXPECT_EQ(sim.now(), 4_s);
}

TEST(Simulation, AProcessCanStopTheRun) {
  Simulation sim;
  auto body = [&]() -> Process {
    co_await sim.delay(3_s);
    sim.stop();
    co_await sim.delay(1_s);
  };
  Process p = body();
  sim.start(p);
  sim.run();
  EXPECT_EQ(sim.now(), 3_s);
  EXPECT_FALSE(p.finished());
  sim.run();
  EXPECT_EQ(sim.now(), 4_s);
  EXPECT_TRUE(p.finished());
}

TEST(Simulation, AStopOutsideARunOrWithinAStepEndsNoRun) {
  Simulation sim;
  int fired = 0;
  sim.schedule(1_s, [&] {
    ++fired;
    sim.stop();
  });
  sim.schedule(2_s, [&] { ++fired; });
  sim.schedule(3_s, [&] { ++fired; });
  ASSERT_TRUE(sim.step());  // the stop asked for within a step is dropped
  EXPECT_EQ(fired, 1);
  sim.stop();  // and so is one asked for between runs
  sim.run();
  EXPECT_EQ(fired, 3);
  EXPECT_EQ(sim.now(), 3_s);
}

TEST(Simulation, AnErrorNobodyWaitsForWinsOverAStop) {
  Simulation sim;
  auto failing = [&]() -> Process {
    co_await sim.delay(1_s);
    sim.stop();
    throw std::runtime_error("gripper jammed");
  };
  sim.start(failing());
  sim.schedule(2_s, [] {});
  try {
    sim.run();
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "gripper jammed");
  }
  EXPECT_EQ(sim.now(), 1_s);
  sim.run();  // the stop went with the error
  EXPECT_EQ(sim.now(), 2_s);
}

TEST(Simulation, CallbacksMayScheduleMoreAndLargeCapturesWork) {
  Simulation sim;
  std::vector<double> big(100, 1.0);
  double total = 0;
  int count = 0;
  std::function<void()> tick = [&] {
    if (++count < 10) sim.schedule_in(1_s, tick);
  };
  sim.schedule(0_s, tick);
  sim.schedule(1_s, [big, &total] {
    for (double v : big) total += v;
  });
  sim.run();
  EXPECT_EQ(count, 10);
  EXPECT_EQ(total, 100.0);
  EXPECT_EQ(sim.now(), 9_s);
}

TEST(Simulation, ExceptionFromCallbackReachesTheCaller) {
  Simulation sim;
  sim.schedule(1_s, [] { throw std::runtime_error("sensor fault"); });
  sim.schedule(2_s, [] {});
  EXPECT_THROW(
      {
        try {
          sim.run();
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "sensor fault");
          throw;
        }
      },
      std::runtime_error);
  EXPECT_EQ(sim.pending_events(), 1u);  // the rest is still there, and can be run
  sim.run();
  EXPECT_EQ(sim.now(), 2_s);
}

TEST(Simulation, StreamNamesAreTakenOnce) {
  Simulation sim(42, 3);
  RandomStream a = sim.random_stream("arm");
  try {
    (void)sim.random_stream("arm");
    FAIL();
  } catch (const SimulationError& e) {
    EXPECT_STREQ(e.what(), "random stream 'arm' is already taken in this simulation");
  }
  RandomStream same(42, 3, "arm");
  EXPECT_EQ(a.next_u64(), same.next_u64());
}

TEST(Simulation, AClockThatStandsStillStopsTheRun) {
  Simulation sim;
  sim.set_limits(1000, 5000);
  std::function<void()> again;
  again = [&] { sim.schedule_in(Time::zero(), again); };
  sim.schedule(2_s, again);
  try {
    sim.run();
    FAIL();
  } catch (const RunawayError& e) {
    EXPECT_EQ(std::string(e.what()).substr(0, 56),
              "time stands still at 2 s: 5001 events ran without the cl");
  }
}

// A process that yields with zero delays, alone, is caught the same way: its wake-ups go
// through the event list, which counts them, even with nothing else pending.
TEST(Simulation, AProcessThatOnlyYieldsStopsTheRun) {
  Simulation sim;
  sim.set_limits(1000, 5000);
  auto yielding = [&]() -> Process {
    co_await sim.delay(2_s);
    for (;;) co_await sim.delay(Time::zero());
  };
  sim.start(yielding(), "yielder");
  try {
    sim.run();
    FAIL();
  } catch (const RunawayError& e) {
    EXPECT_STREQ(e.what(),
                 "time stands still at 2 s: 5001 events ran without the clock advancing "
                 "(process 'yielder' among them); a duration that rounds to zero, or a loop of "
                 "components handing items on in no time?");
  }
}

TEST(Simulation, EventsThatPileUpStopTheRun) {
  Simulation sim;
  sim.set_limits(100, 1'000'000);
  std::function<void()> twice;
  twice = [&] {
    sim.schedule_in(1_s, twice);
    sim.schedule_in(1_s, twice);
  };
  sim.schedule(0_s, twice);
  try {
    sim.run();
    FAIL();
  } catch (const RunawayError& e) {
    EXPECT_NE(std::string(e.what()).find("100 events are pending at once at 6 s"),
              std::string::npos)
        << e.what();
  }
}

TEST(Simulation, APendingLimitPastTheSequencesIsRefused) {
  Simulation sim;
  try {
    sim.set_limits(40'000'000, 1000);
    FAIL();
  } catch (const SimulationError& e) {
    EXPECT_STREQ(e.what(),
                 "a limit of 40000000 pending events is above the most the kernel can hold, "
                 "33554432");
  }
}

// Workers that share a machine, are interrupted while they wait or work (so stale wake-ups
// stay pending), and wait for the first of two timeouts, among callbacks at tied times with
// all three priorities: who ran when. With `sequence_limit`, the pending entries are
// renumbered whenever the sequence reaches it.
std::vector<std::string> busy_run(std::uint64_t sequence_limit, std::uint64_t& sequence) {
  Simulation sim(3);
  if (sequence_limit != 0) detail::Kernel::limit_sequence(sim, sequence_limit);
  Resource machine(sim, "machine", 2);
  RandomStream rng = sim.random_stream("r");
  std::vector<std::string> log;
  const auto whole_seconds = [&](int most) { return Time::seconds(int(rng.uniform01() * most)); };
  auto worker = [&](int id) -> Process {
    for (int k = 0; k < 40; ++k) {
      try {
        co_await sim.delay(whole_seconds(4));
        auto lease = co_await machine.acquire();
        log.push_back(fmt::format("{} {} took", sim.now(), id));
        co_await any_of(sim.timeout(whole_seconds(3)), sim.timeout(whole_seconds(3)));
      } catch (const Interrupt&) {
        log.push_back(fmt::format("{} {} interrupted", sim.now(), id));
      }
    }
  };
  std::vector<Process> workers;
  for (int id = 0; id < 12; ++id) {
    workers.push_back(worker(id));
    sim.start(workers.back());
  }
  for (int t = 0; t < 150; ++t) {
    for (const int prio : {priority::late, priority::normal, priority::urgent}) {
      sim.schedule(
          Time::seconds(t),
          [&, t, prio] {
            log.push_back(fmt::format("{} callback {}", t, prio));
            Process& w = workers[std::size_t(rng.uniform01() * double(workers.size()))];
            if (prio == priority::normal && !w.finished()) w.interrupt();
          },
          prio);
    }
  }
  sim.run();
  sequence = detail::Kernel::sequence(sim);
  return log;
}

// 450 callbacks are pending at the start: below that limit the entries are renumbered at
// every push, so that new sequences are as small as old ones and would meet a stale entry's.
TEST(Simulation, RenumberingThePendingEntriesChangesNothingThatRuns) {
  std::uint64_t plain = 0;
  const std::vector<std::string> want = busy_run(0, plain);
  EXPECT_GT(want.size(), 900u);
  EXPECT_EQ(plain, 2932u);  // entries pushed in all
  for (const std::uint64_t limit : {64, 500, 1000}) {
    std::uint64_t renumbered = 0;
    EXPECT_EQ(busy_run(limit, renumbered), want) << "renumbered at " << limit;
    EXPECT_LT(renumbered, plain);  // renumbered at least once
  }
}

}  // namespace
}  // namespace cropline::engine
