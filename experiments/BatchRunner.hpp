#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "experiments/RunSink.hpp"
#include "experiments/Sweep.hpp"

namespace cropline::experiments {

// Runs every (point, replication) of a sweep on a pool of threads and hands each finished run
// to the sink from the calling thread, so that the sink needs no locking. Runs already in the
// sink are skipped, so a batch started again resumes where it stopped. Every run depends only
// on its point and replication, so the rows are the same whatever the number of threads,
// shards or ranks.
//
// With a stopping rule, each point first gets the sweep's replications; points whose KPI's
// 95 % half-width is still above the target get another round of that many, up to the maximum.
// Rounds are decided on the stored values only, so the result does not depend on timing.
class BatchRunner {
 public:
  struct Shard {
    std::uint64_t index = 0;  // 0-based
    std::uint64_t count = 1;
  };
  struct Task {
    std::size_t point;
    std::uint64_t replication;
  };
  // Runs a round of tasks and hands each outcome to `deliver`, on the calling thread. The
  // default runs them on a pool of `jobs` threads; an MPI executor sends them to other ranks.
  using Executor = std::function<void(const std::vector<Task>& tasks,
                                      const std::function<void(RunOutcome&&)>& deliver)>;
  struct Options {
    unsigned jobs = 0;  // 0: all cores
    Shard shard;
    // Called after every run: (runs done, runs to do).
    std::function<void(std::uint64_t, std::uint64_t)> progress;
    Executor executor;
  };
  // A point the stopping rule closed at its maximum without reaching its half-width.
  struct Unreached {
    std::size_t point = 0;
    std::uint64_t runs = 0;
    double half_width = 0;
  };
  struct Stats {
    std::uint64_t ran = 0;
    std::uint64_t skipped = 0;
    std::vector<Unreached> unreached;  // in point order
  };

  BatchRunner(const Sweep& sweep, RunSink& sink, Options options);
  Stats run();

  // Whether a run belongs to a shard: by hash of (point hash, replication), so shards do not
  // depend on the order of the points.
  static bool in_shard(const SweepPoint& p, std::uint64_t replication, Shard shard);
  static RunOutcome execute(const SweepPoint& p, std::uint64_t replication);

 private:
  void run_tasks(const std::vector<Task>& tasks, Stats& stats);
  void run_on_threads(const std::vector<Task>& tasks,
                      const std::function<void(RunOutcome&&)>& deliver);

  const Sweep& sweep_;
  RunSink& sink_;
  Options options_;
  std::uint64_t total_ = 0;
  std::uint64_t done_ = 0;
};

}  // namespace cropline::experiments
