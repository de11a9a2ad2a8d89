// The kernel against the limit: PHOLD with 1000 pending events run by a bare 4-ary heap loop
// (the same heap, the same random numbers, no kernel) and by the kernel, with raw callbacks
// and with coroutine processes, alternately in one process (bare, raw, coroutine, bare, ...),
// each timed in the thread's own CPU time. Prints the median ratio of events per CPU-second
// with its range, which holds on a shared machine where absolute times drift.
//
// Usage: kernel_ratio [PAIRS] [HORIZON_S]   (defaults 11 and 10000 s, about 10^7 events)
//        kernel_ratio --one bare|raw|coro HORIZON_S   (one run, for valgrind --tool=callgrind)

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <string_view>
#include <vector>

#include "bench/BenchModels.hpp"
#include "bench/ThreadCpu.hpp"

namespace {

using cropline::bench::BenchModels;
using cropline::bench::thread_cpu_s;

// Events per CPU-second of one run.
double rate(const std::function<std::uint64_t()>& run) {
  const double start = thread_cpu_s();
  const auto events = static_cast<double>(run());
  return events / (thread_cpu_s() - start);
}

void summary(const char* what, std::vector<double> ratios) {
  std::sort(ratios.begin(), ratios.end());
  std::printf("%-22s median %.3f (min %.3f, max %.3f) over %zu pairs\n", what,
              ratios[ratios.size() / 2], ratios.front(), ratios.back(), ratios.size());
}

}  // namespace

int main(int argc, char** argv) {
  // `kernel_ratio --one MODEL HORIZON`: one run of one model, for an instruction counter.
  if (argc == 4 && std::string_view(argv[1]) == "--one") {
    const double h = std::atof(argv[3]);
    const std::string_view m = argv[2];
    const std::uint64_t n = m == "bare"  ? BenchModels::phold_bare(h)
                            : m == "raw" ? BenchModels::phold_raw(h)
                                         : BenchModels::phold_coroutine(h);
    std::printf("%s: %llu events\n", argv[2], static_cast<unsigned long long>(n));
    return 0;
  }
  const int pairs = argc > 1 ? std::atoi(argv[1]) : 11;
  const double horizon = argc > 2 ? std::atof(argv[2]) : BenchModels::kPholdHorizon;
  std::vector<double> raw, coro, bare_rates;
  (void)rate([&] { return BenchModels::phold_bare(horizon / 10); });  // warm caches and pools
  (void)rate([&] { return BenchModels::phold_coroutine(horizon / 10); });
  for (int i = 0; i < pairs; ++i) {
    const double bare = rate([&] { return BenchModels::phold_bare(horizon); });
    raw.push_back(rate([&] { return BenchModels::phold_raw(horizon); }) / bare);
    coro.push_back(rate([&] { return BenchModels::phold_coroutine(horizon); }) / bare);
    bare_rates.push_back(bare / 1e6);
  }
  std::sort(bare_rates.begin(), bare_rates.end());
  std::printf("PHOLD, %d pending events, %.0f s: bare loop %.1f M events per CPU-second\n",
              BenchModels::kPending, horizon, bare_rates[bare_rates.size() / 2]);
  summary("raw callbacks / bare", raw);
  summary("coroutines / bare", coro);
  return 0;
}
