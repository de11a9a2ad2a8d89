// The cropline command. It parses arguments and prints; everything it reports is computed by
// the libraries, so that tests can call the same code.

#include <chrono>
#include <cstdio>
#include <exception>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "engine/Trace.hpp"
#include "models/analysis/MarkovLine.hpp"
#include "models/calibration/CalibrationReport.hpp"
#include "reports/Export.hpp"
#include "reports/GanttSvg.hpp"
#include "reports/Report.hpp"
#include "reports/ResultStore.hpp"
#include "scenarios/BatchRunner.hpp"
#ifdef CROPLINE_WITH_MPI
#include "scenarios/MpiBatch.hpp"
#endif
#include "scenarios/Optimizer.hpp"
#include "scenarios/Quantity.hpp"
#include "scenarios/ScenarioError.hpp"
#include "scenarios/ScenarioLoader.hpp"
#include "scenarios/ScenarioRunner.hpp"
#include "scenarios/Sweep.hpp"
#include "scheduling/PickingOrders.hpp"
#include "scheduling/ScheduleBuilder.hpp"
#include "scheduling/SchedulingError.hpp"

namespace {

using namespace cropline;

constexpr int kBadInput = 2;
constexpr int kInternal = 1;

struct RunOptions {
  std::string file;
  bool json = false;
  std::optional<std::uint64_t> replications;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> horizon;
  std::optional<std::string> trace;
  bool deterministic = false;
};

scenarios::Scenario load(const RunOptions& o) {
  scenarios::Scenario s = scenarios::ScenarioLoader::load_file(o.file);
  if (o.replications) s.run.replications = *o.replications;
  if (o.seed) s.run.seed = *o.seed;
  if (o.horizon) {
    std::string problem;
    const auto h = scenarios::Quantity::parse(*o.horizon, scenarios::Dimension::time, problem);
    if (!h || *h <= 0) {
      throw std::invalid_argument(
          fmt::format("--horizon: {}", problem.empty() ? "must be positive" : problem));
    }
    s.run.horizon = engine::Time::seconds(*h);
    s.run.items.reset();
  }
  if (o.deterministic) s.make_deterministic();
  return s;
}

int cmd_validate(const RunOptions& o) {
  const scenarios::Scenario s = load(o);
  fmt::print("{}: valid: scenario '{}', {} components, {} transfers\n", o.file, s.name,
             s.line.components.size(), s.line.transfers.size());
  return 0;
}

int cmd_run(const RunOptions& o) {
  const scenarios::Scenario s = load(o);
  const bool traced = o.trace || s.trace;
  engine::Trace trace;
  const scenarios::RunSummary summary =
      scenarios::ScenarioRunner::run(s, traced ? &trace : nullptr);
  if (traced) {
    const std::string path = o.trace.value_or(o.file + ".trace.csv");
    std::ofstream out(path);
    out << scenarios::ScenarioRunner::trace_csv(trace);
    if (!out) throw std::runtime_error("cannot write the trace to " + path);
  }
  if (o.json) {
    fmt::print("{}\n", summary.to_json().dump(2));
  } else {
    fmt::print("{}", summary.to_table());
  }
  return 0;
}

int cmd_analyze(const RunOptions& o) {
  const scenarios::Scenario s = load(o);
  const models::MarkovLine m = models::MarkovLine::of_line(s.line);
  fmt::print("{}: exact steady state of {} states\n  throughput_per_h {:.6f}\n", s.name,
             m.state_count(), 3600 * m.throughput());
  for (std::size_t i = 0; i < m.busy().size(); ++i) {
    fmt::print("  station {}: busy {:.4f} blocked {:.4f} starved {:.4f}\n", i + 1, m.busy()[i],
               m.blocked()[i], m.starved()[i]);
  }
  return 0;
}

struct ScheduleOptions {
  std::string file;
  bool json = false;
  std::optional<std::string> gantt;
};

int cmd_schedule(const ScheduleOptions& o) {
  const scenarios::Scenario s = scenarios::ScenarioLoader::load_file(o.file);
  const std::vector<scheduling::CellSchedule> cells = scheduling::ScheduleBuilder::build(s.line);
  if (o.gantt) {
    std::ofstream out(*o.gantt, std::ios::binary);
    out << reports::GanttSvg::render(cells);
    if (!out) throw std::runtime_error("cannot write the Gantt chart to " + *o.gantt);
  }
  nlohmann::json json = nlohmann::json::array();
  std::string text = fmt::format("{}: cyclic schedule\n", s.name);
  for (const scheduling::CellSchedule& c : cells) {
    nlohmann::json j = c.json();
    text += c.text();
    for (const auto& comp : s.line.components) {
      const auto* seedling = std::get_if<models::SeedlingTransplanter::Spec>(&comp);
      if (!seedling || seedling->name != c.cell()) continue;
      const auto orders = scheduling::PickingOrders::compare(*seedling);
      text += scheduling::PickingOrders::text(orders);
      j["picking_orders"] = scheduling::PickingOrders::json(orders);
    }
    json.push_back(std::move(j));
  }
  if (o.json) {
    fmt::print("{}\n", nlohmann::json{{"scenario", s.name}, {"cells", json}}.dump(2));
  } else {
    fmt::print("{}", text);
  }
  return 0;
}

struct OptimizeOptions {
  scenarios::Optimizer::Spec spec;
  std::vector<std::string> vary, constraints;
  bool json = false;
};

int cmd_optimize(OptimizeOptions o) {
  for (const std::string& v : o.vary) {
    o.spec.variables.push_back(scenarios::Optimizer::parse_variable(v));
  }
  for (const std::string& c : o.constraints) {
    o.spec.constraints.push_back(scenarios::Optimizer::parse_constraint(c));
  }
  const scenarios::Optimizer::Result r = scenarios::Optimizer::run(o.spec);
  if (o.json) {
    fmt::print("{}\n", scenarios::Optimizer::json(r).dump(2));
  } else {
    fmt::print("{}", scenarios::Optimizer::text(r));
  }
  return 0;
}

struct BatchOptions {
  std::string sweep;
  std::string db;
  unsigned jobs = 0;
  std::string shard = "1/1";
  bool mpi = false;
};

scenarios::BatchRunner::Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  try {
    if (slash != std::string::npos) {
      const auto k = std::stoull(text.substr(0, slash)), n = std::stoull(text.substr(slash + 1));
      if (k >= 1 && k <= n) return {k - 1, n};
    }
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(fmt::format("--shard takes K/N with 1 <= K <= N, got '{}'", text));
}

// Progress on stderr: a bar redrawn in place on a terminal, a line every tenth otherwise.
std::function<void(std::uint64_t, std::uint64_t)> progress_printer() {
  const bool tty = isatty(STDERR_FILENO) != 0;
  const auto start = std::chrono::steady_clock::now();
  auto last_tenth = std::make_shared<std::uint64_t>(0);
  return [tty, start, last_tenth](std::uint64_t done, std::uint64_t total) {
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double rate = s > 0 ? static_cast<double>(done) / s : 0;
    const double left = rate > 0 ? static_cast<double>(total - done) / rate : 0;
    if (tty) {
      const int width = 30;
      const int fill = total ? static_cast<int>(width * done / total) : width;
      fmt::print(stderr, "\r[{:=<{}}{:<{}}] {}/{} runs, {:.1f} runs/s, {:.0f} s left ", "", fill,
                 "", width - fill, done, total, rate, left);
      if (done == total) fmt::print(stderr, "\n");
    } else if (total && (done * 10 / total > *last_tenth || done == total)) {
      *last_tenth = done * 10 / total;
      fmt::print(stderr, "batch: {}/{} runs, {:.1f} runs/s, {:.0f} s left\n", done, total, rate,
                 left);
    }
  };
}

int cmd_batch(const BatchOptions& o, int& argc, char**& argv) {
  const scenarios::Sweep sweep = scenarios::Sweep::load_file(o.sweep);
  const auto shard = parse_shard(o.shard);
  scenarios::BatchRunner::Executor executor;
#ifdef CROPLINE_WITH_MPI
  std::optional<scenarios::MpiBatch> mpi;
  if (o.mpi) {
    mpi.emplace(argc, argv);
    if (mpi->rank() != 0) {
      mpi->serve(sweep);
      return 0;
    }
    executor = mpi->executor(sweep);
  }
#else
  (void)argc;
  (void)argv;
  if (o.mpi) throw std::invalid_argument("this cropline was built without MPI (CROPLINE_MPI)");
#endif
  reports::ResultStore store(o.db);
  store.begin_batch(sweep);
  scenarios::BatchRunner runner(sweep, store, {o.jobs, shard, progress_printer(), executor});
  const auto stats = runner.run();
  store.finish_batch();
#ifdef CROPLINE_WITH_MPI
  if (mpi) mpi->stop_workers();
#endif
  fmt::print("{}: {} points, {} runs done, {} already in {}\n", sweep.name, sweep.points.size(),
             stats.ran, stats.skipped, o.db);
  return 0;
}

void add_scenario_options(CLI::App* cmd, RunOptions& o, bool run_options) {
  cmd->add_option("scenario", o.file, "scenario file (TOML)")->required();
  if (!run_options) return;
  cmd->add_flag("--json", o.json, "print the results as one JSON object");
  cmd->add_option("--replications", o.replications, "override [run] replications")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", o.seed, "override [run] seed");
  cmd->add_option("--horizon", o.horizon, "override [run] with a horizon, e.g. \"8 h\"");
  cmd->add_option("--trace", o.trace, "write replication 0's activity trace to this CSV file");
  cmd->add_flag("--deterministic", o.deterministic,
                "every crop cell succeeds at every attempt and nothing breaks down");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "cropline: discrete-event simulation and cycle scheduling of vegetable-handling "
      "lines"};
  app.require_subcommand(1);
  RunOptions validate, run, analyze;
  CLI::App* c_validate =
      app.add_subcommand("validate", "Check a scenario file and report every problem");
  add_scenario_options(c_validate, validate, false);
  CLI::App* c_run =
      app.add_subcommand("run", "Run a scenario and print its KPIs with 95 % intervals");
  add_scenario_options(c_run, run, true);
  CLI::App* c_analyze = app.add_subcommand(
      "analyze", "Exact throughput of a line of exponential stations (Markov chain)");
  add_scenario_options(c_analyze, analyze, false);

  ScheduleOptions schedule;
  CLI::App* c_schedule = app.add_subcommand(
      "schedule", "Cycle time, bottleneck and periodic schedule of each crop cell (event graph)");
  c_schedule->add_option("scenario", schedule.file, "scenario file (TOML)")->required();
  c_schedule->add_flag("--json", schedule.json, "print the schedules as one JSON object");
  c_schedule->add_option("--gantt", schedule.gantt, "write the periodic Gantt chart to this SVG");

  OptimizeOptions optimize;
  CLI::App* c_optimize = app.add_subcommand(
      "optimize",
      "Choose decision variables that maximise good items per hour under constraints, by "
      "simulation with common random numbers");
  c_optimize->add_option("scenario", optimize.spec.scenario_path, "scenario file (TOML)")
      ->required();
  c_optimize
      ->add_option(
          "--vary", optimize.vary,
          "PATH=VALUES: a decision variable and its candidate values, as in a sweep: "
          "component.harvester.grippers=1,2,4,8 or "
          "'component.workcell.frequency={from=\"10 /min\",to=\"25 /min\",step=\"5 /min\"}'")
      ->required();
  c_optimize->add_option("--constraint", optimize.constraints,
                         "KPI>=X or KPI<=X, e.g. success_rate>=0.95 (the first is the quality "
                         "axis of the trade-off curve)");
  c_optimize->add_option("--objective", optimize.spec.objective, "KPI to maximise")
      ->capture_default_str();
  c_optimize
      ->add_option("--screening", optimize.spec.screening_replications,
                   "replications of every candidate")
      ->capture_default_str();
  c_optimize
      ->add_option("--replications", optimize.spec.final_replications,
                   "replications of the candidates confirmed")
      ->capture_default_str();
  c_optimize->add_option("--keep", optimize.spec.keep, "how many candidates to confirm")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c_optimize->add_flag("--json", optimize.json, "print the result as one JSON object");

  BatchOptions batch;
  CLI::App* c_batch = app.add_subcommand(
      "batch", "Run every point of a sweep into a SQLite results store (resumes if stopped)");
  c_batch->add_option("sweep", batch.sweep, "sweep file (TOML)")->required();
  c_batch->add_option("--db", batch.db, "results store (SQLite)")->required();
  c_batch->add_option("--jobs", batch.jobs, "threads (default: all cores)");
  c_batch->add_option("--shard", batch.shard, "run only shard K of N (K/N), for job arrays");
  c_batch->add_flag("--mpi", batch.mpi,
                    "spread the runs over the ranks of an MPI job (rank 0 writes)");
  std::string merge_out;
  std::vector<std::string> merge_in;
  CLI::App* c_merge =
      app.add_subcommand("merge", "Merge results stores (shards) into one, value for value");
  c_merge->add_option("out", merge_out, "store to merge into (created if missing)")->required();
  c_merge->add_option("in", merge_in, "stores to merge from")->required()->check(CLI::ExistingFile);

  std::string export_db, export_format = "csv", export_table = "points";
  CLI::App* c_export =
      app.add_subcommand("export", "Print a results store's tables as CSV or JSON");
  c_export->add_option("db", export_db, "results store")->required()->check(CLI::ExistingFile);
  c_export->add_option("--format", export_format, "csv or json")
      ->check(CLI::IsMember({"csv", "json"}))
      ->capture_default_str();
  c_export->add_option("--table", export_table, "points (means and intervals) or runs")
      ->check(CLI::IsMember({"points", "runs"}))
      ->capture_default_str();

  std::string report_db, report_out;
  std::optional<std::int64_t> report_batch;
  CLI::App* c_report = app.add_subcommand("report", "Write a batch's self-contained HTML report");
  c_report->add_option("db", report_db, "results store")->required()->check(CLI::ExistingFile);
  c_report->add_option("-o,--output", report_out, "HTML file to write")->required();
  c_report->add_option("--batch", report_batch, "batch id (default: the latest)");

  bool calibrate_json = false;
  CLI::App* c_calibrate =
      app.add_subcommand("calibrate", "Print every calibrated model beside the papers' numbers");
  c_calibrate->add_flag("--json", calibrate_json, "print the calibration as one JSON object");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kBadInput;
  }
  try {
    if (c_validate->parsed()) return cmd_validate(validate);
    if (c_run->parsed()) return cmd_run(run);
    if (c_analyze->parsed()) return cmd_analyze(analyze);
    if (c_schedule->parsed()) return cmd_schedule(schedule);
    if (c_optimize->parsed()) return cmd_optimize(optimize);
    if (c_batch->parsed()) return cmd_batch(batch, argc, argv);
    if (c_report->parsed()) {
      const std::string html = reports::Report::html(report_db, report_batch);
      std::ofstream out(report_out, std::ios::binary);
      out << html;
      if (!out) throw std::runtime_error("cannot write " + report_out);
      fmt::print("report: {} ({} KiB)\n", report_out, html.size() / 1024);
      return 0;
    }
    if (c_export->parsed()) {
      fmt::print("{}",
                 reports::Export::write(export_db,
                                        export_table == "runs" ? reports::Export::Table::runs
                                                               : reports::Export::Table::points,
                                        export_format == "json" ? reports::Export::Format::json
                                                                : reports::Export::Format::csv));
      return 0;
    }
    if (c_merge->parsed()) {
      reports::ResultStore store(merge_out);
      for (const std::string& in : merge_in) store.merge_from(in);
      fmt::print("merged {} stores into {}\n", merge_in.size(), merge_out);
      return 0;
    }
    if (c_calibrate->parsed()) {
      if (calibrate_json) {
        fmt::print("{}\n", models::CalibrationReport::json().dump(2));
      } else {
        fmt::print("{}", models::CalibrationReport::text());
      }
      return 0;
    }
  } catch (const scenarios::ScenarioError& e) {
    fmt::print(stderr, "{}\n", e.what());
    return kBadInput;
  } catch (const scheduling::SchedulingError& e) {
    fmt::print(stderr, "cropline: {}\n", e.what());
    return kBadInput;
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "cropline: {}\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "cropline: internal error: {}\n", e.what());
    return kInternal;
  }
  return 0;
}
