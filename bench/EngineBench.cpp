// Kernel benchmarks, all in one binary so that ratios are taken within one run.
//
//   PHOLD, M/M/1 and the tandem line of bench/BenchModels.hpp (each model's answer is checked
//   against its exact value by tests/bench/BenchModelsTest.cpp); kernel_ratio takes the ratios
//   to the bare loop, interleaved in one run.
//   Memory: bytes per pending event at 10^6 pending; peak bytes of each model.

#include <cmath>
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/AllocationCounter.hpp"
#include "bench/BenchModels.hpp"
#include "engine/Resource.hpp"
#include "engine/Simulation.hpp"
#include "engine/Store.hpp"
#include "engine/detail/Arena.hpp"

namespace {

using cropline::bench::AllocationCounter;
using cropline::bench::BenchModels;
using namespace cropline::engine;
using namespace cropline::engine::literals;

void report(benchmark::State& state, double events) {
  state.counters["events"] = benchmark::Counter(events, benchmark::Counter::kAvgIterations);
  state.counters["events_per_s"] = benchmark::Counter(events, benchmark::Counter::kIsRate);
  state.counters["peak_bytes"] = static_cast<double>(AllocationCounter::peak_bytes());
}

template <class Run>
void timed(benchmark::State& state, Run run) {
  double events = 0;
  for (auto _ : state) {
    AllocationCounter::reset_peak();
    events += static_cast<double>(run());
  }
  report(state, events);
}

void BM_PholdBare(benchmark::State& state) {
  timed(state, [] { return BenchModels::phold_bare(); });
}
void BM_PholdRaw(benchmark::State& state) {
  timed(state, [] { return BenchModels::phold_raw(); });
}
void BM_PholdCoroutine(benchmark::State& state) {
  timed(state, [] { return BenchModels::phold_coroutine(); });
}
void BM_MM1(benchmark::State& state) {
  timed(state, [] { return BenchModels::mm1().events; });
}
void BM_Tandem(benchmark::State& state) {
  timed(state, [] { return BenchModels::tandem().events; });
}

// ---- Memory per pending event -------------------------------------------------------------

// The general-purpose heap's live bytes and what the arena has handed out (frames, callback
// slots), which the allocation counter does not see.
std::size_t in_use() {
  return AllocationCounter::live_bytes() + detail::Arena::carved_bytes();
}

void BM_BytesPerPendingCallback(benchmark::State& state) {
  const int n = 1'000'000;
  for (auto _ : state) {
    Simulation sim(1);
    RandomStream rng(1, 0, "mem");
    const std::size_t before = in_use();
    BenchModels::schedule_hops(sim, rng, n);
    state.counters["bytes_per_pending"] = static_cast<double>(in_use() - before) / n;
  }
}

void BM_BytesPerPendingProcess(benchmark::State& state) {
  const int n = 1'000'000;
  for (auto _ : state) {
    Simulation sim(1);
    RandomStream rng(1, 0, "mem");
    const std::size_t before = in_use();
    BenchModels::start_hoppers(sim, rng, n);
    sim.run_until(1_ns);  // every process now waits in its first delay
    state.counters["bytes_per_pending"] = static_cast<double>(in_use() - before) / n;
  }
}

BENCHMARK(BM_PholdBare)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PholdRaw)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PholdCoroutine)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MM1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Tandem)->Unit(benchmark::kMillisecond)->UseRealTime();
// One repetition only: the arena keeps freed blocks, so a second run would reuse them.
BENCHMARK(BM_BytesPerPendingCallback)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(1);
BENCHMARK(BM_BytesPerPendingProcess)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(1);

}  // namespace

BENCHMARK_MAIN();
