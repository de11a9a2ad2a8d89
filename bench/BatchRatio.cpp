// A batch end to end, as `cropline batch` runs it: a sweep into a fresh SQLite store with one
// job and with two, alternately (1, 2, 1, 2, ...). Prints, as medians with their range:
//   - the speed-up of two jobs over one (wall-clock seconds of the one over those of the two),
//     and the CPU seconds two jobs spend for the CPU seconds one spends (1.00: nothing wasted);
//   - the SQLite share: CPU the store's calls take on the thread that makes them (every store
//     call is made on the calling thread) over the process's CPU for the whole batch.
//
// Usage: batch_ratio SWEEP [PAIRS] [REPLICATIONS]   (defaults: 3 pairs, the sweep's replications)

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "experiments/BatchRunner.hpp"
#include "experiments/Sweep.hpp"
#include <unistd.h>

#include "reports/ResultStore.hpp"

namespace {

using namespace cropline;

double clock_s(clockid_t id) {
  timespec t{};
  clock_gettime(id, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Passes every call on to the store and adds up the calling thread's CPU time inside them.
class TimedSink final : public experiments::RunSink {
 public:
  explicit TimedSink(reports::ResultStore& store) : store_(store) {}
  double store_cpu_s = 0;
  std::map<std::string, double> by_call;  // CPU seconds by the store's method

  template <class F>
  auto timed(const char* call, F&& f) {
    struct Add {
      double& total;
      double& mine;
      double start;
      ~Add() {
        const double d = clock_s(CLOCK_THREAD_CPUTIME_ID) - start;
        total += d;
        mine += d;
      }
    } add{store_cpu_s, by_call[call], clock_s(CLOCK_THREAD_CPUTIME_ID)};
    return f();
  }
  bool has_run(const experiments::SweepPoint& p, std::uint64_t r) override {
    return timed("has_run", [&] { return store_.has_run(p, r); });
  }
  void record(const experiments::RunOutcome& o) override {
    timed("record", [&] { store_.record(o); });
  }
  std::vector<std::pair<std::uint64_t, double>> values(const experiments::SweepPoint& p,
                                                       const std::string& kpi) override {
    return timed("values", [&] { return store_.values(p, kpi); });
  }
  void point_done(const experiments::SweepPoint& p) override {
    timed("point_done", [&] { store_.point_done(p); });
  }
  bool has_artifacts(const experiments::SweepPoint& p) override {
    return timed("has_artifacts", [&] { return store_.has_artifacts(p); });
  }
  void record_artifacts(const experiments::SweepPoint& p,
                        const std::map<std::string, std::string>& a) override {
    timed("record_artifacts", [&] { store_.record_artifacts(p, a); });
  }

 private:
  reports::ResultStore& store_;
};

struct Measured {
  double wall_s, cpu_s, store_share;
  std::uint64_t runs;
  std::map<std::string, double> by_call;  // shares of the process's CPU
};

Measured batch(const experiments::Sweep& sweep, unsigned jobs) {
  // Named by the process, so that two measurements at once (a test among them) do not share it.
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("cropline_batch_ratio_" + std::to_string(::getpid()) + ".db"))
                               .string();
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path + ext);
  const double wall0 = clock_s(CLOCK_MONOTONIC), cpu0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
  std::optional<reports::ResultStore> store;
  double store_cpu = 0;
  const auto timed = [&](auto&& f) {
    const double start = clock_s(CLOCK_THREAD_CPUTIME_ID);
    f();
    store_cpu += clock_s(CLOCK_THREAD_CPUTIME_ID) - start;
  };
  double open_cpu = 0, close_cpu = 0;
  timed([&] {
    store.emplace(path);
    store->begin_batch(sweep);
  });
  open_cpu = store_cpu;
  TimedSink sink(*store);
  const std::uint64_t runs = experiments::BatchRunner(sweep, sink, {jobs, {}, {}, {}}).run().ran;
  timed([&] {
    store->finish_batch();
    store.reset();
  });
  close_cpu = store_cpu - open_cpu;
  store_cpu += sink.store_cpu_s;
  const double cpu = clock_s(CLOCK_PROCESS_CPUTIME_ID) - cpu0;
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path + ext);
  std::map<std::string, double> by_call = sink.by_call;
  by_call["open and begin_batch"] = open_cpu;
  by_call["finish_batch and close"] = close_cpu;
  for (auto& [call, s] : by_call) s /= cpu;
  return {clock_s(CLOCK_MONOTONIC) - wall0, cpu, store_cpu / cpu, runs, std::move(by_call)};
}

void summary(const char* what, std::vector<double> v, const char* unit = "") {
  std::sort(v.begin(), v.end());
  std::printf("%-34s median %.3f%s (min %.3f, max %.3f) over %zu pairs\n", what, v[v.size() / 2],
              unit, v.front(), v.back(), v.size());
}

}  // namespace

int main(int argc, char** argv) try {
  if (argc < 2) {
    std::fprintf(stderr, "usage: batch_ratio SWEEP [PAIRS] [REPLICATIONS]\n");
    return 2;
  }
  experiments::Sweep sweep = experiments::Sweep::load_file(argv[1]);
  const int pairs = argc > 2 ? std::atoi(argv[2]) : 3;
  if (argc > 3) sweep.replications = std::strtoull(argv[3], nullptr, 10);
  std::vector<double> speedup, cpu_ratio, share1, share2, cpu1;
  std::uint64_t runs = 0;
  std::map<std::string, std::vector<double>> by_call;
  for (int k = 0; k < pairs; ++k) {
    const Measured one = batch(sweep, 1);
    for (const auto& [call, share] : one.by_call) by_call[call].push_back(100 * share);
    const Measured two = batch(sweep, 2);
    runs = one.runs;
    speedup.push_back(one.wall_s / two.wall_s);
    cpu_ratio.push_back(two.cpu_s / one.cpu_s);
    share1.push_back(100 * one.store_share);
    share2.push_back(100 * two.store_share);
    cpu1.push_back(one.cpu_s);
  }
  std::printf("%s: %zu points, %llu runs per batch\n", sweep.name.c_str(), sweep.points.size(),
              static_cast<unsigned long long>(runs));
  summary("CPU seconds, 1 job", cpu1, " s");
  summary("speed-up, 2 jobs over 1 (wall)", speedup, "x");
  summary("CPU, 2 jobs over 1", cpu_ratio);
  summary("SQLite share of CPU, 1 job", share1, " %");
  summary("SQLite share of CPU, 2 jobs", share2, " %");
  std::printf("the 1-job share by call:\n");
  for (const auto& [call, shares] : by_call) summary(("  " + call).c_str(), shares, " %");
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "batch_ratio: %s\n", e.what());
  return 2;
}
