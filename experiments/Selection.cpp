#include "experiments/Selection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "engine/InputError.hpp"
#include "engine/KimNelson.hpp"
#include "models/line/KpiVocabulary.hpp"
#include "models/line/Limits.hpp"
#include "scenarios/ReplicationPool.hpp"
#include "scenarios/ScenarioRunner.hpp"
#include "scenarios/Suggestion.hpp"
#include "scenarios/WarmupStudy.hpp"

namespace cropline::experiments {
namespace {

using scenarios::Scenario;
using scenarios::ScenarioRunner;

constexpr double kAlpha = 0.05;

char letter_of(std::size_t i) {
  return static_cast<char>('A' + i);
}

void check(const std::vector<Scenario>& lines, const Selection::Request& q) {
  if (lines.size() < 2 || lines.size() > Selection::kMaxLines) {
    throw InputError(fmt::format("select chooses among 2 to {} lines (A to Z), got {}",
                                 Selection::kMaxLines, lines.size()));
  }
  if (!models::KpiVocabulary::find(q.kpi)) {
    const auto guess = scenarios::Suggestion::closest(q.kpi, models::KpiVocabulary::names());
    throw InputError(fmt::format("unknown KPI '{}' to select by{}", q.kpi,
                                 guess ? fmt::format("; did you mean '{}'?", *guess) : ""));
  }
  if (!(q.delta > 0) || !std::isfinite(q.delta)) {
    throw InputError(fmt::format(
        "--delta, the smallest difference in '{}' worth telling apart, must be a positive number",
        q.kpi));
  }
  const auto most = static_cast<std::uint64_t>(models::Limits::kReplications);
  if (q.max_replications < 2 || q.max_replications > most) {
    throw InputError(fmt::format("the most replications of a line must be 2 to {}, not {}", most,
                                 q.max_replications));
  }
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].run.parameter_uncertainty) {
      throw InputError(fmt::format(
          "select compares the lines' means over replications at their calibrated estimates; "
          "{} ('{}') draws its parameters from their posterior, whose uncertainty more "
          "replications do not narrow: set its [run] parameter_uncertainty = false",
          letter_of(i), lines[i].name));
    }
  }
}

// Every line on A's seed, so that run r of each draws the same random numbers; what a file
// said otherwise is noted.
std::vector<std::string> pair_runs(std::vector<Scenario>& lines) {
  std::vector<std::string> notes;
  const Scenario& a = lines.front();
  for (std::size_t i = 1; i < lines.size(); ++i) {
    Scenario& s = lines[i];
    if (s.run.seed != a.run.seed) {
      notes.push_back(fmt::format(
          "{}'s [run] gives seed {}; every line runs with A's, seed {}, so that run r of each "
          "draws the same random numbers",
          letter_of(i), s.run.seed, a.run.seed));
      s.run.seed = a.run.seed;
    }
    if (s.run.window() != a.run.window()) {
      notes.push_back(fmt::format(
          "A observes {}, {} {}: a count such as completed compares the windows as much as "
          "the lines",
          a.run.window(), letter_of(i), s.run.window()));
    }
  }
  return notes;
}

// One run's value of the KPI, and how finely the run resolves it where it is fitted (NaN where
// it is not); a first-stage run also keeps its intervals, from which the line's warm-up is
// judged.
struct Reading {
  double value = 0;
  double resolution = std::numeric_limits<double>::quiet_NaN();
  std::vector<models::LineResult::Interval> intervals;
};

// The KPI in run r of `s`, measured in `intervals` (none for 0), or an error naming the line
// and the run.
Reading reading_of(const Scenario& s, std::size_t line, std::uint64_t r, const std::string& kpi,
                   std::uint32_t intervals) {
  const std::string resolution = fmt::format("{}.{}", models::kpi::resolution, kpi);
  std::optional<double> value;
  Reading out;
  models::LineResult result =
      ScenarioRunner::run_replication(s, r, nullptr, models::ParameterGroups::all(), intervals);
  out.intervals = std::move(result.intervals);
  for (const auto& [name, v] : ScenarioRunner::kpi_values(s, result)) {
    if (name == kpi) value = v;
    if (name == resolution) out.resolution = v;
  }
  if (!value) {
    throw InputError(fmt::format(
        "{} ('{}') does not report '{}' in run {}: select needs it from every line in every "
        "run (is it among the line's KPIs, and in its [output] kpis?)",
        letter_of(line), s.name, kpi, r));
  }
  if (!std::isfinite(*value)) {
    throw InputError(fmt::format("{} ('{}') gives '{}' = {} in run {}: select needs a finite value",
                                 letter_of(line), s.name, kpi, *value, r));
  }
  out.value = *value;
  return out;
}

// A line whose warm-up leaves part of the start-up in its window biases its level, and so the
// choice, as far as the lines start unlike each other: its warning as a note. The first
// stage's intervals are let go once read.
void warmup_notes(const std::vector<Scenario>& lines, std::vector<std::vector<Reading>>& values,
                  const std::vector<std::uint32_t>& intervals, std::vector<std::string>& notes) {
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (intervals[i] == 0) continue;
    std::vector<models::LineResult> runs(values[i].size());
    for (std::size_t r = 0; r < runs.size(); ++r) {
      runs[r].intervals = std::move(values[i][r].intervals);
    }
    if (const auto w = scenarios::WarmupStudy::of(lines[i], runs).warning()) {
      notes.push_back(fmt::format("{}: {}", letter_of(i), *w));
    }
  }
}

// "A, C": the letters of the lines still in (in) or out.
std::string letters(const std::vector<Selection::Line>& lines, bool in) {
  std::string out;
  for (const Selection::Line& l : lines) {
    if (l.out == in) continue;
    out += out.empty() ? std::string(1, l.letter) : fmt::format(", {}", l.letter);
  }
  return out;
}

}  // namespace

Selection Selection::run(std::vector<Scenario> lines, const Request& request, unsigned jobs,
                         const Progress& progress) {
  check(lines, request);
  Selection out;
  out.request = request;
  const std::uint64_t n0 =
      request.first_stage != 0 ? request.first_stage : lines.front().run.replications;
  if (n0 < 2 || n0 > request.max_replications) {
    throw InputError(fmt::format(
        "the first stage must be 2 to {} runs of each line (--max-replications), not {}{}",
        request.max_replications, n0,
        request.first_stage != 0 ? "" : " (A's [run] replications; give --first-stage)"));
  }
  out.request.first_stage = n0;
  out.unit = std::string(models::KpiVocabulary::find(request.kpi)->unit);
  out.seed = lines.front().run.seed;
  out.notes = pair_runs(lines);
  const std::size_t k = lines.size();
  engine::KimNelson kn(k, n0, request.delta, kAlpha);
  out.h2 = kn.h2();
  const double sign = request.lowest ? -1 : 1;
  std::vector<std::vector<Reading>> values(k);  // values[line][r]
  // The first stage's runs judge each line's warm-up, as `run` would judge them; counted over
  // every line, so that all of them hold no more intervals than one run's check.
  std::vector<std::uint32_t> intervals(k);
  for (std::size_t i = 0; i < k; ++i) {
    intervals[i] = scenarios::WarmupStudy::check_intervals(lines[i], n0 * k);
  }
  const scenarios::ReplicationPool pool(jobs);
  std::uint64_t made = 0;
  while (!kn.done() && kn.observations() < request.max_replications) {
    const std::uint64_t r = kn.observations();
    // A round: the first stage, then an eighth of the runs so far and at least four (work for
    // a round's threads), never past the bound or the cap. It does not depend on the threads,
    // so neither does what is made.
    std::uint64_t round = n0;
    if (r >= n0) {
      const double left = std::max(1.0, std::ceil(kn.bound()) - double(r));
      round = std::max<std::uint64_t>(4, (r + 7) / 8);
      if (double(round) > left) round = static_cast<std::uint64_t>(left);
      round = std::min(round, request.max_replications - r);
    }
    const std::vector<std::size_t> in = kn.survivors();
    const std::size_t m = in.size();
    for (const std::size_t i : in) values[i].resize(r + round);
    const std::uint64_t planned = made + m * round;
    pool.run<Reading>(
        m * round,
        [&](std::size_t t) {
          const std::size_t line = in[t % m];
          return reading_of(lines[line], line, r + t / m, request.kpi,
                            r == 0 ? intervals[line] : 0);
        },
        [&](std::size_t t, Reading&& v) {
          values[in[t % m]][r + t / m] = std::move(v);
          if (progress) progress(++made, planned);
        });
    made = planned;
    if (r == 0) warmup_notes(lines, values, intervals, out.notes);
    std::vector<double> x(k);
    for (std::uint64_t j = r; j < r + round && !kn.done(); ++j) {
      for (const std::size_t i : in) x[i] = sign * values[i][j].value;
      kn.add(x);
    }
  }
  out.bound = kn.first_bound();
  out.reached = kn.done();
  out.tied = kn.tied();
  out.runs_made = made;
  out.selected = letter_of(kn.leader());
  const auto [low, high] = models::KpiVocabulary::range(request.kpi);
  for (std::size_t i = 0; i < k; ++i) {
    const engine::KimNelson::Fate& f = kn.fate(i);
    Line l;
    l.letter = letter_of(i);
    l.scenario = lines[i].name;
    l.file = lines[i].path;
    l.runs = f.observations;
    // As `cropline run` gives a level: widened where the KPI is fitted within a run.
    std::vector<double> read, resolutions;
    for (std::uint64_t r = 0; r < f.observations; ++r) {
      read.push_back(values[i][r].value);
      if (!std::isnan(values[i][r].resolution)) resolutions.push_back(values[i][r].resolution);
    }
    l.level =
        models::KpiVocabulary::resolved(engine::ConfidenceInterval::student_t(read), resolutions)
            .within(low, high);
    l.out = f.out;
    if (f.out) l.by = letter_of(f.by);
    out.runs += f.observations;
    out.lines.push_back(std::move(l));
  }
  return out;
}

std::vector<Scenario> Selection::points_of(const Sweep& sweep,
                                           const std::optional<std::string>& study) {
  std::vector<std::string> studies;
  for (const SweepPoint& p : sweep.points) {
    if (studies.empty() || studies.back() != p.study_name) studies.push_back(p.study_name);
  }
  std::string name;
  if (study) {
    if (std::find(studies.begin(), studies.end(), *study) == studies.end()) {
      const auto guess = scenarios::Suggestion::closest(*study, studies);
      throw InputError(fmt::format(
          "sweep '{}' has no study '{}'{}; its studies: {}", sweep.name, *study,
          guess ? fmt::format(" (did you mean '{}'?)", *guess) : "", fmt::join(studies, ", ")));
    }
    name = *study;
  } else if (studies.size() == 1) {
    name = studies.front();
  } else {
    throw InputError(
        fmt::format("sweep '{}' has {} studies ({}): name the one to select from "
                    "with --study",
                    sweep.name, studies.size(), fmt::join(studies, ", ")));
  }
  std::vector<const SweepPoint*> in;
  for (const SweepPoint& p : sweep.points) {
    if (p.study_name == name) in.push_back(&p);
  }
  if (in.size() > kMaxLines) {
    throw InputError(
        fmt::format("study '{}' of sweep '{}' has {} points; select chooses among "
                    "at most {} (A to Z)",
                    name, sweep.name, in.size(), kMaxLines));
  }
  // A point is named by what varies within the study; what all share says nothing.
  std::vector<std::string> varying;
  for (const auto& [path, value] : in.front()->values) {
    if (std::any_of(in.begin(), in.end(),
                    [&](const SweepPoint* p) { return p->values.at(path) != value; })) {
      varying.push_back(path);
    }
  }
  std::vector<Scenario> out;
  for (const SweepPoint* p : in) {
    Scenario s = p->scenario;
    std::vector<std::string> parts;
    for (const std::string& path : varying) {
      const std::string shown =
          path.starts_with("component.") ? path.substr(std::string("component.").size()) : path;
      parts.push_back(fmt::format("{}={}", shown, p->values.at(path)));
    }
    if (!parts.empty()) s.name = fmt::format("{} ({})", s.name, fmt::join(parts, ", "));
    s.path = sweep.path;
    out.push_back(std::move(s));
  }
  return out;
}

nlohmann::json Selection::json() const {
  nlohmann::json ls = nlohmann::json::array();
  for (const Line& l : lines) {
    const bool defined = std::isfinite(l.level.half_width);
    ls.push_back({{"letter", std::string(1, l.letter)},
                  {"scenario", l.scenario},
                  {"file", l.file},
                  {"runs", l.runs},
                  {"mean", l.level.mean},
                  {"half_width", defined ? nlohmann::json(l.level.half_width) : nlohmann::json()},
                  {"ci95", defined ? nlohmann::json::array({l.level.lower(), l.level.upper()})
                                   : nlohmann::json()},
                  {"out", l.out},
                  {"out_by", l.out ? nlohmann::json(std::string(1, l.by)) : nlohmann::json()}});
  }
  return {{"kpi", request.kpi},
          {"goal", request.lowest ? "lowest" : "highest"},
          {"delta", request.delta},
          {"unit", unit},
          {"confidence", confidence},
          {"procedure", "KN (Kim and Nelson 2001)"},
          {"seed", seed},
          {"first_stage", request.first_stage},
          {"max_replications", request.max_replications},
          {"h2", h2},
          {"bound", bound},
          {"lines", ls},
          {"selected", std::string(1, selected)},
          {"reached", reached},
          {"tied", tied},
          {"runs", runs},
          {"runs_made", runs_made},
          {"notes", notes}};
}

std::string Selection::text() const {
  const char* goal = request.lowest ? "lowest" : "highest";
  std::string out = fmt::format(
      "select the line with the {} {} (Kim and Nelson's procedure KN, common random numbers)\n",
      goal, request.kpi);
  for (const Line& l : lines) out += fmt::format("  {}  '{}'  {}\n", l.letter, l.scenario, l.file);
  // The first stage's bound: once every line has that many runs, every allowance is 0.
  std::string ends = "it ends with the first stage";
  if (std::ceil(bound) > double(request.first_stage)) {
    ends = fmt::format("at most {:.0f} runs of each{}", std::ceil(bound),
                       std::ceil(bound) > double(request.max_replications)
                           ? fmt::format(", past --max-replications {}", request.max_replications)
                           : "");
  }
  out += fmt::format(
      "seed {}; a first stage of {} runs of each line; indifference zone {:.6g} {}, so h^2 = "
      "{:.4g}: {}\n",
      seed, request.first_stage, request.delta, unit, h2, ends);
  for (const std::string& n : notes) out += fmt::format("note: {}\n", n);
  std::vector<std::string> cells;
  std::size_t width = request.kpi.size();
  for (const Line& l : lines) {
    cells.push_back(l.level.text());
    width = std::max(width, cells.back().size());
  }
  const Line& best = lines[std::size_t(selected - 'A')];
  // Lines whose mean is within the zone of the selected one's: the guarantee does not say
  // which of them is better.
  std::string near;
  out += fmt::format("\n  line  {:>6}  {:<{}}  outcome\n", "runs", request.kpi, width);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const Line& l = lines[i];
    std::string outcome;
    if (l.out) {
      outcome = fmt::format("out after {} runs, behind {}", l.runs, l.by);
    } else if (l.letter == selected) {
      outcome = reached          ? "selected"
                : request.lowest ? "lowest mean, not separated"
                                 : "highest mean, not separated";
    } else {
      outcome = reached ? "tied" : "not separated";
    }
    const bool same = !l.out && reached && l.letter != selected;  // tied
    if (l.letter != selected && !same && std::abs(l.level.mean - best.level.mean) < request.delta) {
      outcome += fmt::format("; within the zone of {}", selected);
      near += near.empty() ? std::string(1, l.letter) : fmt::format(", {}", l.letter);
    }
    out += fmt::format("  {:<4}  {:>6}  {:<{}}  {}\n", l.letter, l.runs, cells[i], width, outcome);
  }
  out += fmt::format(
      "  ({}: each line's mean over the runs read of it, with its 95 % interval on its own)\n\n",
      request.kpi);
  if (!reached) {
    return out + fmt::format(
                     "not separated within {} runs of each line: {} are still in, and {} "
                     "('{}') has the {} mean, without the guarantee; a larger --delta or "
                     "--max-replications separates them\n",
                     request.max_replications, letters(lines, true), selected, best.scenario, goal);
  }
  if (tied) {
    return out +
           fmt::format("{} give the same mean of {}: {} ('{}'), the first named, is selected\n",
                       letters(lines, true), request.kpi, selected, best.scenario);
  }
  out += fmt::format(
      "selected: {} ('{}'), after {} runs in all.\nIf one line is better than every other by "
      "{:.6g} {} or more, this is it with probability at least 95 %.\n",
      selected, best.scenario, runs, request.delta, unit);
  if (!near.empty()) {
    out += fmt::format(
        "{} {} within {:.6g} {} of it, where the guarantee does not tell lines apart: any of "
        "them may be the best.\n",
        near, near.size() == 1 ? "is" : "are", request.delta, unit);
  }
  return out;
}

}  // namespace cropline::experiments
