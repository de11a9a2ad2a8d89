#include "scenarios/WarmupStudy.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "engine/InputError.hpp"
#include "scenarios/ReplicationPool.hpp"
#include "scenarios/ScenarioRunner.hpp"

namespace cropline::scenarios {
namespace {

// A time as a reader would write it: a whole number of seconds in its largest whole unit
// ("200 s", "5 min"), any other to three significant digits in s, min or h.
std::string duration(double s) {
  const engine::Time t = engine::Time::seconds(s);
  if (t.ticks() % engine::Time::kTicksPerSecond == 0) return RunSpec::duration(t);
  if (s < 120) return fmt::format("{:.3g} s", s);
  if (s < 7200) return fmt::format("{:.3g} min", s / 60);
  return fmt::format("{:.3g} h", s / 3600);
}

// A difference below the rounding of the mean it belongs to is none.
double shown(double difference, double mean) {
  return std::abs(difference) <= 1e-9 * std::abs(mean) ? 0 : difference;
}

// values[series][run][interval]: each run's WIP and throughput per hour.
using RunValues = std::vector<std::vector<std::vector<double>>>;

// The study of `s`'s runs from their values in `intervals` intervals.
WarmupStudy analyse(const Scenario& s, std::uint32_t intervals, const RunValues& values) {
  const std::uint64_t runs = values[0].size();
  WarmupStudy out;
  out.scenario = s.name;
  out.window = s.run.window();
  out.runs = runs;
  out.intervals = intervals;
  out.warmup_s = s.run.warmup.to_seconds();
  out.interval_s = (s.run.warmup + *s.run.horizon).to_seconds() / intervals;
  // The intervals that start at or after the warm-up's end.
  const auto first = std::min<std::size_t>(
      intervals - 1, std::size_t(std::ceil(out.warmup_s / out.interval_s - 1e-9)));
  const auto mean_from = [](const std::vector<double>& v, std::size_t from) {
    return std::accumulate(v.begin() + std::ptrdiff_t(from), v.end(), 0.0) /
           double(v.size() - from);
  };
  const char* names[] = {"wip", "throughput_per_h"};
  for (std::size_t n = 0; n < 2; ++n) {
    std::vector<double> mean(intervals, 0.0);
    for (const auto& run : values[n]) {
      for (std::uint32_t k = 0; k < intervals; ++k) mean[k] += run[k] / double(runs);
    }
    WarmupStudy::Series series;
    series.name = names[n];
    series.mser = engine::Mser::of(mean);
    series.settles_s = double(series.mser.truncated_observations()) * out.interval_s;
    series.mean_after_warmup = mean_from(mean, first);
    const std::size_t cut =
        std::min<std::size_t>(series.mser.truncated_observations(), intervals - 1);
    std::vector<double> shifts;
    for (const auto& run : values[n]) shifts.push_back(mean_from(run, cut) - mean_from(run, first));
    series.shift = engine::ConfidenceInterval::student_t(shifts);
    series.values = std::move(mean);
    out.series.push_back(std::move(series));
  }
  return out;
}

// Where run r's values go: its WIP and its completions per hour in each interval.
void place(RunValues& values, std::size_t r, const models::LineResult& result, double per_h) {
  for (std::size_t k = 0; k < result.intervals.size(); ++k) {
    values[0][r][k] = result.intervals[k].wip;
    values[1][r][k] = double(result.intervals[k].completed) * per_h;
  }
}

double per_hour(const Scenario& s, std::uint32_t intervals) {
  return 3600.0 / ((s.run.warmup + *s.run.horizon).to_seconds() / intervals);
}

}  // namespace

std::optional<std::string> WarmupStudy::unfit(const Scenario& s, std::uint64_t runs,
                                              std::uint32_t intervals) {
  if (!s.run.horizon) {
    return fmt::format(
        "'{}' runs to {} items: a warm-up study measures the run in intervals of a known "
        "length, so give it a horizon (--horizon)",
        s.name, s.run.items.value_or(0));
  }
  if (runs < 2) {
    return fmt::format(
        "'{}' has one run: a warm-up study tells the start-up from the noise across runs, so "
        "it needs at least 2 (--replications)",
        s.name);
  }
  if (runs * intervals * 2 > kMaxValues) {
    return fmt::format(
        "{} runs of {} intervals are {} values; a warm-up study holds at most {}: fewer "
        "--replications or --intervals",
        runs, intervals, runs * intervals * 2, kMaxValues);
  }
  const engine::Time length = s.run.warmup + *s.run.horizon;
  if (length.ticks() < std::int64_t(intervals)) {
    return fmt::format(
        "'{}' runs {} in all, less than {} intervals of the clock's 1 ns: fewer --intervals or a "
        "longer --horizon",
        s.name, RunSpec::duration(length), intervals);
  }
  return std::nullopt;
}

WarmupStudy WarmupStudy::run(const Scenario& s, std::uint32_t intervals, unsigned jobs) {
  const std::uint64_t runs = s.run.runs();
  if (const auto why = unfit(s, runs, intervals)) throw InputError(*why);
  // By series, run and interval: each run's WIP and throughput per hour.
  RunValues values(2, std::vector<std::vector<double>>(runs, std::vector<double>(intervals)));
  const double per_h = per_hour(s, intervals);
  ReplicationPool(jobs).run<models::LineResult>(
      runs,
      [&](std::size_t r) {
        return ScenarioRunner::run_replication(s, r, nullptr, models::ParameterGroups::all(),
                                               intervals);
      },
      [&](std::size_t r, models::LineResult&& result) { place(values, r, result, per_h); });
  return analyse(s, intervals, values);
}

WarmupStudy WarmupStudy::of(const Scenario& s, const std::vector<models::LineResult>& results) {
  const auto intervals =
      static_cast<std::uint32_t>(results.empty() ? 0 : results[0].intervals.size());
  if (const auto why = unfit(s, results.size(), intervals)) throw InputError(*why);
  if (intervals == 0)
    throw std::invalid_argument("a warm-up study of runs not measured in intervals");
  RunValues values(
      2, std::vector<std::vector<double>>(results.size(), std::vector<double>(intervals)));
  const double per_h = per_hour(s, intervals);
  for (std::size_t r = 0; r < results.size(); ++r) {
    if (results[r].intervals.size() != intervals) {
      throw std::invalid_argument("a warm-up study of runs measured in different intervals");
    }
    place(values, r, results[r], per_h);
  }
  return analyse(s, intervals, values);
}

std::uint32_t WarmupStudy::check_intervals(const Scenario& s, std::uint64_t runs) {
  if (runs == 0) return 0;
  const auto n =
      static_cast<std::uint32_t>(std::min<std::uint64_t>(kIntervals, kCheckValues / runs));
  return n >= kFewestIntervals && !unfit(s, runs, n) ? n : 0;
}

std::string WarmupStudy::Series::verdict(double warmup_s) const {
  if (!mser.settled) return "not settled";
  if (settles_s <= warmup_s) return "enough";
  // The rounding of sums over a thousand intervals is no shift.
  const double rounding = 1e-9 * std::abs(mean_after_warmup);
  return std::abs(shift.mean) > noise() + rounding ? "short" : "enough";
}

double WarmupStudy::Series::noise() const {
  const double runs = std::isnan(shift.half_width) ? 0 : shift.half_width;
  return std::max(runs, 2 * std::sqrt(mser.statistic));
}

std::string WarmupStudy::verdict() const {
  std::string out = "enough";
  for (const Series& s : series) {
    const std::string v = s.verdict(warmup_s);
    if (v == "not settled") return v;
    if (v == "short") out = v;
  }
  return out;
}

std::optional<double> WarmupStudy::suggested_s() const {
  double latest = 0;
  for (const Series& s : series) {
    if (!s.mser.settled) return std::nullopt;
    latest = std::max(latest, s.settles_s);
  }
  return latest;
}

std::string WarmupStudy::text() const {
  std::string out = fmt::format(
      "{}: {} runs, each {}, seen from the start in {} intervals of {}\n"
      "  MSER-5 on the runs' mean of each interval (White 1997): the start to delete is the one\n"
      "  that leaves the rest's mean with the least standard error, to within five intervals "
      "({});\n"
      "  the shift is what starting there moves each run's mean by, +- the larger of its 95 %\n"
      "  interval over the runs and twice the standard error of the batches kept\n\n",
      scenario, runs, window, intervals, duration(interval_s), duration(5 * interval_s));
  out += fmt::format("  {:<18}  {:>13}  {:>17}  {:>13}  {:>22}  {}\n", "series", "settles after",
                     "after the warm-up", "after the cut", "shift", "warm-up");
  for (const Series& s : series) {
    const bool settled = s.mser.settled;
    out += fmt::format("  {:<18}  {:>13}  {:>17.6g}  {:>13}  {:>22}  {}\n", s.name,
                       settled ? duration(s.settles_s) : "-", s.mean_after_warmup,
                       settled ? fmt::format("{:.6g}", s.mser.mean) : "-",
                       settled ? fmt::format("{:+.3g} +- {:.2g}", shown(s.shift.mean, s.mser.mean),
                                             shown(s.noise(), s.mser.mean))
                               : "-",
                       s.verdict(warmup_s));
  }
  out += "\n";
  const std::string v = verdict();
  if (v == "not settled") {
    out += fmt::format(
        "  A series is still changing halfway through the run: run longer (--horizon) to tell,\n"
        "  or the line has no steady state (a queue that grows without bound).\n");
  } else if (v == "enough") {
    out += fmt::format(
        "  The warm-up of {} is enough: what is left of the start-up after it moves no mean\n"
        "  by more than the runs' noise.\n",
        duration(warmup_s));
  } else {
    out += fmt::format(
        "  The warm-up of {} is short: the series settle after {}, and what is left of the\n"
        "  start-up before then moves a mean by more than the runs' noise. Make [run] warmup\n"
        "  at least {}.\n",
        duration(warmup_s), duration(*suggested_s()), duration(*suggested_s()));
  }
  return out;
}

nlohmann::json WarmupStudy::json() const {
  nlohmann::json j = {{"scenario", scenario},   {"window", window},         {"runs", runs},
                      {"intervals", intervals}, {"interval_s", interval_s}, {"warmup_s", warmup_s}};
  const auto suggested = suggested_s();
  j["suggested_warmup_s"] = suggested ? nlohmann::json(*suggested) : nlohmann::json(nullptr);
  j["verdict"] = verdict();
  for (const Series& s : series) {
    j["series"][s.name] = {
        {"settled", s.mser.settled},
        {"settles_s", s.mser.settled ? nlohmann::json(s.settles_s) : nlohmann::json(nullptr)},
        {"truncated_intervals", s.mser.truncated_observations()},
        {"mean_after_warmup", s.mean_after_warmup},
        {"mean_after_cut", s.mser.mean},
        {"shift", s.shift.mean},
        {"shift_ci95", {s.shift.lower(), s.shift.upper()}},
        {"batch_standard_error", std::sqrt(s.mser.statistic)},
        {"noise", s.noise()},
        {"verdict", s.verdict(warmup_s)},
        {"values", s.values}};
  }
  return j;
}

std::optional<std::string> WarmupStudy::warning() const {
  const std::string v = verdict();
  if (v == "enough") return std::nullopt;
  // The series that give the verdict, each with what starting at its cut moves it by.
  std::vector<std::string> named, shifts;
  for (const Series& s : series) {
    if (s.verdict(warmup_s) != v) continue;
    named.push_back(s.name);
    shifts.push_back(fmt::format("{} by {:+.3g} against the runs' noise of +- {:.2g}", s.name,
                                 shown(s.shift.mean, s.mser.mean), shown(s.noise(), s.mser.mean)));
  }
  if (v == "not settled") {
    return fmt::format(
        "{} {} still changing halfway through the runs (MSER-5): a line with no steady state, "
        "such as a queue that grows without bound, or runs too short to tell; every mean "
        "depends on the horizon (`cropline warmup` shows the series)",
        fmt::join(named, " and "), named.size() == 1 ? "is" : "are");
  }
  return fmt::format(
      "the warm-up of {} is short: the runs settle after {} (MSER-5), and starting there moves "
      "{}; the means carry part of the start-up. Make [run] warmup at least {} (`cropline "
      "warmup` shows the series)",
      duration(warmup_s), duration(*suggested_s()), fmt::join(shifts, ", "),
      duration(*suggested_s()));
}

nlohmann::json WarmupStudy::check_json() const {
  const auto suggested = suggested_s();
  nlohmann::json j = {
      {"verdict", verdict()},
      {"intervals", intervals},
      {"warmup_s", warmup_s},
      {"suggested_warmup_s", suggested ? nlohmann::json(*suggested) : nlohmann::json(nullptr)}};
  for (const Series& s : series) {
    j["series"][s.name] = {
        {"settles_s", s.mser.settled ? nlohmann::json(s.settles_s) : nlohmann::json(nullptr)},
        // Rounded as the text shows them: sums of a thousand intervals leave a last bit.
        {"shift", shown(s.shift.mean, s.mser.mean)},
        {"noise", shown(s.noise(), s.mser.mean)},
        {"verdict", s.verdict(warmup_s)}};
  }
  return j;
}

}  // namespace cropline::scenarios
