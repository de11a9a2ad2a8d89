#pragma once

#include <cstdint>

namespace cropline::engine {
class Simulation;
class RandomStream;
}  // namespace cropline::engine

namespace cropline::bench {

// The models the kernel benchmarks time, shared with the ratio driver and with a test that
// checks each one's answer against its exact value (tests/bench/BenchModelsTest.cpp), so that
// a benchmark can never time the wrong model.
class BenchModels {
 public:
  static constexpr int kPending = 1000;                   // PHOLD: events pending at any time
  static constexpr double kPholdHorizon = 10'000;         // s, about 10^7 events
  static constexpr std::uint64_t kCustomers = 1'000'000;  // M/M/1
  static constexpr std::uint64_t kTandemParts = 1'000'000;

  // PHOLD: each handled event schedules one at now + Exp(1), with `pending` events pending
  // at any time. The same event sequence five ways; each returns the number of events handled.
  // The bare loop: the kernel's heap and order, and no kernel.
  static std::uint64_t phold_bare(double horizon = kPholdHorizon, int pending = kPending);
  // The bare loop whose entries carry a third word, as the kernel's carry what each event runs:
  // what is left between it and the kernel is the kernel's work beyond its entries' width.
  static std::uint64_t phold_bare_carrying(double horizon = kPholdHorizon, int pending = kPending);
  // The bare loop with the textbook heap, whose least child is found by a branch per child:
  // the limit the kernel was first measured against.
  static std::uint64_t phold_bare_textbook(double horizon = kPholdHorizon, int pending = kPending);
  // The kernel, with raw callbacks (Simulation::schedule).
  static std::uint64_t phold_raw(double horizon = kPholdHorizon, int pending = kPending);
  // The kernel, with `pending` coroutine processes.
  static std::uint64_t phold_coroutine(double horizon = kPholdHorizon, int pending = kPending);
  // PHOLD's population, also for measuring what a pending event costs: n hops scheduled as
  // raw callbacks, or n processes started (each waits in its first delay once run).
  static void schedule_hops(engine::Simulation& sim, engine::RandomStream& rng, int n);
  static void start_hoppers(engine::Simulation& sim, engine::RandomStream& rng, int n);

  // M/M/1 through processes and a Resource, lambda 0.9, mu 1.
  struct Mm1 {
    std::uint64_t events;
    double mean_wait;       // in queue, over every customer (exact: 9)
    double batch_means_se;  // standard error of mean_wait from 20 batch means
  };
  static Mm1 mm1(std::uint64_t customers = kCustomers);

  // Three stations of exponential service at rates 1.0, 1.1 and 1.0 (means 1, 1/1.1 and 1 s),
  // buffers of 5 between them, the first saturated, blocking after service.
  struct Tandem {
    std::uint64_t events;   // service completions
    double throughput;      // parts per second out of the last station
    double batch_means_se;  // of the throughput, from 20 batches of parts
  };
  static Tandem tandem(std::uint64_t parts = kTandemParts);
};

}  // namespace cropline::bench
