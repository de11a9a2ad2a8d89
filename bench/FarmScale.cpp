// The scale target: a generated farm (bench/Farm.hpp; 100 crop cells and 50 packing stations
// with buffers by default) run to N items and to 10 N items, each in a child process of its own
// so that the kernel's peak resident set (wait4's ru_maxrss) is that run's alone. Prints kernel
// events per CPU-second of each run (the run's own thread CPU, loading excluded) and the ratio
// of the two peak resident sets: memory is flat in the horizon when it stays near 1. Items per
// CPU-second stand beside the events: a line that needs fewer events for the same items is
// faster, though its events per CPU-second fall.
//
// Then the farm against the limit at its own depth: the mean number of events pending in the
// farm (sampled every simulated second, in a run of its own), and PAIRS pairs run alternately
// in this process of the farm to ITEMS and PHOLD's bare loop (bench/BenchModels.hpp) with that
// many pending and as many events; the median ratio of their events per CPU-second, with its
// range. The absolute rate moves with the machine's load by up to 2.4 times; the ratio less,
// but not nothing, since the farm's state lives in the second-level cache and the bare loop's
// in the first (docs/performance.md, "Scale").
//
// Usage: farm_scale [ITEMS] [CELLS] [PAIRS]   (defaults 10^6, 100 and 11: runs 10^6 and 10^7
//          items, then 11 pairs at 10^6)
//        farm_scale --one ITEMS [CELLS]   (one run in this process, for valgrind --tool=callgrind)

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <string_view>
#include <vector>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench/BenchModels.hpp"
#include "bench/Farm.hpp"
#include "bench/ThreadCpu.hpp"
#include "engine/Simulation.hpp"
#include "models/line/Line.hpp"
#include "scenarios/ScenarioLoader.hpp"
#include "scenarios/ScenarioRunner.hpp"

namespace {

using namespace cropline;

struct Measured {
  unsigned long long events = 0, completed = 0;
  double cpu_s = 0;
  double peak_rss_mib = 0;
};

Measured run(std::size_t cells, std::uint64_t items) {
  const scenarios::Scenario s =
      scenarios::ScenarioLoader::load_string(bench::Farm::scenario(cells, items), "farm.toml");
  const double start = bench::thread_cpu_s();
  const models::LineResult r = scenarios::ScenarioRunner::run_replication(s, 0);
  Measured out;
  out.cpu_s = bench::thread_cpu_s() - start;
  out.events = r.events;
  out.completed = r.completed;
  return out;
}

// The farm's mean number of pending events over a run to `items`, sampled every simulated
// second by a callback of its own (not counted among them).
double mean_pending(std::size_t cells, std::uint64_t items) {
  const scenarios::Scenario s =
      scenarios::ScenarioLoader::load_string(bench::Farm::scenario(cells, items), "farm.toml");
  engine::Simulation sim(s.run.seed, 0);
  models::Line line(sim, s.line, s.run.options(0));
  double sum = 0;
  std::uint64_t samples = 0;
  struct Sample {
    engine::Simulation* sim;
    double* sum;
    std::uint64_t* samples;
    void operator()() const {
      *sum += static_cast<double>(sim->pending_events());
      ++*samples;
      sim->schedule_in(engine::Time::seconds(1), *this);
    }
  };
  sim.schedule_in(engine::Time::seconds(1), Sample{&sim, &sum, &samples});
  (void)line.run({s.run.warmup, s.run.horizon, s.run.items});
  return samples == 0 ? 0.0 : sum / static_cast<double>(samples);
}

// Runs the farm to `items` in a child process and reads back what it measured.
bool measure(std::size_t cells, std::uint64_t items, Measured& m) {
  int fds[2];
  if (pipe(fds) != 0) return false;
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    int status = 1;
    try {
      const Measured out = run(cells, items);
      status = write(fds[1], &out, sizeof out) == sizeof out ? 0 : 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "farm_scale: %s\n", e.what());
    }
    _exit(status);
  }
  close(fds[1]);
  const bool read_all = pid > 0 && read(fds[0], &m, sizeof m) == sizeof m;
  close(fds[0]);
  int status = 0;
  rusage usage{};
  if (pid <= 0 || wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) ||
      WEXITSTATUS(status) != 0 || !read_all) {
    return false;
  }
  m.peak_rss_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 3 && std::string_view(argv[1]) == "--one") {
    const std::size_t cells = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : bench::Farm::kCells;
    const Measured m = run(cells, std::strtoull(argv[2], nullptr, 10));
    std::printf("%llu items, %llu events\n", m.completed, m.events);
    return 0;
  }
  const std::uint64_t items = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1'000'000;
  const std::size_t cells = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : bench::Farm::kCells;
  const int pairs = argc > 3 ? std::atoi(argv[3]) : 11;
  Measured runs[2];
  const std::uint64_t sizes[2] = {items, 10 * items};
  for (int k = 0; k < 2; ++k) {
    if (!measure(cells, sizes[k], runs[k])) {
      std::fprintf(stderr, "farm_scale: the run to %llu items failed\n",
                   static_cast<unsigned long long>(sizes[k]));
      return 1;
    }
    const Measured& m = runs[k];
    std::printf(
        "%zu cells, %llu items: %llu events in %.2f CPU s, %.1f M events and %.2f M items per "
        "CPU-second, peak RSS %.1f MiB\n",
        cells, m.completed, m.events, m.cpu_s, 1e-6 * static_cast<double>(m.events) / m.cpu_s,
        1e-6 * static_cast<double>(m.completed) / m.cpu_s, m.peak_rss_mib);
  }
  std::printf("peak RSS at 10x the items over 1x: %.3f\n",
              runs[1].peak_rss_mib / runs[0].peak_rss_mib);
  if (pairs < 1) return 0;

  const double pending = mean_pending(cells, items);
  const int depth = std::max(1, static_cast<int>(std::lround(pending)));
  // PHOLD runs one event a simulated second for each pending one.
  const double horizon = static_cast<double>(runs[0].events) / depth;
  std::vector<double> ratios, bare_rates, farm_rates;
  (void)bench::BenchModels::phold_bare(horizon / 10, depth);  // warm the caches
  for (int i = 0; i < pairs; ++i) {
    const Measured farm = run(cells, items);
    const double start = bench::thread_cpu_s();
    const auto events = static_cast<double>(bench::BenchModels::phold_bare(horizon, depth));
    const double bare = events / (bench::thread_cpu_s() - start);
    ratios.push_back(static_cast<double>(farm.events) / farm.cpu_s / bare);
    bare_rates.push_back(bare / 1e6);
    farm_rates.push_back(static_cast<double>(farm.events) / farm.cpu_s / 1e6);
  }
  std::sort(ratios.begin(), ratios.end());
  std::sort(bare_rates.begin(), bare_rates.end());
  std::sort(farm_rates.begin(), farm_rates.end());
  std::printf(
      "mean pending events in the farm: %.1f; in the pairs, M events per CPU-second: the farm "
      "%.1f, PHOLD's bare loop at %d pending %.1f (medians)\n",
      pending, farm_rates[farm_rates.size() / 2], depth, bare_rates[bare_rates.size() / 2]);
  std::printf("farm / bare loop at its depth  median %.3f (min %.3f, max %.3f) over %zu pairs\n",
              ratios[ratios.size() / 2], ratios.front(), ratios.back(), ratios.size());
  return 0;
}
