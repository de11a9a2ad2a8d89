// Kernel benchmarks, all in one binary so that ratios are taken within one run.
//
//   PHOLD, M/M/1 and the tandem line of bench/BenchModels.hpp (each model's answer is checked
//   against its exact value by tests/bench/BenchModelsTest.cpp); kernel_ratio takes the ratios
//   to the bare loop, interleaved in one run.
//   Memory: bytes per pending event at 10^6 pending; peak bytes of each model.
//   The normal quantile every truncated normal and lognormal draw calls (Wichura's AS 241),
//   beside Boost's in double and in its default long double, on the same 2^16 probabilities.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>
#include <boost/math/distributions/normal.hpp>

#include "bench/AllocationCounter.hpp"
#include "bench/BenchModels.hpp"
#include "engine/Distribution.hpp"
#include "engine/Quantiles.hpp"
#include "engine/RandomStream.hpp"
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

std::vector<double> uniform_probabilities() {
  RandomStream rng(1, 0, "quantiles");
  std::vector<double> ps(1 << 16);
  for (double& p : ps) p = rng.uniform_open01();
  return ps;
}

template <class Quantile>
void time_quantile(benchmark::State& state, Quantile&& quantile) {
  const std::vector<double> ps = uniform_probabilities();
  for (auto _ : state) {
    double sum = 0;
    for (const double p : ps) sum += quantile(p);
    benchmark::DoNotOptimize(sum);
  }
  state.counters["ns_per_call"] =
      benchmark::Counter(double(ps.size()), benchmark::Counter::kIsIterationInvariantRate |
                                                benchmark::Counter::kInvert);
}

void BM_NormalQuantile(benchmark::State& state) {
  time_quantile(state, [](double p) { return Quantiles::normal(p); });
}
void BM_NormalQuantileBoostDouble(benchmark::State& state) {
  namespace bm = boost::math;
  const bm::normal_distribution<double, bm::policies::policy<bm::policies::promote_double<false>>>
      standard;
  time_quantile(state, [&](double p) { return bm::quantile(standard, p); });
}
void BM_NormalQuantileBoostLongDouble(benchmark::State& state) {
  const boost::math::normal_distribution<double> standard;
  time_quantile(state, [&](double p) { return boost::math::quantile(standard, p); });
}

// An empirical draw among state.range(0) values (weights 1 to 5 in turn), and the same draws
// by std::upper_bound's search, whose branches follow the uniform, as Distribution drew them
// until 2026-12-24: the pair says what the search without a branch saves.
struct EmpiricalCase {
  std::vector<double> values, weights, cumulative;
  explicit EmpiricalCase(std::int64_t n) {
    double total = 0;
    for (std::int64_t i = 0; i < n; ++i) {
      values.push_back(double(i));
      weights.push_back(1.0 + double(i % 5));
      total += weights.back();
    }
    double sum = 0;
    for (const double w : weights) cumulative.push_back((sum += w) / total);
    cumulative.back() = 1.0;
  }
};

template <class Draw>
void time_draws(benchmark::State& state, Draw&& draw) {
  constexpr int kDraws = 1 << 16;
  RandomStream rng(1, 0, "empirical");
  for (auto _ : state) {
    double sum = 0;
    for (int i = 0; i < kDraws; ++i) sum += draw(rng);
    benchmark::DoNotOptimize(sum);
  }
  state.counters["ns_per_draw"] = benchmark::Counter(
      double(kDraws), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_EmpiricalDraw(benchmark::State& state) {
  const EmpiricalCase c(state.range(0));
  const Distribution d = Distribution::empirical(c.values, c.weights);
  time_draws(state, [&](RandomStream& rng) { return d.sample(rng); });
}
void BM_EmpiricalDrawByUpperBound(benchmark::State& state) {
  const EmpiricalCase c(state.range(0));
  time_draws(state, [&](RandomStream& rng) {
    const double u = rng.uniform01();
    const auto at = std::upper_bound(c.cumulative.begin(), c.cumulative.end(), u);
    return c.values[static_cast<std::size_t>(at - c.cumulative.begin())];
  });
}

BENCHMARK(BM_PholdBare)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PholdRaw)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PholdCoroutine)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MM1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Tandem)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_NormalQuantile);
BENCHMARK(BM_NormalQuantileBoostDouble);
BENCHMARK(BM_NormalQuantileBoostLongDouble);
BENCHMARK(BM_EmpiricalDraw)->Arg(4)->Arg(64);
BENCHMARK(BM_EmpiricalDrawByUpperBound)->Arg(4)->Arg(64);
// One repetition only: the arena keeps freed blocks, so a second run would reuse them.
BENCHMARK(BM_BytesPerPendingCallback)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(1);
BENCHMARK(BM_BytesPerPendingProcess)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(1);

}  // namespace

BENCHMARK_MAIN();
