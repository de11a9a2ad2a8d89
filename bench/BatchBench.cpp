// Batch throughput: runs per second for a batch of the reference lines at 1 and 2 jobs, and
// what writing to SQLite costs, as the difference between a store on disk and a sink that
// keeps nothing (reported as sqlite_share of the batch time).

#include <chrono>
#include <filesystem>

#include "experiments/BatchRunner.hpp"
#include "experiments/Sweep.hpp"
#include <benchmark/benchmark.h>

#include "reports/ResultStore.hpp"

namespace {

using namespace cropline;

const experiments::Sweep& reference_sweep() {
  static const experiments::Sweep s =
      experiments::Sweep::load_string(R"(
[sweep]
name = "bench"
seed = 1
replications = 8
[[study]]
base = "kale_pipeline.toml"
[[study.parameter]]
path = "run.horizon"
values = ["8 h"]
[[study]]
base = "broccoli_row.toml"
[[study.parameter]]
path = "run.horizon"
values = ["8 h"]
[[study]]
base = "seedling_transplanter.toml"
[[study.parameter]]
path = "run.horizon"
values = ["8 h"]
)",
                                      "bench.toml", CROPLINE_SCENARIOS_DIR);
  return s;
}

// A store file that does not exist yet (the WAL files of an earlier one removed too).
std::string fresh_store(const char* name) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path + ext);
  return path;
}

// Keeps nothing: the batch without any store.
class NullSink final : public experiments::RunSink {
 public:
  bool has_run(const experiments::SweepPoint&, std::uint64_t) override { return false; }
  void record(const experiments::RunOutcome& o) override {
    benchmark::DoNotOptimize(o.kpis.size());
  }
  std::vector<std::pair<std::uint64_t, double>> values(const experiments::SweepPoint&,
                                                       const std::string&) override {
    return {};
  }
  void point_done(const experiments::SweepPoint&) override {}
  bool has_artifacts(const experiments::SweepPoint&) override { return true; }
  void record_artifacts(const experiments::SweepPoint&,
                        const std::map<std::string, std::string>&) override {}
};

void BM_BatchNoStore(benchmark::State& state) {
  const auto jobs = static_cast<unsigned>(state.range(0));
  double runs = 0;
  for (auto _ : state) {
    NullSink sink;
    runs += static_cast<double>(
        experiments::BatchRunner(reference_sweep(), sink, {jobs, {}, {}, {}}).run().ran);
  }
  state.counters["runs_per_s"] = benchmark::Counter(runs, benchmark::Counter::kIsRate);
}

void BM_BatchSqlite(benchmark::State& state) {
  const auto jobs = static_cast<unsigned>(state.range(0));
  double runs = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const std::string path = fresh_store("cropline_bench.db");
    state.ResumeTiming();
    reports::ResultStore store(path);
    store.begin_batch(reference_sweep());
    runs += static_cast<double>(
        experiments::BatchRunner(reference_sweep(), store, {jobs, {}, {}, {}}).run().ran);
    store.finish_batch();
  }
  state.counters["runs_per_s"] = benchmark::Counter(runs, benchmark::Counter::kIsRate);
}

// The store alone: the same outcomes, computed once, written again each iteration.
void BM_SqliteWriteOnly(benchmark::State& state) {
  static std::vector<experiments::RunOutcome> outcomes = [] {
    std::vector<experiments::RunOutcome> v;
    for (const auto& p : reference_sweep().points) {
      for (std::uint64_t r = 0; r < reference_sweep().replications; ++r) {
        v.push_back(experiments::BatchRunner::execute(p, r));
      }
    }
    return v;
  }();
  const std::string path =
      (std::filesystem::temp_directory_path() / "cropline_bench_w.db").string();
  double runs = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path + ext);
    state.ResumeTiming();
    reports::ResultStore store(path);
    store.begin_batch(reference_sweep());
    for (const auto& o : outcomes) store.record(o);
    for (const auto& p : reference_sweep().points) store.point_done(p);
    store.finish_batch();
    runs += static_cast<double>(outcomes.size());
  }
  state.counters["runs_per_s"] = benchmark::Counter(runs, benchmark::Counter::kIsRate);
}

BENCHMARK(BM_BatchNoStore)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BatchSqlite)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SqliteWriteOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
