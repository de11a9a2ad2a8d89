// The commands about many scenarios: optimize and batch.

#include <climits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "experiments/BatchRunner.hpp"
#include "experiments/Optimizer.hpp"
#include "experiments/Sweep.hpp"
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "cli/Commands.hpp"
#include "cli/Progress.hpp"
#include "engine/InputError.hpp"
#include "reports/ResultStore.hpp"

namespace cropline::cli {
namespace {

experiments::BatchRunner::Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  try {
    if (slash != std::string::npos) {
      const auto k = std::stoull(text.substr(0, slash)), n = std::stoull(text.substr(slash + 1));
      if (k >= 1 && k <= n) return {k - 1, n};
    }
  } catch (const std::exception&) {
  }
  throw InputError(fmt::format("--shard takes K/N with 1 <= K <= N, got '{}'", text));
}

// `cropline batch --mpi` in the executable without Open MPI: the same process becomes
// cropline-mpi, installed beside it, with the same arguments and environment (so that mpirun
// still sees its rank).
[[noreturn]] void hand_over_to_mpi(char** argv) {
  char self[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n > 0) {
    self[n] = '\0';
    std::string path(self);
    path = path.substr(0, path.rfind('/') + 1) + "cropline-mpi";
    if (access(path.c_str(), X_OK) == 0) {
      execv(path.c_str(), argv);
    }
  }
  throw InputError(
      "--mpi needs cropline-mpi beside cropline: this build has no MPI (CROPLINE_MPI)");
}

}  // namespace

void add_optimize(CLI::App& app, Context& context) {
  struct Options {
    experiments::Optimizer::Spec spec;
    std::vector<std::string> vary, constraints;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "optimize",
      "Choose decision variables that maximise good items per hour under constraints, by "
      "simulation with common random numbers");
  cmd->add_option("scenario", o->spec.scenario_path, "scenario file (TOML)")->required();
  cmd->add_option(
         "--vary", o->vary,
         "PATH=VALUES: a decision variable and its candidate values, as in a sweep: "
         "component.harvester.grippers=1,2,4,8 or "
         "'component.workcell.frequency={from=\"10 /min\",to=\"25 /min\",step=\"5 /min\"}'")
      ->required();
  cmd->add_option("--constraint", o->constraints,
                  "KPI>=X or KPI<=X, e.g. success_rate>=0.95 (the first is the quality axis of "
                  "the trade-off curve)");
  cmd->add_option("--objective", o->spec.objective, "KPI to maximise")->capture_default_str();
  cmd->add_option("--screening", o->spec.screening_replications, "replications of every candidate")
      ->capture_default_str();
  cmd->add_option("--replications", o->spec.final_replications,
                  "replications of the candidates confirmed")
      ->capture_default_str();
  cmd->add_option("--keep", o->spec.keep, "how many candidates to confirm")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--jobs", o->spec.jobs,
                  "threads (default: all cores; the result is the same for any)");
  cmd->add_flag("--json", o->json, "print the result as one JSON object");
  cmd->callback([o, &context] {
    for (const std::string& v : o->vary) {
      o->spec.variables.push_back(experiments::Optimizer::parse_variable(v));
    }
    for (const std::string& c : o->constraints) {
      o->spec.constraints.push_back(experiments::Optimizer::parse_constraint(c));
    }
    const experiments::Optimizer::Result r = experiments::Optimizer::run(o->spec);
    if (o->json) {
      fmt::print("{}\n", experiments::Optimizer::json(r).dump(2));
    } else {
      fmt::print("{}", experiments::Optimizer::text(r));
    }
    context.status = 0;
  });
}

void add_batch(CLI::App& app, Context& context) {
  struct Options {
    std::string sweep;
    std::string db;
    unsigned jobs = 0;
    std::string shard = "1/1";
    bool mpi = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "batch", "Run every point of a sweep into a SQLite results store (resumes if stopped)");
  cmd->add_option("sweep", o->sweep, "sweep file (TOML)")->required();
  cmd->add_option("--db", o->db, "results store (SQLite)")->required();
  cmd->add_option("--jobs", o->jobs, "threads (default: all cores)");
  cmd->add_option("--shard", o->shard, "run only shard K of N (K/N, K from 1), for job arrays");
  cmd->add_flag("--mpi", o->mpi, "spread the runs over the ranks of an MPI job (rank 0 writes)");
  cmd->callback([o, &context] {
    if (o->mpi && !context.cluster) hand_over_to_mpi(context.argv);
    const experiments::Sweep sweep = experiments::Sweep::load_file(o->sweep);
    const auto shard = parse_shard(o->shard);
    std::unique_ptr<experiments::Cluster> cluster;
    experiments::BatchRunner::Executor executor;
    if (o->mpi) {
      cluster = context.cluster(context.argc, context.argv);
      if (!cluster->coordinator()) {
        cluster->serve(sweep);
        context.status = 0;
        return;
      }
      executor = cluster->executor(sweep);
    }
    reports::ResultStore store(o->db);
    store.begin_batch(sweep);
    experiments::BatchRunner runner(sweep, store,
                                    {o->jobs, shard, progress_printer("batch"), executor});
    const auto stats = runner.run();
    store.finish_batch();
    if (cluster) cluster->stop_workers();
    fmt::print("{}: {} points, {} runs done, {} already in {}\n", sweep.name, sweep.points.size(),
               stats.ran, stats.skipped, o->db);
    context.status = 0;
  });
}

}  // namespace cropline::cli
