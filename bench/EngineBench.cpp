// Kernel benchmarks, all in one binary so that ratios are taken within one run.
//
//   PHOLD (1000 pending events, each handled event schedules one at now + Exp(1)):
//     bare   - a hand-written 4-ary heap of (time, sequence), no kernel: the reference
//     raw    - Simulation::schedule callbacks
//     coro   - 1000 coroutine processes looping on delay(Exp(1))
//   M/M/1 through processes and a Resource (lambda 0.9, mu 1; arrivals + departures)
//   Tandem line: three stations Exp(1.0), Exp(1.1), Exp(1.0), Stores of capacity 5 between them,
//     the first saturated, blocking after service (events = service completions)
//   Memory: bytes per pending event at 10^6 pending; peak bytes of each model.

#include <cmath>
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/AllocationCounter.hpp"
#include "engine/Resource.hpp"
#include "engine/Simulation.hpp"
#include "engine/Store.hpp"

namespace {

using cropline::bench::AllocationCounter;
using namespace cropline::engine;
using namespace cropline::engine::literals;

constexpr int kPending = 1000;
constexpr std::int64_t kPholdHorizonTicks = 10'000 * Time::kTicksPerSecond;  // ~10^7 events

// Exp(1) in ticks from one uniform, as Distribution::exponential draws it.
inline std::int64_t exp_ticks(RandomStream& rng, double mean_s = 1.0) {
  return std::llround(-mean_s * std::log1p(-rng.uniform01()) * 1e9);
}

void report(benchmark::State& state, double events) {
  state.counters["events"] = benchmark::Counter(events, benchmark::Counter::kAvgIterations);
  state.counters["events_per_s"] = benchmark::Counter(events, benchmark::Counter::kIsRate);
  state.counters["peak_bytes"] = static_cast<double>(AllocationCounter::peak_bytes());
}

// ---- PHOLD, bare reference --------------------------------------------------------------

struct BareEntry {
  std::int64_t time;
  std::uint64_t seq;
  bool operator<(const BareEntry& o) const {
    return time < o.time || (time == o.time && seq < o.seq);
  }
};

class BareHeap {
 public:
  void push(BareEntry e) {
    std::size_t hole = v_.size();
    v_.push_back(e);
    while (hole > 0) {
      const std::size_t parent = (hole - 1) / 4;
      if (!(e < v_[parent])) break;
      v_[hole] = v_[parent];
      hole = parent;
    }
    v_[hole] = e;
  }
  BareEntry pop() {
    const BareEntry top = v_.front(), last = v_.back();
    v_.pop_back();
    const std::size_t n = v_.size();
    if (n == 0) return top;
    std::size_t hole = 0;
    for (;;) {
      const std::size_t first = hole * 4 + 1;
      if (first >= n) break;
      const std::size_t end = first + 4 < n ? first + 4 : n;
      std::size_t best = first;
      for (std::size_t c = first + 1; c < end; ++c) {
        if (v_[c] < v_[best]) best = c;
      }
      if (!(v_[best] < last)) break;
      v_[hole] = v_[best];
      hole = best;
    }
    v_[hole] = last;
    return top;
  }
  const BareEntry& top() const { return v_.front(); }

 private:
  std::vector<BareEntry> v_;
};

void BM_PholdBare(benchmark::State& state) {
  double events = 0;
  for (auto _ : state) {
    AllocationCounter::reset_peak();
    RandomStream rng(1, 0, "phold");
    BareHeap heap;
    std::uint64_t seq = 0;
    for (int i = 0; i < kPending; ++i) heap.push({exp_ticks(rng), seq++});
    std::uint64_t n = 0;
    while (heap.top().time < kPholdHorizonTicks) {
      const BareEntry e = heap.pop();
      heap.push({e.time + exp_ticks(rng), seq++});
      ++n;
    }
    benchmark::DoNotOptimize(n);
    events += static_cast<double>(n);
  }
  report(state, events);
}

// ---- PHOLD, raw callbacks ---------------------------------------------------------------

struct Hop {
  Simulation* sim;
  RandomStream* rng;
  void operator()() const { sim->schedule_in(Time::from_ticks(exp_ticks(*rng)), *this); }
};

void BM_PholdRaw(benchmark::State& state) {
  double events = 0;
  for (auto _ : state) {
    AllocationCounter::reset_peak();
    Simulation sim(1);
    RandomStream rng(1, 0, "phold");
    for (int i = 0; i < kPending; ++i)
      sim.schedule(Time::from_ticks(exp_ticks(rng)), Hop{&sim, &rng});
    sim.run_until(Time::from_ticks(kPholdHorizonTicks));
    events += static_cast<double>(sim.events_processed());
  }
  report(state, events);
}

// ---- PHOLD, coroutine processes ---------------------------------------------------------

Process hopper(Simulation& sim, RandomStream& rng) {
  for (;;) co_await sim.delay(Time::from_ticks(exp_ticks(rng)));
}

void BM_PholdCoroutine(benchmark::State& state) {
  double events = 0;
  for (auto _ : state) {
    AllocationCounter::reset_peak();
    Simulation sim(1);
    RandomStream rng(1, 0, "phold");
    for (int i = 0; i < kPending; ++i) sim.start(hopper(sim, rng));
    sim.run_until(Time::from_ticks(kPholdHorizonTicks));
    events += static_cast<double>(sim.events_processed() - kPending);  // minus the starts
  }
  report(state, events);
}

// ---- M/M/1 --------------------------------------------------------------------------------

constexpr std::uint64_t kCustomers = 1'000'000;

Process mm1_customer(Simulation& sim, Resource& server, Time service, std::uint64_t& done) {
  auto lease = co_await server.acquire();
  co_await sim.delay(service);
  ++done;
}

Process mm1_source(Simulation& sim, Resource& server, std::uint64_t& done) {
  RandomStream arrivals = sim.random_stream("arrivals");
  RandomStream services = sim.random_stream("services");
  for (std::uint64_t i = 0; i < kCustomers; ++i) {
    co_await sim.delay(Time::from_ticks(exp_ticks(arrivals, 1 / 0.9)));
    sim.start(mm1_customer(sim, server, Time::from_ticks(exp_ticks(services)), done));
  }
}

void BM_MM1(benchmark::State& state) {
  double events = 0;
  for (auto _ : state) {
    AllocationCounter::reset_peak();
    Simulation sim(1);
    Resource server(sim, "server");
    std::uint64_t done = 0;
    sim.start(mm1_source(sim, server, done));
    sim.run();
    if (done != kCustomers) state.SkipWithError("customers lost");
    events += 2.0 * static_cast<double>(kCustomers);  // an arrival and a departure each
  }
  report(state, events);
}

// ---- Tandem line with blocking ------------------------------------------------------------

constexpr std::uint64_t kTandemParts = 1'000'000;

Process first_station(Simulation& sim, Store<std::uint64_t>& out, RandomStream& rng,
                      std::uint64_t& completions) {
  for (std::uint64_t part = 0;; ++part) {
    co_await sim.delay(Time::from_ticks(exp_ticks(rng, 1.0)));
    ++completions;
    co_await out.put(part);  // blocked after service while the buffer is full
  }
}

Process middle_station(Simulation& sim, Store<std::uint64_t>& in, Store<std::uint64_t>& out,
                       RandomStream& rng, std::uint64_t& completions) {
  for (;;) {
    const std::uint64_t part = co_await in.get();
    co_await sim.delay(Time::from_ticks(exp_ticks(rng, 1.1)));
    ++completions;
    co_await out.put(part);
  }
}

Process last_station(Simulation& sim, Store<std::uint64_t>& in, RandomStream& rng,
                     std::uint64_t& completions, std::uint64_t& out_count) {
  while (out_count < kTandemParts) {
    (void)co_await in.get();
    co_await sim.delay(Time::from_ticks(exp_ticks(rng, 1.0)));
    ++completions;
    ++out_count;
  }
}

void BM_Tandem(benchmark::State& state) {
  double events = 0;
  for (auto _ : state) {
    AllocationCounter::reset_peak();
    Simulation sim(1);
    Store<std::uint64_t> b1(sim, "b1", 5), b2(sim, "b2", 5);
    RandomStream r1 = sim.random_stream("s1"), r2 = sim.random_stream("s2"),
                 r3 = sim.random_stream("s3");
    std::uint64_t completions = 0, out = 0;
    sim.start(first_station(sim, b1, r1, completions));
    sim.start(middle_station(sim, b1, b2, r2, completions));
    Process last = last_station(sim, b2, r3, completions, out);
    sim.start(last);
    while (!last.finished() && sim.step()) {
    }
    events += static_cast<double>(completions);
  }
  report(state, events);
}

// ---- Memory per pending event -------------------------------------------------------------

void BM_BytesPerPendingCallback(benchmark::State& state) {
  const int n = 1'000'000;
  for (auto _ : state) {
    Simulation sim(1);
    RandomStream rng(1, 0, "mem");
    const std::size_t before = AllocationCounter::live_bytes();
    for (int i = 0; i < n; ++i) sim.schedule(Time::from_ticks(exp_ticks(rng)), Hop{&sim, &rng});
    state.counters["bytes_per_pending"] =
        static_cast<double>(AllocationCounter::live_bytes() - before) / n;
  }
}

void BM_BytesPerPendingProcess(benchmark::State& state) {
  const int n = 1'000'000;
  for (auto _ : state) {
    Simulation sim(1);
    RandomStream rng(1, 0, "mem");
    const std::size_t before = AllocationCounter::live_bytes();
    for (int i = 0; i < n; ++i) sim.start(hopper(sim, rng));
    sim.run_until(1_ns);  // every process now waits in its first delay
    state.counters["bytes_per_pending"] =
        static_cast<double>(AllocationCounter::live_bytes() - before) / n;
  }
}

BENCHMARK(BM_PholdBare)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PholdRaw)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PholdCoroutine)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MM1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Tandem)->Unit(benchmark::kMillisecond)->UseRealTime();
// One repetition only: the frame pool keeps freed frames, so a second run would reuse them.
BENCHMARK(BM_BytesPerPendingCallback)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(1);
BENCHMARK(BM_BytesPerPendingProcess)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(1);

}  // namespace

BENCHMARK_MAIN();
