// The cropline command: one registration function per command (its subcommand, options and
// callback, each calling one library function), and the one place where what escapes a
// command becomes an exit status. Kept in one translation unit because CLI11, header-only,
// costs a quarter of a minute to compile in each.

#include "cli/Cli.hpp"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "experiments/BatchRunner.hpp"
#include "experiments/Comparison.hpp"
#include "experiments/Optimizer.hpp"
#include "experiments/Selection.hpp"
#include "experiments/Sensitivity.hpp"
#include "experiments/Sweep.hpp"
#include "experiments/Validation.hpp"
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "cli/Console.hpp"
#include "cli/Progress.hpp"
#include "engine/InputError.hpp"
#include "engine/IoError.hpp"
#include "engine/Trace.hpp"
#include "models/analysis/MarkovLine.hpp"
#include "models/calibration/CalibrationReport.hpp"
#include "models/calibration/CalibrationSet.hpp"
#include "models/line/Limits.hpp"
#include "reports/Animation.hpp"
#include "reports/BlockWriter.hpp"
#include "reports/Export.hpp"
#include "reports/GanttSvg.hpp"
#include "reports/OutputFile.hpp"
#include "reports/Report.hpp"
#include "reports/ResultStore.hpp"
#include "reports/TornadoSvg.hpp"
#include "reports/WarmupSvg.hpp"
#include "scenarios/QuantityParser.hpp"
#include "scenarios/ScenarioDescription.hpp"
#include "scenarios/ScenarioError.hpp"
#include "scenarios/ScenarioLoader.hpp"
#include "scenarios/ScenarioRunner.hpp"
#include "scenarios/WarmupStudy.hpp"
#include "scheduling/LineSchedule.hpp"

namespace cropline::cli {

constexpr int kBadInput = 2;
constexpr int kInternal = 1;

namespace {

// Every --json output: a path on the command line (a scenario's folder, a trial's file) need
// not be UTF-8, and JSON must be, so a byte that is none becomes U+FFFD instead of stopping
// the command with an internal error.
void print_json(const nlohmann::json& j) {
  fmt::print("{}\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
}

// What every command's registration shares: the process's arguments (an MPI batch needs
// them), the cluster factory, and the exit status the command sets.
struct Context {
  int& argc;
  char**& argv;
  const ClusterFactory& cluster;
  int status = 0;
};

// A check for a whole-number option, with a message that says what it takes.
CLI::Validator whole_number(std::int64_t min, std::int64_t max) {
  return CLI::Validator(
      [min, max](std::string& text) -> std::string {
        std::int64_t v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec != std::errc() || end != text.data() + text.size() || v < min || v > max) {
          return fmt::format("takes a whole number from {} to {}, found '{}'", min, max, text);
        }
        return {};
      },
      fmt::format("INT in [{}, {}]", min, max));
}

struct RunOptions {
  std::string file;
  bool json = false;
  std::optional<std::uint64_t> replications;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> horizon;
  std::optional<std::string> trace;
  bool deterministic = false;
  unsigned jobs = 0;
  std::optional<std::string> half_width;  // KPI=X: run to that precision
  std::uint64_t max_replications = 1000;
};

// "--half-width good_per_h=5": the KPI and the half-width to run it to.
scenarios::Precision precision_option(const std::string& text, std::uint64_t max_replications) {
  const auto eq = text.find('=');
  double value = 0;
  if (eq != std::string::npos) {
    const char* begin = text.data() + eq + 1;
    const char* end = text.data() + text.size();
    const auto [stop, ec] = std::from_chars(begin, end, value);
    // Its KPI and sign are checked where it is run to (Precision::check).
    if (ec == std::errc() && stop == end && eq > 0)
      return {text.substr(0, eq), value, max_replications};
  }
  throw InputError(fmt::format(
      "--half-width: expected KPI=HALF_WIDTH in the KPI's unit, such as good_per_h=5, found '{}'",
      text));
}

// --replications, --seed and --horizon, which override a scenario's [run] (`of`: " of both"
// where two are run).
void add_overrides(CLI::App* cmd, RunOptions& o, const std::string& of = "") {
  cmd->add_option("--replications", o.replications, "override [run] replications" + of)
      ->check(whole_number(1, models::Limits::kReplications));
  cmd->add_option("--seed", o.seed, "override [run] seed" + of)->check(whole_number(0, INT64_MAX));
  cmd->add_option("--horizon", o.horizon, "override [run]" + of + " with a horizon, e.g. \"8 h\"");
}

// --half-width KPI=X and the --max-replications it may run to.
void add_precision(CLI::App* cmd, RunOptions& o, const std::string& help) {
  CLI::Option* half_width = cmd->add_option("--half-width", o.half_width, help);
  cmd->add_option("--max-replications", o.max_replications,
                  "with --half-width: stop at this many replications (default 1000)")
      ->check(whole_number(2, models::Limits::kReplications))
      ->needs(half_width);
}

// The result as one JSON object (--json) or as text; only the one printed is made.
template <class Json, class Text>
void print_result(bool json, const Json& as_json, const Text& as_text) {
  if (json) {
    print_json(as_json());
  } else {
    fmt::print("{}", as_text());
  }
}

// A time given on the command line, such as "90 s" or "2 min", checked as a scenario's times
// are: a positive one (a horizon) or one that is not negative (a window's end).
engine::Time time_option(const char* option, const std::string& text, bool positive) {
  std::string problem;
  const auto t = scenarios::QuantityParser::parse(text, scenarios::Dimension::time, problem);
  if (!t) throw InputError(fmt::format("{}: {}", option, problem));
  if (positive ? !(*t > 0) : *t < 0) {
    throw InputError(
        fmt::format("{}: {}", option, positive ? "must be positive" : "must not be negative"));
  }
  const std::string why = scenarios::QuantityParser::time_problem(*t, positive);
  if (!why.empty()) throw InputError(fmt::format("{}: \"{}\" {}", option, text, why));
  return engine::Time::seconds(*t);
}

// --replications, --seed, --horizon and --deterministic over what a scenario's [run] says.
void apply_overrides(scenarios::Scenario& s, const RunOptions& o) {
  if (o.replications) s.run.replications = *o.replications;
  if (o.seed) s.run.seed = *o.seed;
  if (o.horizon) {
    s.run.horizon = time_option("--horizon", *o.horizon, true);
    s.run.items.reset();
    if (!s.run.ends_within_the_clock()) {
      throw InputError(fmt::format(
          "--horizon: \"{}\" after the scenario's warm-up of {:.6g} s ends beyond the longest "
          "time cropline represents (about 292 years)",
          *o.horizon, s.run.warmup.to_seconds()));
    }
  }
  if (o.deterministic) s.make_deterministic();
}

scenarios::Scenario load(const RunOptions& o) {
  scenarios::Scenario s = scenarios::ScenarioLoader::load_file(o.file);
  apply_overrides(s, o);
  return s;
}

CLI::App* scenario_command(CLI::App& app, const char* name, const char* help,
                           std::shared_ptr<RunOptions> o) {
  CLI::App* cmd = app.add_subcommand(name, help);
  cmd->add_option("scenario", o->file, "scenario file (TOML)")->required();
  return cmd;
}

void add_validate(CLI::App& app, Context& context) {
  struct Options {
    std::vector<std::string> files;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "Check scenario files, or sweep files and every point of each, and report every problem");
  cmd->add_option("files", o->files, "scenario or sweep files (TOML)")->required();
  cmd->add_flag("--json", o->json,
                "print the outcome as one JSON object, every problem with its file, line and "
                "column (the exit status is the same)");
  cmd->callback([o, &context] {
    std::vector<experiments::Validation> all;
    std::vector<scenarios::Diagnostic> problems;
    std::size_t invalid = 0;
    for (const std::string& file : o->files) {
      all.push_back(experiments::Validation::of_file(file));
      const experiments::Validation& v = all.back();
      if (!v.valid()) {
        ++invalid;
        problems.insert(problems.end(), v.diagnostics.begin(), v.diagnostics.end());
      } else if (!o->json) {
        fmt::print("{}", v.text());  // as each is found, before the problems of all
      }
    }
    if (o->json) {
      print_json(experiments::Validation::json(all));
      if (invalid > 0) {
        const std::string where = all.size() == 1
                                      ? scenarios::Diagnostic::printable(o->files.front())
                                      : fmt::format("{} of {} files", invalid, all.size());
        Console::error(fmt::format("cropline: {}: {} problem{}, in the JSON on standard output\n",
                                   where, problems.size(), problems.size() == 1 ? "" : "s"));
      }
      context.status = invalid == 0 ? 0 : kBadInput;
      return;
    }
    if (invalid > 0) throw scenarios::ScenarioError(problems);
    context.status = 0;
  });
}

void add_run(CLI::App& app, Context& context) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd =
      scenario_command(app, "run", "Run a scenario and print its KPIs with 95 % intervals", o);
  cmd->add_flag("--json", o->json, "print the results as one JSON object");
  add_overrides(cmd, *o);
  cmd->add_option("--trace", o->trace, "write replication 0's activity trace to this CSV file");
  cmd->add_flag("--deterministic", o->deterministic,
                "every crop cell succeeds at every attempt and nothing breaks down");
  cmd->add_option("--jobs", o->jobs,
                  "threads for the replications (default: all cores; the numbers are the same "
                  "for any)");
  add_precision(cmd, *o,
                "add replications until this KPI's 95 % half-width is at most this, e.g. "
                "good_per_h=5 (in the KPI's unit); --replications is the first round");
  cmd->callback([o, &context] {
    const scenarios::Scenario s = load(*o);
    std::optional<scenarios::Precision> precision;
    if (o->half_width) precision = precision_option(*o->half_width, o->max_replications);
    const auto run = [&](engine::Trace* trace, unsigned jobs, const auto& progress) {
      return precision ? scenarios::ScenarioRunner::run(s, *precision, trace, jobs, progress)
                       : scenarios::ScenarioRunner::run(s, trace, jobs, progress);
    };
    const bool traced = o->trace || s.trace;
    const std::string trace_path = o->trace.value_or(o->file + ".trace.csv");
    if (traced && reports::OutputFile::same_file(trace_path, o->file)) {
      throw InputError(
          fmt::format("{} is the scenario: refusing to write the trace over it", trace_path));
    }
    const auto progress = Console::stderr_is_terminal()
                              ? progress_printer("run")
                              : std::function<void(std::uint64_t, std::uint64_t)>{};
    std::optional<scenarios::RunSummary> summary;
    if (traced) {
      // Written as the run goes, a block at a time, so that a long run's trace is never whole
      // in memory; a run that fails leaves no file.
      reports::OutputFile::stream(
          trace_path, {o->file}, [&](const reports::OutputFile::Writer& put) {
            reports::BlockWriter out(put);
            out.add(reports::Export::trace_csv_header());
            engine::Trace trace(
                [&](const engine::TraceRecord& r) { out.add(reports::Export::trace_csv_row(r)); });
            summary = run(&trace, o->jobs, progress);
            out.flush();
          });
    } else {
      summary = run(nullptr, o->jobs, progress);
    }
    print_result(
        o->json, [&] { return summary->to_json(); }, [&] { return summary->to_table(); });
    context.status = 0;
  });
}

void add_compare(CLI::App& app, Context& context) {
  struct Options {
    RunOptions run;  // run.file is A
    std::vector<std::string> alternatives;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "Run scenarios with common random numbers and give each KPI's paired difference from the "
      "first");
  cmd->add_option("a", o->run.file,
                  "scenario A (TOML): its seed and replications are every scenario's")
      ->required();
  cmd->add_option("alternatives", o->alternatives,
                  "scenarios B, C, ... (TOML, up to 25); with more than one, each difference's "
                  "interval is widened so that a KPI's differences from A hold together at 95 %")
      ->required();
  cmd->add_flag("--json", o->run.json, "print the comparison as one JSON object");
  add_overrides(cmd, o->run, " of all");
  cmd->add_flag("--deterministic", o->run.deterministic,
                "every crop cell succeeds at every attempt and nothing breaks down");
  cmd->add_option("--jobs", o->run.jobs, "threads (default: all cores; the numbers are the same)");
  add_precision(cmd, o->run,
                "add replications to all until this KPI's paired differences have a "
                "half-width of at most this, e.g. good_per_h=2 (in the KPI's unit)");
  cmd->callback([o, &context] {
    const scenarios::Scenario a = load(o->run);
    std::vector<scenarios::Scenario> alternatives;
    for (const std::string& file : o->alternatives) {
      RunOptions of = o->run;
      of.file = file;
      alternatives.push_back(load(of));
    }
    const auto progress = Console::stderr_is_terminal() ? progress_printer("compare")
                                                        : experiments::Comparison::Progress{};
    const std::vector<experiments::Comparison> family =
        o->run.half_width
            ? experiments::Comparison::run(
                  a, alternatives, precision_option(*o->run.half_width, o->run.max_replications),
                  o->run.jobs, progress)
            : experiments::Comparison::run(a, std::move(alternatives), o->run.jobs, progress);
    print_result(
        o->run.json, [&] { return experiments::Comparison::json(family); },
        [&] { return experiments::Comparison::text(family); });
    context.status = 0;
  });
}

void add_select(CLI::App& app, Context& context) {
  struct Options {
    RunOptions run;
    std::vector<std::string> others;  // A, B, ...: scenario files, or one sweep
    std::optional<std::string> study;
    std::vector<std::string> vary;
    experiments::Selection::Request request;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "select",
      "Choose the best of several scenarios in one KPI, with a 95 % guarantee whenever the best "
      "leads the rest by --delta (Kim and Nelson's procedure, common random numbers)");
  cmd->add_option("files", o->others,
                  "scenarios A, B, ... (TOML, 2 to 26; A's seed is every one's), or one sweep "
                  "whose study's points are the lines")
      ->required();
  cmd->add_option("--study", o->study, "with a sweep of several studies: the one to select from");
  cmd->add_option("--vary", o->vary,
                  "PATH=VALUES, with one scenario: the lines are its points over these values, "
                  "as optimize's --vary makes them (component.harvester.grippers=1,2,4)");
  cmd->add_option("--kpi", o->request.kpi, "the KPI to choose by (default good_per_h)");
  cmd->add_option("--delta", o->request.delta,
                  "the indifference zone: the smallest difference in the KPI worth telling "
                  "apart, in its unit")
      ->required();
  cmd->add_flag("--lowest", o->request.lowest,
                "choose the lowest (a cycle time, scrap) instead of the highest");
  cmd->add_option("--first-stage", o->request.first_stage,
                  "runs of each line before any leaves (default: A's [run] replications)")
      ->check(whole_number(2, models::Limits::kReplications));
  cmd->add_option("--max-replications", o->request.max_replications,
                  "stop at this many runs of a line, not separated (default 1000)")
      ->check(whole_number(2, models::Limits::kReplications));
  cmd->add_option("--seed", o->run.seed, "override [run] seed of all")
      ->check(whole_number(0, INT64_MAX));
  cmd->add_option("--horizon", o->run.horizon,
                  "override [run] of all with a horizon, e.g. \"8 h\"");
  cmd->add_option("--jobs", o->run.jobs, "threads (default: all cores; the numbers are the same)");
  cmd->add_flag("--json", o->run.json, "print the selection as one JSON object");
  cmd->callback([o, &context] {
    std::vector<scenarios::Scenario> lines;
    if (!o->vary.empty()) {
      if (o->others.size() != 1 || o->study) {
        throw InputError("--vary makes the lines from one scenario file, without --study");
      }
      std::vector<experiments::Optimizer::Variable> variables;
      for (const std::string& v : o->vary) {
        variables.push_back(experiments::Optimizer::parse_variable(v));
      }
      // The first stage's default, as for scenario files: the scenario's replications.
      const std::uint64_t replications =
          scenarios::ScenarioLoader::load_file(o->others.front()).run.replications;
      lines = experiments::Selection::points_of(
          experiments::Optimizer::candidates(o->others.front(), variables, replications),
          std::nullopt);
      for (scenarios::Scenario& s : lines) {
        apply_overrides(s, o->run);
        s.path = o->others.front();
      }
    } else if (o->others.size() == 1 && experiments::Validation::is_sweep_file(o->others.front())) {
      lines = experiments::Selection::points_of(experiments::Sweep::load_file(o->others.front()),
                                                o->study);
      for (scenarios::Scenario& s : lines) apply_overrides(s, o->run);
    } else {
      if (o->study) throw InputError("--study names a study of a sweep: give one sweep file");
      for (const std::string& file : o->others) {
        RunOptions of = o->run;
        of.file = file;
        lines.push_back(load(of));
      }
    }
    const auto progress = Console::stderr_is_terminal() ? progress_printer("select")
                                                        : experiments::Selection::Progress{};
    const experiments::Selection s =
        experiments::Selection::run(std::move(lines), o->request, o->run.jobs, progress);
    print_result(
        o->run.json, [&] { return s.json(); }, [&] { return s.text(); });
    context.status = 0;
  });
}

void add_warmup(CLI::App& app, Context& context) {
  struct Options {
    RunOptions run;
    std::uint32_t intervals = scenarios::WarmupStudy::kIntervals;
    std::optional<std::string> svg;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = scenario_command(
      app, "warmup",
      "Whether the scenario's warm-up is long enough: where its runs' WIP and throughput settle "
      "(MSER-5)",
      std::shared_ptr<RunOptions>(o, &o->run));
  cmd->add_flag("--json", o->run.json, "print the study as one JSON object, with each series");
  add_overrides(cmd, o->run);
  cmd->add_option("--intervals", o->intervals,
                  "intervals the run is measured in, warm-up included (default 1000)")
      ->check(whole_number(10, 100000));
  cmd->add_option("--svg", o->svg,
                  "write each series over the run, with the warm-up and the cut, to this SVG");
  cmd->add_option("--jobs", o->run.jobs, "threads (default: all cores; the numbers are the same)");
  cmd->callback([o, &context] {
    const scenarios::Scenario s = load(o->run);
    if (o->svg) reports::OutputFile::check(*o->svg, {o->run.file});  // before the study
    const scenarios::WarmupStudy w = scenarios::WarmupStudy::run(s, o->intervals, o->run.jobs);
    if (o->svg) reports::OutputFile::write(*o->svg, reports::WarmupSvg::render(w), {o->run.file});
    print_result(
        o->run.json, [&] { return w.json(); }, [&] { return w.text(); });
    context.status = 0;
  });
}

void add_animate(CLI::App& app, Context& context) {
  struct Options {
    RunOptions run;
    std::string out;
    std::uint64_t replication = 0;
    std::optional<std::string> from, to;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "animate", "Replay one replication of a scenario in a self-contained HTML page");
  cmd->add_option("scenario", o->run.file, "scenario file (TOML)")->required();
  cmd->add_option("-o,--output", o->out, "the HTML file to write")->required();
  cmd->add_option("--replication", o->replication, "which replication (default 0)")
      ->check(whole_number(0, models::Limits::kReplications));
  cmd->add_option("--from", o->from, "start of the replayed window, e.g. \"5 min\" (default 0)");
  cmd->add_option("--to", o->to,
                  "end of the window (default: the horizon, at most 10 min after --from)");
  cmd->add_flag("--deterministic", o->run.deterministic,
                "every crop cell succeeds at every attempt and nothing breaks down");
  cmd->callback([o, &context] {
    const scenarios::Scenario s = load(o->run);
    reports::Animation::Options a;
    a.replication = o->replication;
    if (o->from) a.from = time_option("--from", *o->from, false);
    if (o->to) a.to = time_option("--to", *o->to, false);
    reports::Animation::write(s, a, o->out, {o->run.file});
    fmt::print("{}: replay of '{}' written\n", o->out, s.name);
    context.status = 0;
  });
}

void add_analyze(CLI::App& app, Context& context) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd = scenario_command(
      app, "analyze", "Exact throughput of a line of exponential stations (Markov chain)", o);
  cmd->add_flag("--json", o->json, "print the analysis as one JSON object");
  cmd->callback([o, &context] {
    const scenarios::Scenario s = load(*o);
    const models::MarkovLine m = models::MarkovLine::of_line(s.line);
    print_result(
        o->json, [&] { return m.json(s.name); }, [&] { return m.text(s.name); });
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
      "schedule",
      "Cycle time, bottleneck and periodic schedule of each crop cell, or of a whole "
      "deterministic line (event graph)");
  cmd->add_option("scenario", o->file, "scenario file (TOML)")->required();
  cmd->add_flag("--json", o->json, "print the schedules as one JSON object");
  cmd->add_option("--gantt", o->gantt, "write the periodic Gantt chart to this SVG");
  cmd->callback([o, &context] {
    const scenarios::Scenario s = scenarios::ScenarioLoader::load_file(o->file);
    const scheduling::LineSchedule schedule = scheduling::LineSchedule::of(s.line);
    if (o->gantt) {
      reports::OutputFile::write(*o->gantt, reports::GanttSvg::render(schedule.cells()), {o->file});
    }
    print_result(
        o->json, [&] { return schedule.json(s.name); }, [&] { return schedule.text(s.name); });
    context.status = 0;
  });
}

void add_describe(CLI::App& app, Context& context) {
  struct Options {
    std::string file;
    std::optional<std::string> out;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "describe",
      "The scenario with each paper's machine (kale_harvester, broccoli_picker, "
      "seedling_transplanter) written out as the workcell it is, to start a new machine from");
  cmd->add_option("scenario", o->file, "scenario file (TOML)")->required();
  cmd->add_option("-o,--output", o->out, "write it to this file instead of printing it");
  cmd->callback([o, &context] {
    const scenarios::Scenario s = scenarios::ScenarioLoader::load_file(o->file);
    const std::string text = scenarios::ScenarioDescription::expand(s);
    if (o->out) {
      reports::OutputFile::write(*o->out, text, {o->file});
    } else {
      fmt::print("{}", text);
    }
    context.status = 0;
  });
}

void add_calibrate(CLI::App& app, Context& context) {
  auto json = std::make_shared<bool>(false);
  auto file = std::make_shared<std::string>();
  CLI::App* cmd =
      app.add_subcommand("calibrate", "Print every calibrated model beside the papers' numbers");
  cmd->add_option("scenario", *file,
                  "a scenario whose [calibration] names your own trials: their fit is shown "
                  "beside the papers'");
  cmd->add_flag("--json", *json, "print the calibration as one JSON object");
  cmd->callback([json, file, &context] {
    std::shared_ptr<const models::CalibrationSet> trials;
    if (!file->empty()) {
      trials = scenarios::ScenarioLoader::load_file(*file).run.calibrations;
      if (!trials) {
        throw scenarios::ScenarioError({scenarios::Diagnostic{
            *file, 1, 1,
            "the scenario names no trials of its own: give a [calibration] table (see "
            "docs/scenario-format.md)"}});
      }
    }
    if (*json) {
      nlohmann::json out = models::CalibrationReport::json();
      if (trials)
        out = {{"paper", out}, {"trials", models::CalibrationReport::trials_json(*trials)}};
      print_json(out);
    } else {
      if (trials) fmt::print("{}\n", models::CalibrationReport::trials_text(*trials));
      fmt::print("{}", models::CalibrationReport::text());
    }
    context.status = 0;
  });
}

void add_sensitivity(CLI::App& app, Context& context) {
  struct Options {
    std::string file;
    std::string kpi = "good_per_h";
    std::optional<std::string> svg;
    bool json = false;
    unsigned jobs = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "sensitivity",
      "Each named assumption at its alternatives, one at a time, with common random numbers");
  cmd->add_option("scenario", o->file, "scenario file (TOML)")->required();
  cmd->add_option("--kpi", o->kpi, "the KPI to weigh them by (default good_per_h)");
  cmd->add_option("--svg", o->svg, "write the tornado chart to this SVG");
  cmd->add_flag("--json", o->json, "print the study as one JSON object");
  cmd->add_option("--jobs", o->jobs, "threads (default: all cores; the numbers are the same)");
  cmd->callback([o, &context] {
    const scenarios::Scenario s = scenarios::ScenarioLoader::load_file(o->file);
    if (o->svg) reports::OutputFile::check(*o->svg, {o->file});  // before the study, not after
    const experiments::Sensitivity study = experiments::Sensitivity::run(s, o->kpi, o->jobs);
    if (o->svg) reports::OutputFile::write(*o->svg, reports::TornadoSvg::render(study), {o->file});
    print_result(
        o->json, [&] { return study.json(); }, [&] { return study.text(); });
    context.status = 0;
  });
}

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

void add_optimize(CLI::App& app, Context& context) {
  struct Options {
    experiments::Optimizer::Spec spec;
    std::vector<std::string> vary, constraints, costs;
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
         "component.harvester.grippers=1,2,4,8, 'component.harvester.finger_speed=20 deg/s,40 "
         "deg/s' (a value that is no TOML value by itself is taken as a string) or "
         "'component.workcell.frequency={from=\"10 /min\",to=\"25 /min\",step=\"5 /min\"}'")
      ->required();
  cmd->add_option("--constraint", o->constraints,
                  "KPI>=X or KPI<=X, e.g. success_rate>=0.95 (the first is the quality axis of "
                  "the trade-off curve)");
  cmd->add_option("--objective", o->spec.objective, "KPI to maximise")->capture_default_str();
  cmd->add_option("--cost", o->costs,
                  "PATH=C: each unit of a decision variable costs C of the objective's unit "
                  "(component.pots.capacity=0.5: a pot of buffer costs half a good item an "
                  "hour); the optimiser then maximises the objective less the costs");
  cmd->add_option("--screening", o->spec.screening_replications, "replications of every candidate")
      ->capture_default_str()
      ->check(whole_number(2, models::Limits::kReplications));
  cmd->add_option("--replications", o->spec.final_replications,
                  "replications of the candidates confirmed")
      ->capture_default_str()
      ->check(whole_number(2, models::Limits::kReplications));
  cmd->add_option("--keep", o->spec.keep, "how many candidates to confirm")
      ->capture_default_str()
      ->check(whole_number(1, 1000));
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
    for (const std::string& c : o->costs) {
      o->spec.costs.push_back(experiments::Optimizer::parse_cost(c));
    }
    const experiments::Optimizer::Result r = experiments::Optimizer::run(o->spec);
    print_result(
        o->json, [&] { return experiments::Optimizer::json(r); },
        [&] { return experiments::Optimizer::text(r); });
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
    if (reports::OutputFile::same_file(o->db, o->sweep)) {
      throw InputError(fmt::format("{} is the sweep: refusing to write the store over it", o->db));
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
    for (const auto& u : stats.unreached) {
      const experiments::SweepPoint& p = sweep.points[u.point];
      std::string values;
      for (const auto& [path, v] : p.values) values += fmt::format(" {}={}", path, v);
      fmt::print(
          "{}:{}: stopped at max_replications {} with {} half-width {:.4g}, above the target "
          "{:.4g}\n",
          p.study_name, values, u.runs, sweep.stop->kpi, u.half_width, sweep.stop->half_width);
    }
    context.status = 0;
  });
}

void add_merge(CLI::App& app, Context& context) {
  struct Options {
    std::string out;
    std::vector<std::string> in;
    bool keep_existing = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("merge", "Merge results stores (shards) into one, value for value");
  cmd->add_option("out", o->out, "store to merge into (created if missing)")->required();
  cmd->add_option("in", o->in, "stores to merge from")->required();
  cmd->add_flag("--keep-existing", o->keep_existing,
                "where both stores hold a run with different values, keep the one already in OUT "
                "(otherwise that is an error)");
  cmd->callback([o, &context] {
    for (const std::string& in : o->in) {
      if (reports::OutputFile::same_file(in, o->out)) {
        throw InputError(fmt::format("{} is the store being merged into", in));
      }
    }
    // Every input is checked before the output is made or changed.
    for (const std::string& in : o->in) reports::ResultStore::check_mergeable(in);
    reports::ResultStore store(o->out);
    for (const std::string& in : o->in) store.merge_from(in, o->keep_existing);
    fmt::print("merged {} stores into {}\n", o->in.size(), o->out);
    context.status = 0;
  });
}

void add_export(CLI::App& app, Context& context) {
  struct Options {
    std::string db, format = "csv", table = "points";
    std::optional<std::string> out;
    std::optional<std::int64_t> batch;
    bool wide = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("export", "Write a results store's table as CSV or JSON");
  cmd->add_option("db", o->db, "results store")->required();
  cmd->add_option("--format", o->format, "csv or json")
      ->check(CLI::IsMember({"csv", "json"}))
      ->capture_default_str();
  cmd->add_option("--table", o->table,
                  "points (means and intervals), runs (every KPI of every run) or states (each "
                  "machine's mean share of each state, by point)")
      ->check(CLI::IsMember({"points", "runs", "states"}))
      ->capture_default_str();
  cmd->add_flag("--wide", o->wide,
                "one row per point: swept values as columns, then each KPI's mean, low, high");
  cmd->add_option("-o,--output", o->out,
                  "file to write (default: standard output); replaced only once it is whole");
  cmd->add_option("--batch", o->batch, "only the points this batch ran (default: every point)")
      ->check(whole_number(1, INT64_MAX));
  cmd->callback([o, &context] {
    if (o->wide && o->table != "points") {
      throw InputError(fmt::format(
          "--wide is one row per point: it does not combine with --table {}", o->table));
    }
    const auto table = o->wide                ? reports::Export::Table::wide
                       : o->table == "runs"   ? reports::Export::Table::runs
                       : o->table == "states" ? reports::Export::Table::states
                                              : reports::Export::Table::points;
    const auto format =
        o->format == "json" ? reports::Export::Format::json : reports::Export::Format::csv;
    if (o->out) {
      reports::OutputFile::stream(*o->out, {o->db}, [&](const reports::OutputFile::Writer& put) {
        reports::Export::write(o->db, table, format, put, o->batch);
      });
    } else {
      reports::Export::write(
          o->db, table, format, [](std::string_view text) { fmt::print("{}", text); }, o->batch);
    }
    context.status = 0;
  });
}

void add_report(CLI::App& app, Context& context) {
  struct Options {
    std::string db, out;
    std::optional<std::int64_t> batch;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("report", "Write a batch's self-contained HTML report");
  cmd->add_option("db", o->db, "results store")->required();
  cmd->add_option("-o,--output", o->out, "HTML file to write")->required();
  cmd->add_option("--batch", o->batch, "batch id (default: the latest)")
      ->check(whole_number(1, INT64_MAX));
  cmd->callback([o, &context] {
    if (reports::OutputFile::same_file(o->out, o->db)) {
      throw InputError(
          fmt::format("{} is the results store: refusing to write the report over it", o->out));
    }
    const std::string html = reports::Report::html(o->db, o->batch);
    reports::OutputFile::write(o->out, html, {o->db});
    fmt::print("report: {} ({} KiB)\n", o->out, html.size() / 1024);
    context.status = 0;
  });
}

}  // namespace

int run(int argc, char** argv, const ClusterFactory& cluster) {
  CLI::App app{
      "cropline: discrete-event simulation and cycle scheduling of vegetable-handling "
      "lines"};
  app.require_subcommand(1);
  app.set_version_flag("--version",
                       fmt::format("cropline {}", reports::ResultStore::software_version()));
  Context context{argc, argv, cluster};
  add_validate(app, context);
  add_run(app, context);
  add_compare(app, context);
  add_select(app, context);
  add_warmup(app, context);
  add_analyze(app, context);
  add_schedule(app, context);
  add_animate(app, context);
  add_describe(app, context);
  add_optimize(app, context);
  add_batch(app, context);
  add_merge(app, context);
  add_export(app, context);
  add_report(app, context);
  add_calibrate(app, context);
  add_sensitivity(app, context);
  // The one place where what escapes a command becomes an exit status.
  int status = kInternal;
  try {
    app.parse(argc, argv);
    status = context.status;
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    status = code == 0 ? 0 : kBadInput;
  } catch (const scenarios::ScenarioError& e) {
    // Its diagnostics name the file, line and column themselves.
    Console::error(fmt::format("{}\n", e.what()));
    return kBadInput;
  } catch (const InputError& e) {
    Console::error(fmt::format("cropline: {}\n", e.what()));
    return kBadInput;
  } catch (const IoError& e) {
    Console::error(fmt::format("cropline: {}\n", e.what()));
    return kInternal;
  } catch (const std::system_error& e) {
    // fmt::print failing to write stdout (a full disk, a closed pipe) mid-output.
    if (std::ferror(stdout)) {
      Console::error(
          fmt::format("cropline: cannot write to standard output: {}\n", e.code().message()));
      return kInternal;
    }
    Console::error(fmt::format("cropline: internal error: {}\n", e.what()));
    return kInternal;
  } catch (const std::exception& e) {
    Console::error(fmt::format("cropline: internal error: {}\n", e.what()));
    return kInternal;
  }
  // What went to stdout must have arrived (a full disk, a closed pipe): else the command
  // failed, whatever it computed.
  std::cout.flush();
  if (std::fflush(stdout) != 0 || std::ferror(stdout) || !std::cout) {
    Console::error("cropline: cannot write to standard output\n");
    return kInternal;
  }
  return status;
}

}  // namespace cropline::cli
