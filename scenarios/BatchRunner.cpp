#include "scenarios/BatchRunner.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

#include "engine/ConfidenceInterval.hpp"
#include "engine/RandomStream.hpp"
#include "models/equipment/MachineState.hpp"
#include "scenarios/ScenarioRunner.hpp"

namespace cropline::scenarios {

BatchRunner::BatchRunner(const Sweep& sweep, RunSink& sink, Options options)
    : sweep_(sweep), sink_(sink), options_(std::move(options)) {
  if (options_.jobs == 0) options_.jobs = std::max(1u, std::thread::hardware_concurrency());
  if (options_.shard.count == 0 || options_.shard.index >= options_.shard.count) {
    throw std::invalid_argument("a shard is K/N with 1 <= K <= N");
  }
}

bool BatchRunner::in_shard(const SweepPoint& p, std::uint64_t replication, Shard shard) {
  if (shard.count == 1) return true;
  const std::uint64_t h =
      engine::RandomStream::hash_name(p.hash + "/" + std::to_string(replication));
  return h % shard.count == shard.index;
}

RunOutcome BatchRunner::execute(const SweepPoint& p, std::uint64_t replication) {
  const auto start = std::chrono::steady_clock::now();
  const models::LineResult r = ScenarioRunner::run_replication(p.scenario, replication);
  RunOutcome o;
  o.point = &p;
  o.replication = replication;
  o.seed = p.scenario.run.seed;
  o.events = r.events;
  o.kpis = ScenarioRunner::kpi_values(p.scenario, r);
  for (const auto& m : r.machines) {
    for (std::size_t k = 0; k < m.shares.size(); ++k) {
      o.machine_states.emplace_back(m.name, models::kMachineStateNames[k], m.shares[k]);
    }
  }
  o.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return o;
}

void BatchRunner::run_tasks(const std::vector<Task>& tasks, Stats& stats) {
  auto deliver = [&](RunOutcome&& o) {
    sink_.record(o);
    ++stats.ran;
    ++done_;
    if (options_.progress) options_.progress(done_, total_);
  };
  if (options_.executor) {
    options_.executor(tasks, deliver);
  } else {
    run_on_threads(tasks, deliver);
  }
}

void BatchRunner::run_on_threads(const std::vector<Task>& tasks,
                                 const std::function<void(RunOutcome&&)>& deliver) {
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<RunOutcome> finished;
  std::exception_ptr failure;
  std::size_t outstanding = tasks.size();

  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= tasks.size()) return;
      try {
        RunOutcome o = execute(sweep_.points[tasks[i].point], tasks[i].replication);
        std::lock_guard lock(mutex);
        finished.push_back(std::move(o));
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
        next.store(tasks.size());
      }
      ready.notify_one();
    }
  };
  std::vector<std::jthread> pool;
  const auto n = static_cast<unsigned>(
      std::min<std::size_t>(options_.jobs, std::max<std::size_t>(tasks.size(), 1)));
  for (unsigned t = 0; t < n; ++t) pool.emplace_back(worker);

  // The calling thread is the only writer.
  while (outstanding > 0) {
    std::unique_lock lock(mutex);
    ready.wait(lock, [&] { return !finished.empty() || failure; });
    if (failure && finished.empty()) break;
    RunOutcome o = std::move(finished.front());
    finished.pop_front();
    lock.unlock();
    deliver(std::move(o));
    --outstanding;
  }
  pool.clear();  // joins
  if (failure) std::rethrow_exception(failure);
}

BatchRunner::Stats BatchRunner::run() {
  Stats stats;
  std::vector<std::uint64_t> reps(sweep_.points.size(), sweep_.replications);
  std::vector<bool> open(sweep_.points.size(), true);
  for (bool first = true;; first = false) {
    std::vector<Task> tasks;
    for (std::size_t p = 0; p < sweep_.points.size(); ++p) {
      if (!open[p]) continue;
      for (std::uint64_t r = 0; r < reps[p]; ++r) {
        if (!in_shard(sweep_.points[p], r, options_.shard)) continue;
        if (sink_.has_run(sweep_.points[p], r)) {
          if (first) ++stats.skipped;
          continue;
        }
        tasks.push_back({p, r});
      }
    }
    total_ = done_ + tasks.size();
    run_tasks(tasks, stats);
    // Sequential stopping needs every replication of a point, so not within a shard.
    if (!sweep_.stop || options_.shard.count > 1) break;
    bool extended = false;
    for (std::size_t p = 0; p < sweep_.points.size(); ++p) {
      if (!open[p]) continue;
      const std::vector<double> v = sink_.values(sweep_.points[p], sweep_.stop->kpi);
      const double hw = engine::ConfidenceInterval::student_t(v).half_width;
      if ((v.size() >= 2 && hw <= sweep_.stop->half_width) ||
          reps[p] >= sweep_.stop->max_replications) {
        open[p] = false;
      } else {
        reps[p] = std::min(reps[p] + sweep_.replications, sweep_.stop->max_replications);
        extended = true;
      }
    }
    if (!extended) break;
  }
  for (const SweepPoint& p : sweep_.points) sink_.point_done(p);
  return stats;
}

}  // namespace cropline::scenarios
