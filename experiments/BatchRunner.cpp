#include "experiments/BatchRunner.hpp"

#include <chrono>
#include <cmath>
#include <map>
#include <string>

#include "experiments/PointArtifacts.hpp"
#include <nlohmann/json.hpp>

#include "engine/ConfidenceInterval.hpp"
#include "engine/InputError.hpp"
#include "engine/InputUncertainty.hpp"
#include "engine/RandomStream.hpp"
#include "models/equipment/MachineState.hpp"
#include "scenarios/Precision.hpp"
#include "scenarios/ReplicationPool.hpp"
#include "scenarios/ScenarioRunner.hpp"

namespace cropline::experiments {

using scenarios::ScenarioRunner;

BatchRunner::BatchRunner(const Sweep& sweep, RunSink& sink, Options options)
    : sweep_(sweep), sink_(sink), options_(std::move(options)) {
  if (options_.shard.count == 0 || options_.shard.index >= options_.shard.count) {
    throw InputError("a shard is K/N with 1 <= K <= N");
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
  scenarios::ReplicationPool(options_.jobs)
      .run<RunOutcome>(
          tasks.size(),
          [&](std::size_t i) {
            return execute(sweep_.points[tasks[i].point], tasks[i].replication);
          },
          [&](std::size_t, RunOutcome&& o) { deliver(std::move(o)); });
}

BatchRunner::Stats BatchRunner::run() {
  Stats stats;
  // Each point's artifacts (a schedule and a traced run) on the pool too: computed one after
  // another they held --jobs 2 back by a point's short run each.
  std::vector<std::size_t> missing;
  for (std::size_t p = 0; p < sweep_.points.size(); ++p) {
    if (!sink_.has_artifacts(sweep_.points[p])) missing.push_back(p);
  }
  using Artifacts = std::map<std::string, std::string>;
  scenarios::ReplicationPool(options_.jobs)
      .run<Artifacts>(
          missing.size(),
          [&](std::size_t i) {
            const std::size_t p = missing[i];
            const bool first = p == 0 || sweep_.points[p - 1].study != sweep_.points[p].study;
            return PointArtifacts::compute(sweep_.points[p], first);
          },
          [&](std::size_t i, Artifacts&& a) {
            sink_.record_artifacts(sweep_.points[missing[i]], a);
          });
  // Each round runs replications from[p] .. reps[p] - 1 of every open point: under parameter
  // uncertainty that many at each posterior draw, runs runs(from[p]) .. runs(reps[p]) - 1.
  std::vector<std::uint64_t> reps(sweep_.points.size(), sweep_.replications);
  std::vector<std::uint64_t> from(sweep_.points.size(), 0);
  std::vector<bool> open(sweep_.points.size(), true);
  for (;;) {
    std::vector<Task> tasks;
    for (std::size_t p = 0; p < sweep_.points.size(); ++p) {
      if (!open[p]) continue;
      const scenarios::RunSpec& run = sweep_.points[p].scenario.run;
      for (std::uint64_t r = run.runs(from[p]); r < run.runs(reps[p]); ++r) {
        if (!in_shard(sweep_.points[p], r, options_.shard)) continue;
        if (sink_.has_run(sweep_.points[p], r)) {
          ++stats.skipped;  // each (point, replication) is looked at in one round only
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
      // Decided on replications 0 .. reps - 1 only, whatever else a killed batch stored, so
      // that a resumed batch takes the decisions the uninterrupted one took.
      const scenarios::RunSpec& run = sweep_.points[p].scenario.run;
      engine::InputUncertainty::ByRun v;
      for (const auto& [rep, value] : sink_.values(sweep_.points[p], sweep_.stop->kpi)) {
        if (rep < run.runs(reps[p])) v.emplace_back(rep, value);
      }
      // The Monte Carlo half-width: over the draw means of a nested design.
      const double hw = engine::InputUncertainty::mean_interval(
                            v, run.parameter_uncertainty ? run.outer_draws : 0)
                            .half_width;
      const bool reached = v.size() >= 2 && hw <= sweep_.stop->half_width;
      if (reached || reps[p] >= sweep_.stop->max_replications) {
        open[p] = false;
        if (!reached) stats.unreached.push_back({p, v.size(), hw});
        // What the report says of the rule for this point.
        sink_.record_artifacts(
            sweep_.points[p],
            {{"stopping", nlohmann::json{{"kpi", sweep_.stop->kpi},
                                         {"target_half_width", sweep_.stop->half_width},
                                         {"max_replications", sweep_.stop->max_replications},
                                         {"runs", v.size()},
                                         {"half_width", std::isfinite(hw) ? nlohmann::json(hw)
                                                                          : nlohmann::json()},
                                         {"reached", reached}}
                              .dump()}});
      } else {
        from[p] = reps[p];
        // As `run --half-width` sizes its rounds: the replications the half-width and the t
        // quantile say are needed, at least `replications` more. Under parameter uncertainty
        // the half-width is over the draws' means, which more replications at each draw do
        // not narrow as one over their root, so the rounds keep their fixed step.
        reps[p] = run.parameter_uncertainty
                      ? std::min(reps[p] + sweep_.replications, sweep_.stop->max_replications)
                      : scenarios::Precision{sweep_.stop->kpi, sweep_.stop->half_width,
                                             sweep_.stop->max_replications}
                            .next_round(reps[p], sweep_.replications, hw);
        extended = true;
      }
    }
    if (!extended) break;
  }
  for (const SweepPoint& p : sweep_.points) sink_.point_done(p);
  return stats;
}

}  // namespace cropline::experiments
