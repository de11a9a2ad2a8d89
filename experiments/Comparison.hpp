#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/ConfidenceInterval.hpp"
#include "scenarios/Precision.hpp"
#include "scenarios/Scenario.hpp"

namespace cropline::experiments {

// Two scenarios, A and B, run with common random numbers: the same seed and the same number
// of replications, so that run r of each draws from the streams of (seed, r) and a component
// of one name in both draws the same numbers in both. For each KPI that both report: A's and
// B's means with their 95 % intervals, as `cropline run` gives them, and the paired
// difference B - A over the runs, narrower than independent runs would give it wherever the
// two lines share randomness ("a second gantry": one file with it, one without).
//
// B runs with A's seed and replications; where its file says otherwise, a note says so. Both
// must forecast alike: with or without parameter uncertainty, and with the same posterior
// draws.
//
// Several alternatives B, C, ... against one A are a family: A runs once, and each
// difference's interval is at 1 - 0.05 / k for k alternatives (Bonferroni), so that the k
// differences of one KPI hold together at 95 %. With one alternative that is 95 %.
struct Comparison {
  struct Side {
    std::string scenario, file;
  };
  struct Row {
    std::string kpi;
    engine::ConfidenceInterval a, b;
    // Paired by run, B - A; widened, like a level, by the resolution of KPIs fitted within a
    // run (docs/kpis.md), A's and B's together.
    engine::ConfidenceInterval difference;
    // Under parameter uncertainty: the 95 % uncertainty interval of the long-run difference
    // given the calibration data. Run r of A and of B sit at one posterior draw, so what both
    // lines rest on alike cancels in it (docs/uncertainty.md).
    std::optional<std::pair<double, double>> uncertainty;
    // "B higher", "B lower" (the difference's interval excludes 0), "no difference found",
    // or "one run: no interval"; `letter` names the alternative.
    std::string verdict(char letter = 'B') const;
    // In a family: the line (A, B, ...) with the highest mean of the KPI, and whether its
    // paired difference from every other line clears 0 at the family's level; 0 for a pair,
    // and where not every line reports the KPI.
    char highest = 0;
    bool clearly = false;
  };

  // A machine that both lines have, by name: its share of the time in one state.
  struct StateRow {
    std::string machine, state;
    engine::ConfidenceInterval a, b, difference;  // shares in [0, 1]; difference paired
    std::string verdict(char letter = 'B') const;
  };

  // The most alternatives one A is compared with: B to Z.
  static constexpr std::size_t kMaxAlternatives = 25;

  Side a, b;
  char letter = 'B';  // B's name in its family: B, C, ...
  // The alternatives A is compared with in this family, and the level of each difference's
  // interval, 1 - 0.05 / family.
  std::size_t family = 1;
  double level = 0.95;
  std::uint64_t seed = 0, replications = 0, runs = 0;
  std::vector<std::string> notes;
  std::vector<Row> rows;  // in A's order of KPIs
  // In A's order of machines and the order of states; a state neither line's machine is ever
  // in is left out.
  std::vector<StateRow> states;
  // KPIs that only one side reports (a sink or a crop cell the other lacks).
  std::vector<std::string> only_a, only_b;

  // Where the runs were added to a precision of one KPI's paired difference: what was asked
  // and whether it was reached.
  std::optional<scenarios::Precision::Outcome> target;

  // Throws InputError when the two cannot be paired.
  static Comparison run(const scenarios::Scenario& a, scenarios::Scenario b, unsigned jobs = 0);
  // A against each alternative, in their order, as a family; A runs once. Throws InputError
  // for none or more than kMaxAlternatives, and when one cannot be paired with A.
  // `progress`, when given, hears (runs done, runs) of all the lines together after each.
  using Progress = std::function<void(std::uint64_t, std::uint64_t)>;
  static std::vector<Comparison> run(const scenarios::Scenario& a,
                                     std::vector<scenarios::Scenario> alternatives,
                                     unsigned jobs = 0, const Progress& progress = {});
  // With more replications in rounds, as `run --half-width` adds them, until the paired
  // difference of `precision.kpi` has a half-width of at most `precision.half_width` against
  // every alternative, at the family's level: is B better by more than the noise? Each round
  // is a family of its own replications, so the result is `run`'s with the final
  // replications, to the bit. Throws InputError for a KPI that A and an alternative do not
  // both report, and under parameter uncertainty.
  static std::vector<Comparison> run(const scenarios::Scenario& a,
                                     const std::vector<scenarios::Scenario>& alternatives,
                                     const scenarios::Precision& precision, unsigned jobs = 0,
                                     const Progress& progress = {});
  static Comparison run(const scenarios::Scenario& a, const scenarios::Scenario& b,
                        const scenarios::Precision& precision, unsigned jobs = 0);
  nlohmann::json json() const;
  std::string text() const;
  // The notes and tables without the header naming A and B: what a family prints of each.
  std::string tables() const;
  // A family: one comparison's own form, or for several, what they share and each in turn.
  static nlohmann::json json(const std::vector<Comparison>& family);
  static std::string text(const std::vector<Comparison>& family);
};

}  // namespace cropline::experiments
