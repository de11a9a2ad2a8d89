// The kernel against the limit: PHOLD with 1000 pending events run by a bare 4-ary heap loop
// (the kernel's heap and order, the same random numbers, no kernel) and by the kernel, with
// raw callbacks and with coroutine processes, alternately in one process (bare, raw,
// coroutine, textbook bare, carrying bare, bare, ...), each timed in the thread's own CPU
// time. Prints the median ratio of events per CPU-second with its range, which holds on a
// shared machine where absolute times drift. Two more bare loops say where the gap lies:
// - the textbook bare loop finds a node's least child by a branch per child, as the kernel's
//   heap did until 2026-12-23: the limit the kernel was first measured against;
// - the carrying bare loop's entries hold a third word for what each event runs, 24 bytes
//   instead of 16, as the kernel's did until 2026-12-23 (now they pack it into the order):
//   what that packing saves.
//
// Usage: kernel_ratio [--pending N] [PAIRS] [HORIZON_S]
//          (defaults 1000 pending, 11 pairs and 10^7 / N s, about 10^7 events)
//        kernel_ratio [--pending N] --one bare|textbook|carrying|raw|coro HORIZON_S
//          (one run, for an instruction counter)
// Other pending counts say how the gap moves with the heap's depth and the targets' share of
// the cache: a line of a few machines keeps a few dozen events pending, the farm of 100 cells
// about 125.

#include <algorithm>
#include <charconv>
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
  int pending = BenchModels::kPending;
  if (argc >= 3 && std::string_view(argv[1]) == "--pending") {
    const std::string_view text = argv[2];
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), pending);
    if (error != std::errc() || end != text.data() + text.size() || pending < 1 ||
        pending > 1'000'000) {
      std::fprintf(stderr, "kernel_ratio: --pending takes 1 to 1000000 events, not '%s'\n",
                   argv[2]);
      return 2;
    }
    argc -= 2;
    argv += 2;
  }
  // `kernel_ratio --one MODEL HORIZON`: one run of one model, for an instruction counter.
  if (argc == 4 && std::string_view(argv[1]) == "--one") {
    const double h = std::atof(argv[3]);
    const std::string_view m = argv[2];
    const std::uint64_t n = m == "bare"       ? BenchModels::phold_bare(h, pending)
                            : m == "textbook" ? BenchModels::phold_bare_textbook(h, pending)
                            : m == "carrying" ? BenchModels::phold_bare_carrying(h, pending)
                            : m == "raw"      ? BenchModels::phold_raw(h, pending)
                                              : BenchModels::phold_coroutine(h, pending);
    std::printf("%s: %llu events\n", argv[2], static_cast<unsigned long long>(n));
    return 0;
  }
  const int pairs = argc > 1 ? std::atoi(argv[1]) : 11;
  // As many events as 1000 pending give over the default horizon.
  const double horizon =
      argc > 2 ? std::atof(argv[2]) : BenchModels::kPholdHorizon * BenchModels::kPending / pending;
  std::vector<double> raw, coro, raw_textbook, coro_textbook, raw_carrying, coro_carrying;
  std::vector<double> bare_rates, textbook_rates, carrying_rates;
  // Warm the caches and the pools.
  (void)rate([&] { return BenchModels::phold_bare(horizon / 10, pending); });
  (void)rate([&] { return BenchModels::phold_coroutine(horizon / 10, pending); });
  for (int i = 0; i < pairs; ++i) {
    const double bare = rate([&] { return BenchModels::phold_bare(horizon, pending); });
    const double r = rate([&] { return BenchModels::phold_raw(horizon, pending); });
    const double c = rate([&] { return BenchModels::phold_coroutine(horizon, pending); });
    const double textbook =
        rate([&] { return BenchModels::phold_bare_textbook(horizon, pending); });
    const double carrying =
        rate([&] { return BenchModels::phold_bare_carrying(horizon, pending); });
    raw.push_back(r / bare);
    coro.push_back(c / bare);
    raw_textbook.push_back(r / textbook);
    coro_textbook.push_back(c / textbook);
    raw_carrying.push_back(r / carrying);
    coro_carrying.push_back(c / carrying);
    bare_rates.push_back(bare / 1e6);
    textbook_rates.push_back(textbook / 1e6);
    carrying_rates.push_back(carrying / 1e6);
  }
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::printf(
      "PHOLD, %d pending events, %.0f s: bare loop %.1f M events per CPU-second (with the "
      "textbook heap %.1f M, with 24-byte entries %.1f M)\n",
      pending, horizon, median(bare_rates), median(textbook_rates), median(carrying_rates));
  summary("raw callbacks / bare", raw);
  summary("coroutines / bare", coro);
  summary("raw / textbook bare", raw_textbook);
  summary("coroutines / textbook", coro_textbook);
  summary("raw / carrying bare", raw_carrying);
  summary("coroutines / carrying", coro_carrying);
  return 0;
}
