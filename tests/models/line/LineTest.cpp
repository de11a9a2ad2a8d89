// Lines of the equipment models against exact results.
//
// Tolerances: each check runs R independent replications and asserts that the exact value lies
// inside the 99 % Student t interval of the replication means, and that the interval is
// narrower than 3 % of the exact value (so a wrong model cannot hide in noise). Run lengths
// were sized from the asymptotic variance of the output count: for the unreliable machine the
// renewal-reward argument gives Var(N(T) / T) = Var(W / 2 - theta (W + D)) / E[W + D] / T
// = 1.13 / T per part^2/s^2, so T = 5e4 s gives 1 % per replication.

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "engine/ConfidenceInterval.hpp"
#include "models/analysis/MarkovLine.hpp"
#include "models/equipment/MachineState.hpp"
#include "models/line/Components.hpp"
#include "models/line/Line.hpp"
#include "tests/models/line/LineTestSupport.hpp"

namespace cropline::models {
namespace {

using engine::ConfidenceInterval;
using engine::Distribution;
using engine::Simulation;
using engine::Time;
using namespace engine::literals;

// Saturated source -> m0 -> b0 -> m1 -> ... -> sink, exponential stations.
LineSpec exponential_line(const std::vector<double>& rates, const std::vector<std::size_t>& caps) {
  LineSpec s;
  s.components.push_back(Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}});
  std::string prev = "feed";
  for (std::size_t i = 0; i < rates.size(); ++i) {
    const std::string m = fmt::format("m{}", i);
    s.components.push_back(
        Station::Spec{m, engine::in_seconds(Distribution::exponential(1 / rates[i])), 1, {}, {}});
    s.transfers.push_back({prev, m});
    prev = m;
    if (i < caps.size() && caps[i] > 0) {
      const std::string b = fmt::format("b{}", i);
      s.components.push_back(Buffer::Spec{b, caps[i]});
      s.transfers.push_back({prev, b});
      prev = b;
    }
  }
  s.components.push_back(Sink::Spec{"out"});
  s.transfers.push_back({prev, "out"});
  return s;
}

std::vector<LineResult> replicate(const LineSpec& spec, int reps, Time warmup, Time window) {
  std::vector<LineResult> out;
  for (int r = 0; r < reps; ++r) {
    Simulation sim(424242, static_cast<std::uint64_t>(r));
    Line line(sim, spec);
    out.push_back(line.run({warmup, window, std::nullopt}));
  }
  return out;
}

ConfidenceInterval throughput_ci(const std::vector<LineResult>& results) {
  std::vector<double> per_s;
  for (const auto& r : results) per_s.push_back(r.throughput_per_h / 3600.0);
  return ConfidenceInterval::student_t(per_s, 0.99);
}

void expect_covers(const ConfidenceInterval& ci, double exact) {
  EXPECT_TRUE(ci.contains(exact)) << "exact " << exact << " outside [" << ci.lower() << ", "
                                  << ci.upper() << "]";
  EXPECT_LT(ci.half_width, 0.03 * exact);
}

// Poisson arrivals (mean interarrival in s) -> an unbounded queue -> `server` -> a sink.
LineSpec poisson_queue(double interarrival, Station::Spec server) {
  LineSpec s;
  const std::string name = server.name;
  s.components = {Source::Spec{"arrivals",
                               Source::Mode::interarrival,
                               engine::in_seconds(Distribution::exponential(interarrival)),
                               {},
                               {}},
                  Buffer::Spec{"queue", Buffer::unbounded}, std::move(server), Sink::Spec{"out"}};
  s.transfers = {{"arrivals", "queue"}, {"queue", name}, {name, "out"}};
  return s;
}

Station::Spec exponential_server(const std::string& name, double mean, std::size_t servers = 1) {
  return Station::Spec{name, engine::in_seconds(Distribution::exponential(mean)), servers, {}, {}};
}

// Measuring a run in intervals (for a warm-up study) reads the line and changes nothing in
// it: every result is the same to the bit, with one event more per interval after the first.
// The intervals after the warm-up add up to the window's results.
TEST(Line, MeasuringARunInIntervalsChangesNothingInIt) {
  const LineSpec spec = exponential_line({1.0, 1.1, 1.0}, {1, 2});
  const auto run = [&](std::uint32_t intervals) {
    Simulation sim(424242, 3);
    Line line(sim, spec);
    return line.run({100_s, 1000_s, std::nullopt, intervals});
  };
  const LineResult plain = run(0), measured = run(110);
  EXPECT_EQ(measured.completed, plain.completed);
  EXPECT_EQ(measured.throughput_per_h, plain.throughput_per_h);
  EXPECT_EQ(measured.wip, plain.wip);
  EXPECT_EQ(measured.time_in_system_s, plain.time_in_system_s);
  // The meter takes no event of its own.
  EXPECT_EQ(measured.events, plain.events);
  ASSERT_EQ(measured.machines.size(), plain.machines.size());
  for (std::size_t m = 0; m < plain.machines.size(); ++m) {
    EXPECT_EQ(measured.machines[m].shares, plain.machines[m].shares) << plain.machines[m].name;
  }
  EXPECT_TRUE(plain.intervals.empty());
  ASSERT_EQ(measured.intervals.size(), 110u);
  EXPECT_DOUBLE_EQ(measured.interval_s, 10.0);
  std::uint64_t completed = 0;
  double wip = 0;
  for (std::size_t k = 10; k < 110; ++k) {
    completed += measured.intervals[k].completed;
    wip += measured.intervals[k].wip / 100;
  }
  EXPECT_EQ(completed, plain.completed);
  EXPECT_NEAR(wip, plain.wip, 1e-12 * plain.wip);
  EXPECT_GT(measured.intervals[0].completed, 0u);
}

TEST(Line, TwoMachinesWithAFiniteBufferMatchTheMarkovChain) {
  const MarkovLine exact({1.0, 1.2}, {2});
  const auto results = replicate(exponential_line({1.0, 1.2}, {2}), 10, 1000_s, 20000_s);
  expect_covers(throughput_ci(results), exact.throughput());
  // The first machine's blocked share too.
  std::vector<double> blocked;
  for (const auto& r : results) blocked.push_back(r.machines[1].shares[MachineState::blocked]);
  const auto ci = ConfidenceInterval::student_t(blocked, 0.99);
  EXPECT_TRUE(ci.contains(exact.blocked()[0])) << exact.blocked()[0] << " vs " << ci.mean;
}

TEST(Line, ThreeStationsWithBuffersMatchTheMarkovChain) {
  const MarkovLine exact({1.0, 1.1, 1.0}, {1, 2});
  expect_covers(
      throughput_ci(replicate(exponential_line({1.0, 1.1, 1.0}, {1, 2}), 10, 1000_s, 20000_s)),
      exact.throughput());
}

// A buffer's time-average content in front of an M/M/1 station at rho = 0.5 is the queue
// length Lq = rho^2 / (1 - rho) = 0.5. The time average of the number in an M/M/1 system has
// asymptotic variance 2 rho (1 + rho) / (mu (1 - rho)^4) = 24 per second (Whitt), so 2e5 s
// give a standard deviation of about 0.011 per replication: the 99 % interval of 10 is
// about 2 % of Lq.
TEST(Line, ABuffersMeanContentIsTheQueueLength) {
  const LineSpec s = poisson_queue(2.0, exponential_server("server", 1.0));
  std::vector<double> mean, full, empty;
  for (const auto& r : replicate(s, 10, 1000_s, 200000_s)) {
    const LineResult::Content& c = r.buffers.at("queue");
    mean.push_back(c.mean);
    full.push_back(c.full_share);
    empty.push_back(c.empty_share);
    // Poisson arrivals at 0.5 per s: 1e5 in the window, within 4 standard deviations.
    EXPECT_NEAR(double(r.counts.at("arrivals")), 1e5, 4 * std::sqrt(1e5));
    EXPECT_EQ(r.counts.at("out"), r.completed);
    EXPECT_GE(c.max, 10.0);  // an unbounded queue at rho 0.5 reaches 10 in 2e5 s
  }
  expect_covers(ConfidenceInterval::student_t(mean, 0.99), 0.5);
  // The queue is empty while at most one item is in the system: 1 - rho^2 = 0.75.
  expect_covers(ConfidenceInterval::student_t(empty, 0.99), 0.75);
  EXPECT_EQ(*std::max_element(full.begin(), full.end()), 0.0);  // never full: unbounded
}

TEST(Line, NoBufferMeansDirectHandOver) {
  const MarkovLine exact({1.0, 1.0}, {0});
  expect_covers(throughput_ci(replicate(exponential_line({1.0, 1.0}, {0}), 10, 1000_s, 20000_s)),
                exact.throughput());
}

TEST(Line, UnreliableMachineLosesTheRepairShare) {
  LineSpec s;
  BreakdownSpec b{engine::in_seconds(Distribution::exponential(300)),
                  engine::in_seconds(Distribution::exponential(30)), BreakdownSpec::Clock::working,
                  BreakdownSpec::AfterRepair::resume};
  s.components = {Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}},
                  Station::Spec{"m", engine::in_seconds(Distribution::constant(2.0)), 1, b, {}},
                  Sink::Spec{"out"}};
  s.transfers = {{"feed", "m"}, {"m", "out"}};
  const auto results = replicate(s, 10, 1000_s, 50000_s);
  expect_covers(throughput_ci(results), 0.5 * 300.0 / 330.0);
  std::vector<double> failed;
  for (const auto& r : results) failed.push_back(r.machines[1].shares[MachineState::failed]);
  EXPECT_NEAR(ConfidenceInterval::student_t(failed).mean, 30.0 / 330.0, 0.01);
}

// Two failure modes on a 2 s machine's working clock: a jam every 300 s of work (cleared in
// 30 s) and a blade change every 600 s of work (120 s). Each second of work brings 30 / 300 +
// 120 / 600 = 0.3 s of repair on average, so a part takes 2 x 1.3 s and the machine makes
// 0.5 / 1.3 parts a second, failed 0.3 / 1.3 of the time; one mode of the same total repair
// share (30 s every 100 s) would give the same rate. (1e6 s a replication: the repairs of
// 120 s make the failed share noisy.)
TEST(Line, FailureModesOnOneClockAddTheirRepairShares) {
  LineSpec s;
  BreakdownSpec jam{engine::in_seconds(Distribution::exponential(300)),
                    engine::in_seconds(Distribution::exponential(30)),
                    BreakdownSpec::Clock::working, BreakdownSpec::AfterRepair::resume};
  BreakdownSpec blade{engine::in_seconds(Distribution::exponential(600)),
                      engine::in_seconds(Distribution::exponential(120)),
                      BreakdownSpec::Clock::working, BreakdownSpec::AfterRepair::resume};
  blade.mode = "blade";
  Station::Spec m{"m", engine::in_seconds(Distribution::constant(2.0)), 1, jam, {}};
  m.failure_modes = {blade};
  s.components = {Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}}, m, Sink::Spec{"out"}};
  s.transfers = {{"feed", "m"}, {"m", "out"}};
  const auto results = replicate(s, 10, 1000_s, 1000000_s);
  expect_covers(throughput_ci(results), 0.5 / 1.3);
  std::vector<double> failed;
  for (const auto& r : results) failed.push_back(r.machines[1].shares[MachineState::failed]);
  expect_covers(ConfidenceInterval::student_t(failed, 0.99), 0.3 / 1.3);
}

// The same two modes in calendar time: each falls due its time to failure after its last
// repair's end, whatever the machine does, and one that falls due while the machine is down
// for the other lengthens that repair by its own. So the machine is down the sum of the
// modes' shares, 30 / 330 + 120 / 720 = 0.2576 of the time.
TEST(Line, CalendarFailureModesAddTheirDownTime) {
  LineSpec s;
  BreakdownSpec jam{engine::in_seconds(Distribution::exponential(300)),
                    engine::in_seconds(Distribution::exponential(30)),
                    BreakdownSpec::Clock::calendar, BreakdownSpec::AfterRepair::resume};
  BreakdownSpec blade{engine::in_seconds(Distribution::exponential(600)),
                      engine::in_seconds(Distribution::exponential(120)),
                      BreakdownSpec::Clock::calendar, BreakdownSpec::AfterRepair::resume};
  blade.mode = "blade";
  Station::Spec m{"m", engine::in_seconds(Distribution::constant(2.0)), 1, jam, {}};
  m.failure_modes = {blade};
  s.components = {Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}}, m, Sink::Spec{"out"}};
  s.transfers = {{"feed", "m"}, {"m", "out"}};
  std::vector<double> failed;
  for (const auto& r : replicate(s, 10, 1000_s, 1000000_s)) {
    failed.push_back(r.machines[1].shares[MachineState::failed]);
  }
  expect_covers(ConfidenceInterval::student_t(failed, 0.99), 30.0 / 330 + 120.0 / 720);
}

TEST(Line, CalendarBreakdownsInterruptWhateverTheMachineDoes) {
  // Time-dependent failures hit a starved or blocked machine too; with resume, the long-run
  // rate of a saturated machine is 1/2 per s times its up share, MTBF / (MTBF + MTTR).
  LineSpec s;
  BreakdownSpec b{engine::in_seconds(Distribution::exponential(300)),
                  engine::in_seconds(Distribution::exponential(30)), BreakdownSpec::Clock::calendar,
                  BreakdownSpec::AfterRepair::resume};
  s.components = {Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}},
                  Station::Spec{"m", engine::in_seconds(Distribution::constant(2.0)), 1, b, {}},
                  Sink::Spec{"out"}};
  s.transfers = {{"feed", "m"}, {"m", "out"}};
  expect_covers(throughput_ci(replicate(s, 10, 1000_s, 50000_s)), 0.5 * 300.0 / 330.0);
}

TEST(Line, AfterRepairPartsResumeRestartOrAreScrapped) {
  // Working-time failures every 300 s on average, 30 s repairs, 20 s parts: a failure hits a
  // part one time in 16 or so. Scrap: every failure costs exactly one part. Restart: the work
  // already done on the part is lost, so fewer parts come out than with resume.
  auto run = [](BreakdownSpec::AfterRepair after) {
    LineSpec s;
    BreakdownSpec b{engine::in_seconds(Distribution::exponential(300)),
                    engine::in_seconds(Distribution::exponential(30)),
                    BreakdownSpec::Clock::working, after};
    s.components = {Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}},
                    Station::Spec{"m", engine::in_seconds(Distribution::constant(20.0)), 1, b, {}},
                    Sink::Spec{"out"}};
    s.transfers = {{"feed", "m"}, {"m", "out"}};
    Simulation sim(5);
    Line line(sim, s);
    return line.run({0_s, 200000_s, std::nullopt});
  };
  const LineResult resume = run(BreakdownSpec::AfterRepair::resume);
  const LineResult restart = run(BreakdownSpec::AfterRepair::restart);
  const LineResult scrap = run(BreakdownSpec::AfterRepair::scrap);
  EXPECT_EQ(resume.scrapped, 0u);
  EXPECT_GT(scrap.scrapped, 100u);
  EXPECT_LT(restart.completed, resume.completed);
  // Resume loses only the repair time: 200000 s x 300 / 330 / 20 s a part, within 2 % (the
  // count's relative sd over this window is about 0.7 %).
  EXPECT_NEAR(static_cast<double>(resume.completed), 200000.0 * 300 / 330 / 20,
              0.02 * 200000.0 * 300 / 330 / 20);
}

double share_of(const LineResult& r, const std::string& name, MachineState state) {
  for (const auto& m : r.machines) {
    if (m.name == name) return m.shares[state];
  }
  ADD_FAILURE() << "no machine " << name;
  return 0;
}

// A washer (0.5 s) feeding two packers (2 s and 3 s) without buffers. Round robin alternates,
// so the slower packer paces every pair: 2 items per 3 s, packer a busy 2 s of every 3 and the
// washer blocked 2 s. First available (and priority) gives each packer the next item the
// moment it frees, the washer having one ready: both stay busy, 1/2 + 1/3 = 5/6 items per s.
TEST(Line, RoutesShareTheWorkAsTheirRulesSay) {
  auto run = [](RouteRule rule) {
    LineSpec s = split_line(rule, 0.5);
    if (rule == RouteRule::priority) s.transfers[2].priority = 1;
    Simulation sim(3);
    Line line(sim, s);
    return line.run({60_s, 6000_s, std::nullopt});
  };
  // Within the window's edges: at most one item in progress at each end.
  const LineResult rr = run(RouteRule::round_robin);
  EXPECT_NEAR(double(rr.completed), 6000.0 * 2 / 3, 2);
  EXPECT_NEAR(share_of(rr, "pack_a", MachineState::busy), 2.0 / 3, 1e-3);
  EXPECT_NEAR(share_of(rr, "pack_b", MachineState::busy), 1.0, 1e-3);
  EXPECT_NEAR(share_of(rr, "wash", MachineState::blocked), 2.0 / 3, 1e-3);
  for (const RouteRule rule : {RouteRule::first_available, RouteRule::priority}) {
    const LineResult fa = run(rule);
    EXPECT_NEAR(double(fa.completed), 6000.0 * 5 / 6, 2) << RouteRules::name(rule);
    EXPECT_NEAR(share_of(fa, "pack_a", MachineState::busy), 1.0, 1e-3);
    EXPECT_NEAR(share_of(fa, "pack_b", MachineState::busy), 1.0, 1e-3);
  }
}

// The same washer and packers with a buffer of 3 in front of each packer. Shortest queue sends
// each item to the emptier buffer, so neither packer runs dry while the washer (twice as fast
// as both together need) keeps up: 5/6 items per s, as first available. Round robin still lets
// the slower packer pace every pair, 2/3 per s, however large the buffers.
TEST(Line, ShortestQueueKeepsBothBufferedPackersBusy) {
  auto run = [](RouteRule rule) {
    LineSpec s = split_line(rule, 0.5);
    s.components.push_back(Buffer::Spec{"queue_a", 3});
    s.components.push_back(Buffer::Spec{"queue_b", 3});
    s.transfers = {{"feed", "wash"},      {"wash", "queue_a"},   {"wash", "queue_b"},
                   {"queue_a", "pack_a"}, {"queue_b", "pack_b"}, {"pack_a", "out"},
                   {"pack_b", "out"}};
    Simulation sim(3);
    Line line(sim, s);
    return line.run({60_s, 6000_s, std::nullopt});
  };
  const LineResult sq = run(RouteRule::shortest_queue);
  EXPECT_NEAR(double(sq.completed), 6000.0 * 5 / 6, 2);
  EXPECT_NEAR(share_of(sq, "pack_a", MachineState::busy), 1.0, 1e-3);
  EXPECT_NEAR(share_of(sq, "pack_b", MachineState::busy), 1.0, 1e-3);
  const LineResult rr = run(RouteRule::round_robin);
  EXPECT_NEAR(double(rr.completed), 6000.0 * 2 / 3, 2);
}

// Poisson arrivals at 1 per s split by probability 0.3 / 0.7 into two M/M/1 queues (service
// rates 0.6 and 1.0 per s): thinning a Poisson stream leaves each queue M/M/1 at the thinned
// rate, so the servers are busy 0.5 and 0.7 of the time and the second queue holds
// Lq = 0.7^2 / 0.3 = 1.633 on average. Its time-average number in system has asymptotic
// variance 2 rho (1 + rho) / (mu (1 - rho)^4) = 294 per s (Whitt), so 2e5 s give a standard
// deviation of 0.038 per replication, and the 99 % interval of 10 is 2.4 % of Lq.
TEST(Line, ASplitByProbabilityMakesTwoMM1Queues) {
  LineSpec s;
  s.components = {
      Source::Spec{"arrivals",
                   Source::Mode::interarrival,
                   engine::in_seconds(Distribution::exponential(1.0)),
                   {},
                   {}},
      Buffer::Spec{"queue_a", Buffer::unbounded},
      Station::Spec{"a", engine::in_seconds(Distribution::exponential(1 / 0.6)), 1, {}, {}},
      Buffer::Spec{"queue_b", Buffer::unbounded},
      Station::Spec{"b", engine::in_seconds(Distribution::exponential(1.0)), 1, {}, {}},
      Sink::Spec{"out"}};
  s.transfers = {{"arrivals", "queue_a", 0.3},
                 {"arrivals", "queue_b", 0.7},
                 {"queue_a", "a"},
                 {"queue_b", "b"},
                 {"a", "out"},
                 {"b", "out"}};
  s.routes["arrivals"] = RouteRule::probability;
  std::vector<double> busy_a, busy_b, lq_b;
  for (const auto& r : replicate(s, 10, 1000_s, 200000_s)) {
    busy_a.push_back(share_of(r, "a", MachineState::busy));
    busy_b.push_back(share_of(r, "b", MachineState::busy));
    lq_b.push_back(r.buffers.at("queue_b").mean);
  }
  expect_covers(ConfidenceInterval::student_t(busy_a, 0.99), 0.5);
  expect_covers(ConfidenceInterval::student_t(busy_b, 0.99), 0.7);
  expect_covers(ConfidenceInterval::student_t(lq_b, 0.99), 0.49 / 0.3);
}

// Bernoulli feedback: Poisson arrivals at 0.5 per s, one exponential server at 1 per s, and a
// quarter of the items sent back to the end of the queue for rework. By Jackson's theorem the
// server sees Poisson arrivals at 0.5 / 0.75 = 2/3 per s and the number in the system is that
// of an M/M/1 queue at rho = 2/3: Lq = rho^2 / (1 - rho) = 4/3, L = 2, so an item spends
// L / lambda = 4 s in the system (Little), and good items leave at lambda. The number in the
// system is a birth-death chain with births at 0.5 and deaths at 1 x 0.75 per s, whose time
// average has asymptotic variance 2 rho (1 + rho) / (0.75 (1 - rho)^4) = 240 per s: 4e5 s
// give a standard deviation of 0.024 per replication, and the 99 % interval of 10 is 1.9 %
// of Lq.
TEST(Line, BernoulliFeedbackIsAnMM1QueueAtTheInflatedRate) {
  LineSpec s = poisson_queue(2.0, exponential_server("server", 1.0));
  s.transfers.back().weight = 0.75;
  s.transfers.push_back({"server", "queue", 0.25});
  s.routes["server"] = RouteRule::probability;
  std::vector<double> lq, busy, sojourn, rate;
  for (const auto& r : replicate(s, 10, 1000_s, 400000_s)) {
    lq.push_back(r.buffers.at("queue").mean);
    busy.push_back(share_of(r, "server", MachineState::busy));
    sojourn.push_back(r.time_in_system_s);
    rate.push_back(r.throughput_per_h / 3600);
  }
  expect_covers(ConfidenceInterval::student_t(lq, 0.99), 4.0 / 3);
  expect_covers(ConfidenceInterval::student_t(busy, 0.99), 2.0 / 3);
  expect_covers(ConfidenceInterval::student_t(sojourn, 0.99), 4.0);
  expect_covers(ConfidenceInterval::student_t(rate, 0.99), 0.5);
}

// Two classes of Poisson arrivals (0.3 and 0.4 per s) queue apart and merge by priority into
// one exponential server (1 per s): a non-preemptive priority M/M/1 queue. Each class's items
// wait in an unbounded buffer and then in a feeder of no duration, which holds the item it
// offers (blocked) until the server takes it, so a class's queue is its buffer plus its
// feeder's blocked share. Cobham's formula with W0 = sum lambda_i E[S^2] / 2 = 0.7 s gives
// Wq = W0 / (1 - 0.3) = 1 s for the first class and W0 / ((1 - 0.3)(1 - 0.7)) = 10/3 s for the
// second: Lq = 0.3 and 4/3 (Little). First come, the server takes the class whose head has
// waited longer, which is not the order of arrival, so only the total is exact: work is
// conserved, and the two queues hold the M/M/1 queue's Lq = 0.7^2 / 0.3 together.
TEST(Line, AMergeByPriorityIsANonPreemptivePriorityQueue) {
  auto line = [](std::optional<MergeRule> rule) {
    LineSpec s;
    auto arrivals = [](const std::string& name, double mean) {
      return Source::Spec{name,
                          Source::Mode::interarrival,
                          engine::in_seconds(Distribution::exponential(mean)),
                          {},
                          {}};
    };
    s.components = {
        arrivals("first", 1 / 0.3),
        Buffer::Spec{"queue_first", Buffer::unbounded},
        Station::Spec{"offer_first", engine::in_seconds(Distribution::constant(0)), 1, {}, {}},
        arrivals("second", 1 / 0.4),
        Buffer::Spec{"queue_second", Buffer::unbounded},
        Station::Spec{"offer_second", engine::in_seconds(Distribution::constant(0)), 1, {}, {}},
        exponential_server("server", 1.0),
        Sink::Spec{"out"}};
    s.transfers = {{"first", "queue_first"},   {"queue_first", "offer_first"},
                   {"second", "queue_second"}, {"queue_second", "offer_second"},
                   {"offer_first", "server"},  {"offer_second", "server"},
                   {"server", "out"}};
    if (rule) {
      s.merges["server"] = *rule;
      s.transfers[4].input_priority = 1;
    }
    return s;
  };
  auto queues = [](const std::vector<LineResult>& results, const std::string& cls) {
    std::vector<double> lq;
    for (const auto& r : results) {
      lq.push_back(r.buffers.at("queue_" + cls).mean +
                   share_of(r, "offer_" + cls, MachineState::blocked));
    }
    return ConfidenceInterval::student_t(lq, 0.99);
  };
  const auto by_priority = replicate(line(MergeRule::priority), 10, 1000_s, 400000_s);
  expect_covers(queues(by_priority, "first"), 0.3);
  expect_covers(queues(by_priority, "second"), 0.4 * 10.0 / 3);
  std::vector<double> total;
  for (const auto& r : replicate(line(std::nullopt), 10, 1000_s, 400000_s)) {
    total.push_back(r.buffers.at("queue_first").mean + r.buffers.at("queue_second").mean +
                    share_of(r, "offer_first", MachineState::blocked) +
                    share_of(r, "offer_second", MachineState::blocked));
  }
  expect_covers(ConfidenceInterval::student_t(total, 0.99), 0.49 / 0.3);
}

// Two saturated feeders offer parts to one 1 s press at once, all the time: alternating, the
// press takes from each in turn (each gets half); by priority, the favoured one gets every
// part after the first, which the other offered first.
TEST(Line, AlternatingAndPriorityMergesShareASaturatedPress) {
  auto line = [](MergeRule rule) {
    LineSpec s;
    s.components = {
        Source::Spec{"a", Source::Mode::saturated, {}, {}, {}},
        Source::Spec{"b", Source::Mode::saturated, {}, {}, {}},
        Station::Spec{"press", engine::in_seconds(Distribution::constant(1.0)), 1, {}, {}},
        Sink::Spec{"out"}};
    s.transfers = {{"a", "press"}, {"b", "press"}, {"press", "out"}};
    s.merges["press"] = rule;
    if (rule == MergeRule::priority) s.transfers[1].input_priority = 5;
    Simulation sim(1, 0);
    Line l(sim, s);
    return l.run({0_s, 100_s, std::nullopt});
  };
  const LineResult alternating = line(MergeRule::alternating);
  EXPECT_EQ(alternating.completed, 99u);       // the 100th leaves at 100 s, as the window closes
  EXPECT_EQ(alternating.counts.at("a"), 50u);  // with the one in the press, 100 made
  EXPECT_EQ(alternating.counts.at("b"), 50u);
  const LineResult priority = line(MergeRule::priority);
  EXPECT_EQ(priority.completed, 99u);
  EXPECT_EQ(priority.counts.at("a"), 1u);
  EXPECT_EQ(priority.counts.at("b"), 99u);
}

// Trays, deterministic: a 3 s transplanting station puts seedlings through a 4-place buffer
// into a packer that fills a 128-cell tray and closes it in 10 s. The packer gathers a tray
// in 384 s and closes it while the buffer takes the next seedlings, so the transplanter never
// waits: trays leave every 384 s, and the throughput in trays is the throughput in seedlings
// of the same line without the packer, divided by 128, exactly (9.375 against 1200 an hour).
// The window starts 1 s off the instants at which items leave, so that none falls on it.
TEST(Line, ThroughputInTraysIsThroughputInSeedlingsOver128) {
  auto line = [](bool packed) {
    LineSpec s;
    s.components = {
        Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}},
        Station::Spec{"transplant", engine::in_seconds(Distribution::constant(3.0)), 1, {}, {}},
        Buffer::Spec{"bench", 4}, Sink::Spec{"out"}};
    s.transfers = {{"feed", "transplant"}, {"transplant", "bench"}};
    if (packed) {
      Station::Spec pack{"pack", engine::in_seconds(Distribution::constant(10.0)), 1, {}, {}};
      pack.pack = 128;
      s.components.push_back(pack);
      s.transfers.push_back({"bench", "pack"});
      s.transfers.push_back({"pack", "out"});
    } else {
      Station::Spec water{"water", engine::in_seconds(Distribution::constant(1.0)), 1, {}, {}};
      s.components.push_back(water);
      s.transfers.push_back({"bench", "water"});
      s.transfers.push_back({"water", "out"});
    }
    Simulation sim(5, 0);
    Line l(sim, s);
    return l.run({1001_s, 38400_s, std::nullopt});
  };
  const LineResult seedlings = line(false);
  const LineResult trays = line(true);
  EXPECT_EQ(seedlings.completed, 12800u);
  EXPECT_DOUBLE_EQ(seedlings.throughput_per_h, 1200.0);
  EXPECT_FALSE(seedlings.units_per_h.has_value());
  EXPECT_EQ(trays.completed, 100u);
  EXPECT_DOUBLE_EQ(trays.throughput_per_h, seedlings.throughput_per_h / 128);
  EXPECT_DOUBLE_EQ(*trays.units_per_h, seedlings.throughput_per_h);
  EXPECT_DOUBLE_EQ(share_of(trays, "transplant", MachineState::busy), 1.0);
}

// Plug trays of 128 arrive every 400 s and a 2 s destacker hands their seedlings on one by
// one to a 3 s transplanting station: 128 seedlings a tray, 1152 an hour, and the destacker
// holds each tray (blocked) while the transplanter works through it, 382 s of every 400.
TEST(Line, AnUnpackedTrayGoesOnAsItsSeedlings) {
  LineSpec s;
  Source::Spec trays{"trays",
                     Source::Mode::interarrival,
                     engine::in_seconds(Distribution::constant(400.0)),
                     {},
                     {}};
  trays.units = 128;
  Station::Spec destack{"destack", engine::in_seconds(Distribution::constant(2.0)), 1, {}, {}};
  destack.unpack = true;
  s.components = {
      trays, destack,
      Station::Spec{"transplant", engine::in_seconds(Distribution::constant(3.0)), 1, {}, {}},
      Sink::Spec{"out"}};
  s.transfers = {{"trays", "destack"}, {"destack", "transplant"}, {"transplant", "out"}};
  Simulation sim(5, 0);
  Line l(sim, s);
  const LineResult r = l.run({4001_s, 40000_s, std::nullopt});
  EXPECT_EQ(r.completed, 100u * 128);
  EXPECT_DOUBLE_EQ(r.throughput_per_h, 1152.0);
  EXPECT_DOUBLE_EQ(*r.units_per_h, 1152.0);
  EXPECT_EQ(r.counts.at("trays"), 100u);
  EXPECT_NEAR(share_of(r, "destack", MachineState::blocked), 381.0 / 400, 1e-12);
}

// Poisson arrivals at 1 per s are graded at the source, 30 % A and 70 % B, and routed by
// grade to two M/M/1 queues (service rates 0.6 and 1.0 per s): as a split by probability,
// each queue is M/M/1 at the thinned rate, busy 0.5 and 0.7 of the time. Every A and only
// an A reaches A's sink, so the sinks' counts are the classes' counts, item for item.
TEST(Line, ARouteByAttributeSendsEachGradeItsOwnWay) {
  LineSpec s;
  Source::Spec arrivals{"arrivals",
                        Source::Mode::interarrival,
                        engine::in_seconds(Distribution::exponential(1.0)),
                        {},
                        {}};
  arrivals.attributes = {{"grade", {"A", "B"}, {0.3, 0.7}}};
  s.components = {arrivals,
                  Buffer::Spec{"queue_a", Buffer::unbounded},
                  exponential_server("a", 1 / 0.6),
                  Buffer::Spec{"queue_b", Buffer::unbounded},
                  exponential_server("b", 1.0),
                  Sink::Spec{"out_a"},
                  Sink::Spec{"out_b"}};
  s.transfers = {{"arrivals", "queue_a"}, {"arrivals", "queue_b"}, {"queue_a", "a"},
                 {"queue_b", "b"},        {"a", "out_a"},          {"b", "out_b"}};
  s.transfers[0].when = {"A"};
  s.routes["arrivals"] = RouteRule::attribute;
  s.route_attributes["arrivals"] = "grade";
  std::vector<double> busy_a, busy_b;
  for (const auto& r : replicate(s, 10, 1000_s, 200000_s)) {
    EXPECT_EQ(r.counts.at("out_a"), r.classes.at("grade.A"));
    EXPECT_EQ(r.counts.at("out_b"), r.classes.at("grade.B"));
    busy_a.push_back(share_of(r, "a", MachineState::busy));
    busy_b.push_back(share_of(r, "b", MachineState::busy));
  }
  expect_covers(ConfidenceInterval::student_t(busy_a, 0.99), 0.5);
  expect_covers(ConfidenceInterval::student_t(busy_b, 0.99), 0.7);
}

// A grading table gives each item it works on grade A, B or C by weights 5 : 3 : 2. Over
// n = 20 000 items the share of C is binomial: 0.2 within 2.58 sqrt(0.2 x 0.8 / n) = 0.0073
// (99 %). Drawn from the station's own stream, the grades leave its process times as they
// were: the line runs to the same instant, event for event, with or without them.
TEST(Line, AGradingStationGivesGradesByItsWeights) {
  auto line = [](bool graded) {
    LineSpec s;
    Station::Spec grade{"grade", engine::in_seconds(Distribution::exponential(1.0)), 1, {}, {}};
    if (graded) grade.attributes = {{"grade", {"A", "B", "C"}, {5, 3, 2}}};
    s.components = {Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}}, grade,
                    Sink::Spec{"out"}};
    s.transfers = {{"feed", "grade"}, {"grade", "out"}};
    Simulation sim(99, 0);
    Line l(sim, s);
    return l.run({0_s, std::nullopt, 20000});
  };
  const LineResult graded = line(true);
  const LineResult plain = line(false);
  ASSERT_EQ(graded.completed, 20000u);
  EXPECT_EQ(
      graded.classes.at("grade.A") + graded.classes.at("grade.B") + graded.classes.at("grade.C"),
      20000u);
  EXPECT_NEAR(double(graded.classes.at("grade.C")) / 20000, 0.2,
              2.58 * std::sqrt(0.2 * 0.8 / 20000));
  EXPECT_EQ(graded.window_s, plain.window_s);
  EXPECT_TRUE(plain.classes.empty());
}

// A 1 s press stopped for 10 s of planned maintenance every 100 s (from 0 s) starts parts
// only from 10 s to 100 s of each 100: 90 a cycle, 3240 an hour, idle a tenth of the time.
// (The window starts half a second off the instants parts leave.)
TEST(Line, PlannedMaintenanceStopsAMachineAtItsInterval) {
  LineSpec s;
  s.components = {
      Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}},
      Station::Spec{"press", engine::in_seconds(Distribution::constant(1.0)), 1, {}, {}},
      Sink::Spec{"out"}};
  s.transfers = {{"feed", "press"}, {"press", "out"}};
  s.maintenance.emplace("press", ShiftCalendar::except_every(100_s, 10_s, 0_s));
  Simulation sim(1, 0);
  Line line(sim, s);
  const LineResult r = line.run({1000.5_s, 1000_s, std::nullopt});
  EXPECT_EQ(r.completed, 900u);
  EXPECT_NEAR(r.throughput_per_h, 3240.0, 1e-9);
  EXPECT_NEAR(share_of(r, "press", MachineState::idle), 0.1, 1e-12);
}

// One operator who works 8 h 0.5 min a day runs a 60 s station: operations start every 60 s
// from the day's start, the last at 28 800 s (inside the window, which closes at 28 830 s),
// and the operator goes home when it ends at 28 860 s. So 481 parts a day, and the crew is
// at work 28 860 s of every 86 400 s; off shift is not at work.
TEST(Line, ACrewOnACalendarWorksItsHoursOnly) {
  LineSpec s;
  Station::Spec st{"trim", engine::in_seconds(Distribution::constant(60.0)), 1, {}, {}};
  st.operator_crew = "operators";
  s.components = {Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}}, st, Sink::Spec{"out"}};
  s.transfers = {{"feed", "trim"}, {"trim", "out"}};
  s.calendars.emplace("day", ShiftCalendar(86400_s, {{0_s, 28830_s}}));
  s.crews.push_back({"operators", 1, "day"});
  Simulation sim(1, 0);
  Line line(sim, s);
  const LineResult r = line.run({86400_s, 864000_s, std::nullopt});
  EXPECT_EQ(r.completed, 4810u);
  EXPECT_NEAR(r.crews.at("operators"), 28860.0 / 86400, 1e-12);
}

// A press whose breakdowns scrap the part in work sends it to a reject bin instead when its
// failed_to says so: the same draws, the same parts scrapped, each now counted where it went.
TEST(Line, AStationsScrapGoesWhereItsFailedToSendsIt) {
  auto line = [](bool to_bin) {
    LineSpec s;
    Station::Spec press{"press", engine::in_seconds(Distribution::exponential(1.0)), 1, {}, {}};
    press.breakdowns =
        BreakdownSpec{engine::in_seconds(Distribution::exponential(50)),
                      engine::in_seconds(Distribution::exponential(5)),
                      BreakdownSpec::Clock::calendar, BreakdownSpec::AfterRepair::scrap};
    s.components = {Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}}, press,
                    Sink::Spec{"out"}};
    s.transfers = {{"feed", "press"}, {"press", "out"}};
    if (to_bin) {
      s.components.push_back(Sink::Spec{"bin", true});
      s.failed_to["press"] = "bin";
    }
    Simulation sim(3, 0);
    Line l(sim, s);
    return l.run({0_s, 20000_s, std::nullopt});
  };
  const LineResult plain = line(false);
  const LineResult binned = line(true);
  ASSERT_GT(plain.scrapped, 100u);
  EXPECT_EQ(binned.scrapped, plain.scrapped);
  EXPECT_EQ(binned.completed, plain.completed);
  EXPECT_EQ(binned.failed_to.at("bin"), plain.scrapped);
  EXPECT_EQ(binned.counts.at("bin"), plain.scrapped);
}

// Changeovers. Every 10 parts a 1 s press is set up for 10 s: 20 s per 10 parts, 1800 an
// hour, exactly. On a change of variety instead, with the source's varieties A and B drawn
// half and half, a part needs a changeover when it differs from the one before, with
// probability 1/2: 1 + 10 / 2 = 6 s a part on average, 600 an hour. The number of changes in
// n parts is binomial(n - 1, 1/2), so over 1e5 s (16 700 parts) the rate's standard deviation
// is 0.36 % per replication.
TEST(Line, SetupsEveryNItemsOrOnAChangeOfAttribute) {
  auto line = [](Station::Spec::Setup setup) {
    LineSpec s;
    Source::Spec feed{"feed", Source::Mode::saturated, {}, {}, {}};
    feed.attributes = {{"variety", {"A", "B"}, {1, 1}}};
    Station::Spec press{"press", engine::in_seconds(Distribution::constant(1.0)), 1, {}, {}};
    press.setup = setup;
    s.components = {feed, press, Sink::Spec{"out"}};
    s.transfers = {{"feed", "press"}, {"press", "out"}};
    return s;
  };
  const auto ten_s = engine::in_seconds(Distribution::constant(10.0));
  {
    Simulation sim(1, 0);
    Line l(sim, line({ten_s, 10}));
    const LineResult r = l.run({1000.5_s, 10000_s, std::nullopt});
    EXPECT_EQ(r.completed, 5000u);
    EXPECT_NEAR(r.throughput_per_h, 1800.0, 1e-9);
  }
  std::vector<double> rate;
  for (const auto& r : replicate(line({ten_s, 0, "variety"}), 10, 100_s, 100000_s)) {
    rate.push_back(r.throughput_per_h / 3600);
  }
  expect_covers(ConfidenceInterval::student_t(rate, 0.99), 1.0 / 6);
}

// Two stations on the same 8-hour shift in series: outside it the downstream one waits for
// parts the upstream one does not make, and that time is idle (off shift), not starved.
TEST(Line, OffShiftTimeIsIdleEvenWhileWaitingForParts) {
  using engine::Time;
  const ShiftCalendar day(Time::seconds(24 * 3600),
                          {{Time::seconds(6 * 3600), Time::seconds(14 * 3600)}});
  LineSpec s;
  s.components = {Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}},
                  Station::Spec{"a", engine::in_seconds(Distribution::constant(1.0)), 1, {}, {}},
                  Station::Spec{"b", engine::in_seconds(Distribution::constant(1.0)), 1, {}, {}},
                  Sink::Spec{"out"}};
  s.transfers = {{"feed", "a"}, {"a", "b"}, {"b", "out"}};
  s.shifts = day;
  Simulation sim(1);
  Line line(sim, s);
  const LineResult r = line.run({0_s, Time::seconds(3 * 24 * 3600), std::nullopt});
  // Three shifts of 28800 s. b waits 1 s for its very first part; a finishes the part in hand
  // as each shift closes, which b then holds for the next shift's first second.
  EXPECT_EQ(r.completed, 3u * 28800 - 1);
  EXPECT_NEAR(share_of(r, "b", MachineState::idle), 2.0 / 3, 1e-4);
  EXPECT_NEAR(share_of(r, "b", MachineState::starved), 1.0 / (3 * 24 * 3600), 1e-12);
  EXPECT_NEAR(share_of(r, "b", MachineState::busy), 1.0 / 3, 1e-4);
  EXPECT_NEAR(share_of(r, "a", MachineState::idle), 2.0 / 3, 1e-4);
}

// M/M/2 through a crew: a station of 5 servers, each needing one of 2 operators for each
// exponential operation (1 s), fed by Poisson arrivals at 1.5 per s, is an M/M/2 queue: the
// servers without an operator only hold items that wait anyway. Erlang C with a = 1.5 and
// rho = 0.75: P0 = 1/7, Lq = P0 a^2 rho / (2 (1 - rho)^2) = 27/14, and L = Lq + a = 48/14.
// The crew is at work rho of the time. The time average of the number in the system has
// asymptotic variance near that of an M/M/1 queue at the same rho served at 2 per s,
// 2 rho (1 + rho) / (2 (1 - rho)^4) = 336 per s: 2e5 s give a standard deviation of 0.041
// per replication, and the 99 % interval of 10 is 1.3 % of L.
TEST(Line, AStationThatNeedsOneOfTwoOperatorsIsAnMM2Queue) {
  Station::Spec m = exponential_server("cut", 1.0, 5);
  m.operator_crew = "operators";
  LineSpec s = poisson_queue(1 / 1.5, m);
  s.crews = {{"operators", 2}};
  std::vector<double> wip, used;
  for (const auto& r : replicate(s, 10, 1000_s, 200000_s)) {
    wip.push_back(r.wip);
    used.push_back(r.crews.at("operators"));
    EXPECT_DOUBLE_EQ(share_of(r, "operators", MachineState::busy), r.crews.at("operators"));
  }
  expect_covers(ConfidenceInterval::student_t(wip, 0.99), 48.0 / 14);
  expect_covers(ConfidenceInterval::student_t(used, 0.99), 0.75);
}

// The machine-repairman model: three saturated machines, each failing after Exp(100 s) of
// work, repaired in Exp(20 s) by the one technician they share. The number down is a birth-
// death chain with failure rate (3 - k) / 100 and repair rate 1 / 20, so
// pi_k ~ 3! / (3 - k)! 0.2^k: (1, 0.6, 0.24, 0.048) / 1.888, and each machine is down (failed,
// or waiting for the technician) E[k] / 3 = 0.2161 of the time, against 20 / 120 = 0.1667
// were each repaired at once.
TEST(Line, MachinesSharingOneTechnicianMatchTheMachineRepairmanChain) {
  LineSpec s;
  BreakdownSpec b{engine::in_seconds(Distribution::exponential(100)),
                  engine::in_seconds(Distribution::exponential(20)), BreakdownSpec::Clock::working,
                  BreakdownSpec::AfterRepair::resume, "technician"};
  for (int i = 0; i < 3; ++i) {
    const std::string m = fmt::format("m{}", i);
    s.components.push_back(
        Source::Spec{fmt::format("feed{}", i), Source::Mode::saturated, {}, {}, {}});
    s.components.push_back(
        Station::Spec{m, engine::in_seconds(Distribution::constant(1.0)), 1, b, {}});
    s.components.push_back(Sink::Spec{fmt::format("out{}", i)});
    s.transfers.push_back({fmt::format("feed{}", i), m});
    s.transfers.push_back({m, fmt::format("out{}", i)});
  }
  s.crews = {{"technician", 1}};
  const double expected_down = (0.6 + 2 * 0.24 + 3 * 0.048) / 1.888 / 3;
  std::vector<double> down, used;
  for (const auto& r : replicate(s, 10, 1000_s, 200000_s)) {
    double sum = 0;
    for (int i = 0; i < 3; ++i) sum += share_of(r, fmt::format("m{}", i), MachineState::failed);
    down.push_back(sum / 3);
    used.push_back(r.crews.at("technician"));
  }
  const ConfidenceInterval ci = ConfidenceInterval::student_t(down, 0.99);
  expect_covers(ci, expected_down);
  EXPECT_FALSE(ci.contains(20.0 / 120));  // the wait for the technician is seen
  // The technician works whenever a machine is down: 1 - pi_0.
  expect_covers(ConfidenceInterval::student_t(used, 0.99), 1 - 1 / 1.888);
}

TEST(Line, DeterministicLineIsExact) {
  LineSpec s;
  s.components = {Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}},
                  Station::Spec{"a", engine::in_seconds(Distribution::constant(2.0)), 1, {}, {}},
                  Station::Spec{"b", engine::in_seconds(Distribution::constant(3.0)), 1, {}, {}},
                  Sink::Spec{"out"}};
  s.transfers = {{"feed", "a"}, {"a", "b"}, {"b", "out"}};
  Simulation sim(1);
  Line line(sim, s);
  const LineResult r = line.run({0_s, std::nullopt, 100});
  // The first part leaves at 5 s, then one every 3 s (b is the bottleneck).
  EXPECT_EQ(sim.now(), Time::seconds(5 + 99 * 3));
  EXPECT_EQ(r.completed, 100u);
  // a finishes each part 1 s before b can take it: blocked over [3k + 1, 3k + 2], k = 1..100.
  EXPECT_NEAR(r.machines[1].shares[MachineState::blocked], 100.0 / 302.0, 1e-12);
  EXPECT_NEAR(r.machines[2].shares[MachineState::busy], 300.0 / 302.0, 1e-12);
}

}  // namespace
}  // namespace cropline::models
