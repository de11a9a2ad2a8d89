// The commands about one scenario: validate, run, analyze, schedule, and calibrate.

#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/Commands.hpp"
#include "engine/InputError.hpp"
#include "engine/Trace.hpp"
#include "models/analysis/MarkovLine.hpp"
#include "models/calibration/CalibrationReport.hpp"
#include "reports/GanttSvg.hpp"
#include "scenarios/QuantityParser.hpp"
#include "scenarios/ScenarioLoader.hpp"
#include "scenarios/ScenarioRunner.hpp"
#include "scheduling/LineSchedule.hpp"

namespace cropline::cli {
namespace {

struct RunOptions {
  std::string file;
  bool json = false;
  std::optional<std::uint64_t> replications;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> horizon;
  std::optional<std::string> trace;
  bool deterministic = false;
  unsigned jobs = 0;
};

scenarios::Scenario load(const RunOptions& o) {
  scenarios::Scenario s = scenarios::ScenarioLoader::load_file(o.file);
  if (o.replications) s.run.replications = *o.replications;
  if (o.seed) s.run.seed = *o.seed;
  if (o.horizon) {
    std::string problem;
    const auto h =
        scenarios::QuantityParser::parse(*o.horizon, scenarios::Dimension::time, problem);
    if (!h || *h <= 0) {
      throw InputError(
          fmt::format("--horizon: {}", problem.empty() ? "must be positive" : problem));
    }
    s.run.horizon = engine::Time::seconds(*h);
    s.run.items.reset();
  }
  if (o.deterministic) s.make_deterministic();
  return s;
}

CLI::App* scenario_command(CLI::App& app, const char* name, const char* help,
                           std::shared_ptr<RunOptions> o) {
  CLI::App* cmd = app.add_subcommand(name, help);
  cmd->add_option("scenario", o->file, "scenario file (TOML)")->required();
  return cmd;
}

}  // namespace

void add_validate(CLI::App& app, Context& context) {
  auto o = std::make_shared<RunOptions>();
  scenario_command(app, "validate", "Check a scenario file and report every problem", o)
      ->callback([o, &context] {
        const scenarios::Scenario s = load(*o);
        fmt::print("{}: valid: scenario '{}', {} components, {} transfers\n", o->file, s.name,
                   s.line.components.size(), s.line.transfers.size());
        context.status = 0;
      });
}

void add_run(CLI::App& app, Context& context) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd =
      scenario_command(app, "run", "Run a scenario and print its KPIs with 95 % intervals", o);
  cmd->add_flag("--json", o->json, "print the results as one JSON object");
  cmd->add_option("--replications", o->replications, "override [run] replications")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", o->seed, "override [run] seed");
  cmd->add_option("--horizon", o->horizon, "override [run] with a horizon, e.g. \"8 h\"");
  cmd->add_option("--trace", o->trace, "write replication 0's activity trace to this CSV file");
  cmd->add_flag("--deterministic", o->deterministic,
                "every crop cell succeeds at every attempt and nothing breaks down");
  cmd->add_option("--jobs", o->jobs,
                  "threads for the replications (default: all cores; the numbers are the same "
                  "for any)");
  cmd->callback([o, &context] {
    const scenarios::Scenario s = load(*o);
    const bool traced = o->trace || s.trace;
    engine::Trace trace;
    const scenarios::RunSummary summary =
        scenarios::ScenarioRunner::run(s, traced ? &trace : nullptr, o->jobs);
    if (traced) {
      const std::string path = o->trace.value_or(o->file + ".trace.csv");
      std::ofstream out(path);
      out << scenarios::ScenarioRunner::trace_csv(trace);
      if (!out) throw std::runtime_error("cannot write the trace to " + path);
    }
    if (o->json) {
      fmt::print("{}\n", summary.to_json().dump(2));
    } else {
      fmt::print("{}", summary.to_table());
    }
    context.status = 0;
  });
}

void add_analyze(CLI::App& app, Context& context) {
  auto o = std::make_shared<RunOptions>();
  scenario_command(app, "analyze",
                   "Exact throughput of a line of exponential stations (Markov chain)", o)
      ->callback([o, &context] {
        const scenarios::Scenario s = load(*o);
        const models::MarkovLine m = models::MarkovLine::of_line(s.line);
        fmt::print("{}: exact steady state of {} states\n  throughput_per_h {:.6f}\n", s.name,
                   m.state_count(), 3600 * m.throughput());
        for (std::size_t i = 0; i < m.busy().size(); ++i) {
          fmt::print("  station {}: busy {:.4f} blocked {:.4f} starved {:.4f}\n", i + 1,
                     m.busy()[i], m.blocked()[i], m.starved()[i]);
        }
        context.status = 0;
      });
}

void add_schedule(CLI::App& app, Context& context) {
  struct Options {
    std::string file;
    bool json = false;
    std::optional<std::string> gantt;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "schedule", "Cycle time, bottleneck and periodic schedule of each crop cell (event graph)");
  cmd->add_option("scenario", o->file, "scenario file (TOML)")->required();
  cmd->add_flag("--json", o->json, "print the schedules as one JSON object");
  cmd->add_option("--gantt", o->gantt, "write the periodic Gantt chart to this SVG");
  cmd->callback([o, &context] {
    const scenarios::Scenario s = scenarios::ScenarioLoader::load_file(o->file);
    const scheduling::LineSchedule schedule = scheduling::LineSchedule::of(s.line);
    if (o->gantt) {
      std::ofstream out(*o->gantt, std::ios::binary);
      out << reports::GanttSvg::render(schedule.cells());
      if (!out) throw std::runtime_error("cannot write the Gantt chart to " + *o->gantt);
    }
    if (o->json) {
      fmt::print("{}\n", schedule.json(s.name).dump(2));
    } else {
      fmt::print("{}", schedule.text(s.name));
    }
    context.status = 0;
  });
}

void add_calibrate(CLI::App& app, Context& context) {
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd =
      app.add_subcommand("calibrate", "Print every calibrated model beside the papers' numbers");
  cmd->add_flag("--json", *json, "print the calibration as one JSON object");
  cmd->callback([json, &context] {
    if (*json) {
      fmt::print("{}\n", models::CalibrationReport::json().dump(2));
    } else {
      fmt::print("{}", models::CalibrationReport::text());
    }
    context.status = 0;
  });
}

}  // namespace cropline::cli
