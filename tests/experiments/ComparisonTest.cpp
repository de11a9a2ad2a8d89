#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiments/Comparison.hpp"
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "engine/ConfidenceInterval.hpp"
#include "engine/InputError.hpp"
#include "scenarios/ScenarioLoader.hpp"
#include "scenarios/ScenarioRunner.hpp"
#include "scenarios/WarmupStudy.hpp"
#include "tests/scenarios/LongLine.hpp"

namespace cropline::experiments {
namespace {

scenarios::Scenario reference(const char* name, std::uint64_t replications) {
  scenarios::Scenario s =
      scenarios::ScenarioLoader::load_file(fmt::format("{}/{}", CROPLINE_SCENARIOS_DIR, name));
  s.run.replications = replications;
  return s;
}

const Comparison::Row& row(const Comparison& c, const std::string& kpi) {
  for (const auto& r : c.rows) {
    if (r.kpi == kpi) return r;
  }
  throw std::out_of_range(kpi);
}

// A scenario against itself: run r of each is the same run, so every paired difference is
// exactly zero, while each level is what `cropline run` reports. (Its interval keeps the
// widening of a fitted KPI: the two sides' fits are not the same in general.)
TEST(Comparison, AScenarioAgainstItselfDiffersByNothing) {
  const scenarios::Scenario s = reference("seedling_transplanter.toml", 4);
  const Comparison c = Comparison::run(s, s, 2);
  const scenarios::RunSummary alone = scenarios::ScenarioRunner::run(s, nullptr, 1);
  ASSERT_FALSE(c.rows.empty());
  EXPECT_TRUE(c.notes.empty());
  EXPECT_TRUE(c.only_a.empty() && c.only_b.empty());
  EXPECT_EQ(c.runs, 4u);
  for (const auto& r : c.rows) {
    EXPECT_EQ(r.difference.mean, 0.0) << r.kpi;
    // Widened only by how finely each side's run resolves a fitted KPI: twice the mean
    // resolution, A's and B's.
    const bool fitted = std::any_of(alone.kpis.begin(), alone.kpis.end(),
                                    [&](const auto& k) { return k.name == "resolution." + r.kpi; });
    const double widened = fitted ? 4 * alone.kpi("resolution." + r.kpi).mean : 0.0;
    EXPECT_NEAR(r.difference.half_width, widened, 1e-12 * std::abs(r.a.mean)) << r.kpi;
    EXPECT_EQ(r.verdict(), "no difference found") << r.kpi;
    EXPECT_EQ(r.a.mean, alone.kpi(r.kpi).mean) << r.kpi;
    EXPECT_EQ(r.a.half_width, alone.kpi(r.kpi).half_width) << r.kpi;
    EXPECT_EQ(r.b.half_width, r.a.half_width) << r.kpi;
    EXPECT_FALSE(r.kpi.starts_with("resolution.")) << r.kpi;
  }
  ASSERT_FALSE(c.states.empty());
  for (const auto& r : c.states) {
    EXPECT_EQ(r.difference.mean, 0.0) << r.machine << " " << r.state;
    EXPECT_EQ(r.difference.half_width, 0.0) << r.machine << " " << r.state;
  }
  // The machines' shares are run's, state by state; a state no machine is ever in is left out.
  std::size_t shown = 0;
  for (const auto& m : alone.machines) {
    for (const auto& st : m.states) {
      const auto it = std::find_if(c.states.begin(), c.states.end(), [&](const auto& r) {
        return r.machine == m.name && r.state == st.name;
      });
      if (it == c.states.end()) {
        EXPECT_EQ(st.ci.mean, 0.0) << m.name << " " << st.name;
        continue;
      }
      ++shown;
      EXPECT_EQ(it->a.mean, st.ci.mean) << m.name << " " << st.name;
      EXPECT_EQ(it->a.half_width, st.ci.half_width) << m.name << " " << st.name;
    }
  }
  EXPECT_EQ(shown, c.states.size());
}

// B's file with another seed and more replications: B runs with A's, says so, and is then the
// same runs as A.
TEST(Comparison, BRunsWithAsSeedAndReplications) {
  const scenarios::Scenario a = reference("kale_pipeline.toml", 3);
  scenarios::Scenario b = a;
  b.run.seed = 7;
  b.run.replications = 5;
  const Comparison c = Comparison::run(a, b, 1);
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_EQ(c.notes[0],
            "B's [run] gives seed 7 and 5 replications; both run with A's, seed 2024 and 3 "
            "replications, so that run r of each draws the same random numbers");
  EXPECT_EQ(c.seed, 2024u);
  EXPECT_EQ(c.replications, 3u);
  EXPECT_EQ(row(c, "good_per_h").difference.mean, 0.0);
  const std::string text = c.text();
  EXPECT_NE(text.find("3 runs each, seed 2024, paired by run (common random numbers)"),
            std::string::npos)
      << text;
}

// Rates compare across windows of different length; counts do not, and a note says so.
TEST(Comparison, DifferentWindowsAreNamed) {
  const scenarios::Scenario a = reference("kale_pipeline.toml", 2);
  scenarios::Scenario b = a;
  b.run.horizon = engine::Time::seconds(3600);
  const Comparison c = Comparison::run(a, b, 1);
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_EQ(c.notes[0],
            "A observes 2 h after a warm-up of 2 min, B 1 h after a warm-up of 2 min: "
            "counts such as completed compare the windows as much as the lines");
  EXPECT_EQ(row(c, "completed").verdict(), "B lower");
}

// A line whose warm-up leaves part of its start-up in the window carries it into every
// difference; each comparison it is in says so, as `cropline run` of it would. M/M/1 at rho
// 0.9 from empty, 100 runs of 5000 s, against the same after a warm-up of 5000 s.
TEST(Comparison, AShortWarmupIsNotedForTheLineItBiases) {
  scenarios::Scenario a = reference("examples/mm1.toml", 100);
  a.run.warmup = engine::Time::zero();
  a.run.horizon = engine::Time::seconds(5000);
  scenarios::Scenario b = a;
  b.run.warmup = engine::Time::seconds(5000);
  const std::vector<Comparison> family = Comparison::run(a, {b, b}, 2);
  const auto warning = scenarios::WarmupStudy::run(a, 1000, 1).warning();
  ASSERT_TRUE(warning);
  for (const Comparison& c : family) {
    ASSERT_EQ(c.notes.size(), 2u);  // the windows' note, then A's warm-up
    EXPECT_EQ(c.notes[1], "A: " + *warning);
  }
  EXPECT_FALSE(scenarios::WarmupStudy::run(b, 1000, 1).warning());
  // The other way round, the line that warns is each alternative: its own comparison says so.
  const std::vector<Comparison> reversed = Comparison::run(b, {a, b}, 2);
  ASSERT_EQ(reversed[0].notes.size(), 2u);
  EXPECT_EQ(reversed[0].notes[1], "B: " + *warning);
  EXPECT_TRUE(reversed[1].notes.empty());
}

// Two grabbing mechanisms against one: the paired difference is B's mean less A's, and far
// more kale an hour.
TEST(Comparison, TwoGrippersGiveMoreKaleThanOne) {
  const Comparison c =
      Comparison::run(reference("kale_pipeline.toml", 4), reference("kale_pipeline_k2.toml", 4), 2);
  const auto& good = row(c, "good_per_h");
  EXPECT_NEAR(good.difference.mean, good.b.mean - good.a.mean, 1e-9 * good.b.mean);
  EXPECT_EQ(good.verdict(), "B higher");
  EXPECT_GT(good.difference.lower(), 0.8 * good.a.mean);  // nearly twice as many
  EXPECT_EQ(row(c, "cycle_time_s").verdict(), "B lower");
  // The second mechanism makes the arm wait for the belt now and then: blocked, never before.
  const auto blocked = std::find_if(c.states.begin(), c.states.end(), [](const auto& r) {
    return r.machine == "harvester" && r.state == "blocked";
  });
  ASSERT_NE(blocked, c.states.end());
  EXPECT_EQ(blocked->a.mean, 0.0);
  EXPECT_EQ(blocked->verdict(), "B higher");
  const nlohmann::json j = c.json();
  EXPECT_EQ(j["machines"]["harvester"]["blocked"]["verdict"], "B higher");
  EXPECT_EQ(j["kpis"]["good_per_h"]["verdict"], "B higher");
  EXPECT_EQ(j["b"]["scenario"], "kale pipeline, K = 2");
  EXPECT_DOUBLE_EQ(j["kpis"]["good_per_h"]["difference"]["mean"].get<double>(),
                   good.difference.mean);
}

// Lines of different crops share the line KPIs; the crop's own are listed for one side only.
TEST(Comparison, KpisOfOneSideAloneAreListed) {
  const Comparison c =
      Comparison::run(reference("kale_pipeline.toml", 2), reference("broccoli_row.toml", 2), 2);
  EXPECT_NO_THROW((void)row(c, "good_per_h"));
  EXPECT_NE(std::find(c.only_a.begin(), c.only_a.end(), "failures.stalk_stuck"), c.only_a.end());
  EXPECT_NE(std::find(c.only_b.begin(), c.only_b.end(), "failures.not_picked"), c.only_b.end());
  EXPECT_NE(c.text().find("\n  only B reports: failures."), std::string::npos) << c.text();
}

// Under parameter uncertainty run r of each line sits at one posterior draw, so the success
// rates they share cancel in the difference. A slower arm changes only the cycle, 11.37 s to
// 12.90 s (Table 4), so in every run B picks about 1 - 11.37 / 12.90 = 0.119 fewer heads an
// hour per head A picks: the difference spreads over the draws about a tenth as much as the
// levels do, and its interval given the calibration data is below zero.
TEST(Comparison, ParametersTheTwoLinesShareCancelInTheDifference) {
  scenarios::Scenario a = reference("broccoli_row.toml", 2);
  a.run.parameter_uncertainty = true;
  a.run.outer_draws = 5;
  scenarios::Scenario b = a;
  b.text.replace(b.text.find("arm_speed = \"3.4 m/s\""), 21, "arm_speed = \"2.8 m/s\"");
  b = scenarios::ScenarioLoader::load_string(b.text, "slower.toml");
  b.run.parameter_uncertainty = true;
  b.run.outer_draws = 5;
  b.run.replications = 2;
  const Comparison c = Comparison::run(a, b, 2);
  EXPECT_EQ(c.runs, 10u);
  const auto& good = row(c, "good_per_h");
  ASSERT_TRUE(good.uncertainty);
  EXPECT_LT(good.uncertainty->second, 0.0);
  EXPECT_EQ(good.verdict(), "B lower");
  EXPECT_LT(good.difference.half_width, 0.5 * good.a.half_width);
  // Within 0.02: the two lines' success outcomes differ by a few tenths of a per cent (their
  // success rates' paired difference), the rest is the cycle.
  EXPECT_NEAR(good.difference.mean / good.a.mean, -(1 - 11.37 / 12.90), 0.02);
  // One head on the arm at all times in both: a time-weighted mean of 1 that differs only in
  // its last bits is no difference.
  EXPECT_EQ(row(c, "wip").verdict(), "no difference found");
  EXPECT_NE(c.text().find("given the data"), std::string::npos);
  EXPECT_EQ(c.json()["kpis"]["good_per_h"]["difference"]["uncertainty95"][1].get<double>(),
            good.uncertainty->second);
}

TEST(Comparison, OnlyOneDesignIsPaired) {
  const scenarios::Scenario a = reference("broccoli_row.toml", 2);
  scenarios::Scenario b = a;
  b.run.parameter_uncertainty = true;
  try {
    (void)Comparison::run(a, b, 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "compare pairs runs of one design: A ('broccoli row') keeps its calibrated "
                 "parameters at their estimates, B ('broccoli row') draws its calibrated "
                 "parameters from their posterior (40 draws); give both the same [run] "
                 "parameter_uncertainty and outer_draws");
  }
}

// Run to a precision of a paired difference: the rounds stop once its half-width is within
// the target, and the comparison is a plain one of the final replications, to the bit.
TEST(Comparison, RunToAPrecisionIsAPlainComparisonOfItsFinalReplications) {
  const scenarios::Scenario a = reference("kale_pipeline.toml", 3);
  const scenarios::Scenario b = reference("kale_pipeline_k2.toml", 3);
  const double first = row(Comparison::run(a, b, 1), "good_per_h").difference.half_width;
  const Comparison c = Comparison::run(a, b, {"good_per_h", first / 2, 1000}, 2);
  ASSERT_TRUE(c.target);
  EXPECT_TRUE(c.target->reached);
  EXPECT_GT(c.replications, 3u);
  EXPECT_LE(row(c, "good_per_h").difference.half_width, first / 2);
  EXPECT_TRUE(c.notes.empty());  // B's replications are the rounds', as A's
  scenarios::Scenario fa = a, fb = b;
  fa.run.replications = fb.run.replications = c.replications;
  const Comparison plain = Comparison::run(fa, fb, 2);
  ASSERT_EQ(c.rows.size(), plain.rows.size());
  for (std::size_t k = 0; k < c.rows.size(); ++k) {
    EXPECT_EQ(c.rows[k].difference.mean, plain.rows[k].difference.mean) << c.rows[k].kpi;
    EXPECT_EQ(c.rows[k].difference.half_width, plain.rows[k].difference.half_width)
        << c.rows[k].kpi;
  }
  EXPECT_NE(c.text().find(fmt::format(
                "\n  run to the difference in good_per_h +- {:g}: reached with {} replications\n",
                first / 2, c.replications)),
            std::string::npos);
  EXPECT_EQ(c.json()["target"]["reached"], true);
}

TEST(Comparison, APrecisionIsRefusedWhereItCannotBeRunTo) {
  const auto message = [](const scenarios::Scenario& a, const scenarios::Scenario& b,
                          const char* kpi) {
    try {
      (void)Comparison::run(a, b, {kpi, 1, 4}, 1);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  scenarios::Scenario kale = reference("kale_pipeline.toml", 2);
  kale.run.horizon = engine::Time::seconds(600);
  scenarios::Scenario mm1 = scenarios::ScenarioLoader::load_file(
      fmt::format("{}/examples/mm1.toml", CROPLINE_SCENARIOS_DIR));
  mm1.run.horizon = engine::Time::seconds(600);
  EXPECT_EQ(message(kale, mm1, "good_per_h"),
            "'good_per_h' is not a KPI that both 'kale pipeline, K = 1' and 'M/M/1, rho 0.9' "
            "report");
  EXPECT_EQ(message(kale, kale, "good_per_hr"),
            "unknown KPI 'good_per_hr' to run the difference to a precision; did you mean "
            "'good_per_h'?");
  scenarios::Scenario uncertain = kale;
  uncertain.run.parameter_uncertainty = true;
  uncertain.run.outer_draws = 2;
  EXPECT_EQ(message(uncertain, uncertain, "good_per_h"),
            "under parameter uncertainty the difference's Monte Carlo interval is over the "
            "posterior draws' means, which more replications at each draw do not bring "
            "together; raise [run] outer_draws instead");
}

// Two alternatives to one A: A runs once, each difference is the pair's to the bit, and its
// interval is at 1 - 0.05 / 2 = 97.5 %, so that a KPI's two differences hold together at 95 %:
// wider than the pair's by (t(0.9875, n - 1) - t(0.975, n - 1)) s / sqrt(n). The levels stay
// at 95 %, as `run` gives them.
TEST(Comparison, AFamilyComparesEachAlternativeWithAAtABonferroniLevel) {
  const scenarios::Scenario a = reference("kale_pipeline.toml", 3);
  const scenarios::Scenario b = reference("kale_pipeline_k2.toml", 3);
  scenarios::Scenario c = reference("kale_pipeline_k4.toml", 3);
  c.run.seed = 7;
  const std::vector<Comparison> family =
      Comparison::run(a, std::vector<scenarios::Scenario>{b, c}, 2);
  ASSERT_EQ(family.size(), 2u);
  const double widen = engine::ConfidenceInterval::t_quantile(0.975, 2) -
                       engine::ConfidenceInterval::t_quantile(0.95, 2);
  for (std::size_t j = 0; j < 2; ++j) {
    const Comparison& f = family[j];
    EXPECT_EQ(f.letter, "BC"[j]);
    EXPECT_EQ(f.family, 2u);
    EXPECT_EQ(f.level, 0.975);
    const Comparison pair = Comparison::run(a, j == 0 ? b : c, 2);
    ASSERT_EQ(f.rows.size(), pair.rows.size());
    for (std::size_t k = 0; k < f.rows.size(); ++k) {
      const auto &x = f.rows[k], &y = pair.rows[k];
      EXPECT_EQ(x.kpi, y.kpi);
      EXPECT_EQ(x.a.half_width, y.a.half_width) << x.kpi;
      EXPECT_EQ(x.b.half_width, y.b.half_width) << x.kpi;
      EXPECT_EQ(x.difference.mean, y.difference.mean) << x.kpi;
      EXPECT_EQ(x.difference.level, 0.975) << x.kpi;
      const double wider = widen * x.difference.stddev / std::sqrt(3.0);
      EXPECT_NEAR(x.difference.half_width - y.difference.half_width, wider,
                  1e-9 * std::max(1.0, std::abs(y.difference.half_width)))
          << x.kpi;
    }
    ASSERT_EQ(f.states.size(), pair.states.size());
    for (std::size_t k = 0; k < f.states.size(); ++k) {
      EXPECT_EQ(f.states[k].difference.mean, pair.states[k].difference.mean);
      EXPECT_GE(f.states[k].difference.half_width, pair.states[k].difference.half_width);
    }
  }
  EXPECT_EQ(row(family[1], "good_per_h").verdict(family[1].letter), "C higher");
  EXPECT_TRUE(family[0].notes.empty());
  ASSERT_EQ(family[1].notes.size(), 1u);
  EXPECT_EQ(family[1].notes[0],
            "C's [run] gives seed 7; both run with A's, seed 2024, so that run r of each draws "
            "the same random numbers");
  const std::string text = Comparison::text(family);
  const std::string head = fmt::format(
      "A: kale pipeline, K = 1 ({})\nB: kale pipeline, K = 2 ({})\nC: kale pipeline, K = 4 "
      "({})\n2 alternatives to A, 3 runs each, seed 2024, paired by run (common random "
      "numbers)\n95 % intervals of the levels, each KPI's on its own; 97.5 % of each "
      "difference, so that a KPI's 2 differences from A hold together at 95 % (Bonferroni)\n"
      "\n  KPI ",
      a.path, b.path, c.path);
  EXPECT_EQ(text.substr(0, head.size()), head) << text;
  // The summary reads across: each alternative's difference in good kale an hour, with its
  // verdict in a word, before the tables in full.
  const std::size_t blocks = text.find("\nB against A\n\n  KPI ");
  ASSERT_NE(blocks, std::string::npos) << text;
  const std::size_t at = text.find("\n  good_per_h ");
  ASSERT_LT(at, blocks);
  const std::string line = text.substr(at + 1, text.find('\n', at + 1) - at - 1);
  for (const Comparison& f : family) {
    const auto& d = row(f, "good_per_h").difference;
    EXPECT_NE(line.find(fmt::format("  {:+.6g} +- {:.3g} higher", d.mean, d.half_width)),
              std::string::npos)
        << line;
  }
  EXPECT_NE(text.find("\n  (higher, lower: the difference's interval excludes 0; -: no "
                      "difference found; highest: the line with the highest mean, ? where "
                      "another line is within the noise of it; paired by run)\n\nB against A\n"),
            std::string::npos);
  // Highest: C clearly where both C - A and C - B clear 0 at 97.5 %. C - A is C's row; the
  // pair B against C gives C - B (the same runs) at 95 %, widened here by the t quantiles as
  // above.
  EXPECT_TRUE(line.ends_with("  C")) << line;
  const Comparison b_against_c = Comparison::run(b, c, 2);
  for (const char* kpi : {"good_per_h", "success_rate", "cycle_time_s"}) {
    const auto& r = row(family[1], kpi);
    const auto& bc = row(b_against_c, kpi).difference;
    const double mean_a = r.a.mean, mean_b = row(family[0], kpi).b.mean, mean_c = r.b.mean;
    if (r.highest == 'C') {
      const double lower = bc.mean - bc.half_width - widen * bc.stddev / std::sqrt(3.0);
      const bool over_b = lower > 1e-9 * std::max(std::abs(mean_b), std::abs(mean_c));
      const bool over_a =
          r.difference.lower() > 1e-9 * std::max(std::abs(mean_a), std::abs(mean_c));
      EXPECT_EQ(r.clearly, over_a && over_b) << kpi;
    }
    EXPECT_EQ(row(family[0], kpi).highest, r.highest) << kpi;
    EXPECT_EQ(row(family[0], kpi).clearly, r.clearly) << kpi;
  }
  EXPECT_EQ(row(family[1], "good_per_h").highest, 'C');
  EXPECT_TRUE(row(family[1], "good_per_h").clearly);
  EXPECT_EQ(row(family[1], "cycle_time_s").highest, 'A');  // one gripper, the longest cycle
  EXPECT_TRUE(row(family[1], "cycle_time_s").clearly);
  EXPECT_NE(text.find("\nC against A\n  NOTE: C's [run] gives seed 7"), std::string::npos);
  EXPECT_NE(text.find(" C - A (paired)\n"), std::string::npos);
  const nlohmann::json j = Comparison::json(family);
  EXPECT_EQ(j["family_level"], 0.95);
  EXPECT_EQ(j["level"], 0.975);
  EXPECT_EQ(j["alternatives"][1]["letter"], "C");
  EXPECT_EQ(j["alternatives"][1]["scenario"], "kale pipeline, K = 4");
  EXPECT_EQ(j["comparisons"][1]["kpis"]["good_per_h"]["verdict"], "C higher");
  EXPECT_EQ(j["comparisons"][1]["kpis"]["good_per_h"]["highest"],
            nlohmann::json({{"line", "C"}, {"clearly", true}}));
  // A difference at the family's level is written with its level; the levels stay 95 %.
  const nlohmann::json& good = j["comparisons"][1]["kpis"]["good_per_h"];
  EXPECT_EQ(good["difference"]["level"], 0.975);
  EXPECT_TRUE(good["difference"].contains("ci") && !good["difference"].contains("ci95"));
  EXPECT_EQ(good["difference"]["ci"][0].get<double>(),
            row(family[1], "good_per_h").difference.lower());
  EXPECT_TRUE(good["a"].contains("ci95") && !good["a"].contains("level"));
  // The same family on one thread, to the bit; it tells of each of its 3 lines' 3 runs.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> heard;
  const auto one_thread = Comparison::run(
      a, std::vector<scenarios::Scenario>{b, c}, 1,
      [&](std::uint64_t done, std::uint64_t total) { heard.emplace_back(done, total); });
  EXPECT_EQ(Comparison::json(one_thread).dump(), j.dump());
  ASSERT_EQ(heard.size(), 9u);
  for (std::uint64_t i = 0; i < 9; ++i) EXPECT_EQ(heard[i], std::pair(i + 1, std::uint64_t(9)));
  // A family of one is the pair, in both forms.
  const std::vector<Comparison> one = Comparison::run(a, std::vector<scenarios::Scenario>{b}, 2);
  EXPECT_EQ(Comparison::text(one), Comparison::run(a, b, 2).text());
  EXPECT_EQ(Comparison::json(one), one.front().json());
  EXPECT_EQ(one.front().level, 0.95);
}

// The summary's rows are in A's order of KPIs even where the first alternative lacks some in
// the middle of it: its belt has another name, so it shares items.collector, after the belt's
// KPIs, but not buffer.belt.*. Those go in where A has them, not after the last shared one.
TEST(Comparison, AFamilysSummaryKeepsAsOrderOfKpis) {
  const scenarios::Scenario a = reference("kale_pipeline.toml", 2);
  std::string text_b = a.text;
  for (std::size_t at; (at = text_b.find("\"belt\"")) != std::string::npos;) {
    text_b.replace(at, 6, "\"band\"");
  }
  scenarios::Scenario b = scenarios::ScenarioLoader::load_string(text_b, "band.toml");
  b.run.replications = 2;
  const std::vector<Comparison> family = Comparison::run(
      a, std::vector<scenarios::Scenario>{b, reference("kale_pipeline_k2.toml", 2)}, 2);
  const std::string text = Comparison::text(family);
  std::vector<std::string> shown;
  std::size_t at = text.find("\n  KPI ");
  ASSERT_NE(at, std::string::npos);
  for (at = text.find('\n', at + 1) + 1; text.compare(at, 3, "  (") != 0;
       at = text.find('\n', at) + 1) {
    const std::size_t start = at + 2;
    shown.push_back(text.substr(start, text.find(' ', start) - start));
  }
  std::vector<std::string> of_a;
  for (const auto& r : family[1].rows) of_a.push_back(r.kpi);  // K = 2 reports all of A's
  EXPECT_EQ(shown, of_a);
  const auto& shared = family[0].rows;
  EXPECT_TRUE(std::none_of(shared.begin(), shared.end(),
                           [](const auto& r) { return r.kpi.starts_with("buffer.belt."); }));
  EXPECT_TRUE(std::any_of(shared.begin(), shared.end(),
                          [](const auto& r) { return r.kpi == "items.collector"; }));
}

TEST(Comparison, AFamilyIsRefusedBeyondItsLimits) {
  const auto message = [](const scenarios::Scenario& a, std::vector<scenarios::Scenario> others) {
    try {
      (void)Comparison::run(a, std::move(others), 1);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const scenarios::Scenario a = reference("kale_pipeline.toml", 2);
  EXPECT_EQ(message(a, {}), "compare takes 1 to 25 alternatives to A (B to Z), got 0");
  EXPECT_EQ(message(a, std::vector<scenarios::Scenario>(26, a)),
            "compare takes 1 to 25 alternatives to A (B to Z), got 26");
  scenarios::Scenario many = a;
  many.run.replications = 100000;
  EXPECT_EQ(message(many, {a, a}),
            "compare of 3 lines at 100000 runs each would hold 300000 runs at once; at most "
            "200000 (two lines at the replication limit): fewer alternatives or replications");
  // Every line's results are held: two lines of 999 components at 12,000 runs each are more
  // than the results a run may hold.
  scenarios::Scenario long_line = scenarios::ScenarioLoader::load_string(
      scenarios::testing::long_line(499, 12000), "long.toml");
  EXPECT_EQ(message(long_line, {long_line}),
            "the runs' results are held until they are summarised: 1998 components x 12000 runs "
            "are 23976000 component-runs, more than the 20000000 (about 3 GB) held at most: "
            "fewer replications");
  scenarios::Scenario uncertain = a;
  uncertain.run.parameter_uncertainty = true;
  EXPECT_EQ(message(a, {a, uncertain}),
            "compare pairs runs of one design: A ('kale pipeline, K = 1') keeps its calibrated "
            "parameters at their estimates, C ('kale pipeline, K = 1') draws its calibrated "
            "parameters from their posterior (40 draws); give both the same [run] "
            "parameter_uncertainty and outer_draws");
}

// Run to a precision of every difference in a family: the rounds stop once the widest is
// within the target, at the family's level, and the family is a plain one of the final
// replications, to the bit.
TEST(Comparison, AFamilyRunsToAPrecisionOfEveryDifference) {
  const scenarios::Scenario a = reference("kale_pipeline.toml", 3);
  const std::vector<scenarios::Scenario> others = {reference("kale_pipeline_k2.toml", 3),
                                                   reference("kale_pipeline_k4.toml", 3)};
  double widest = 0;
  for (const Comparison& c : Comparison::run(a, others, 2)) {
    widest = std::max(widest, row(c, "good_per_h").difference.half_width);
  }
  std::uint64_t heard = 0, last_total = 0, calls = 0;
  const std::vector<Comparison> family =
      Comparison::run(a, others, scenarios::Precision{"good_per_h", widest / 2, 1000}, 2,
                      [&](std::uint64_t done, std::uint64_t total) {
                        heard = done;
                        last_total = total;
                        ++calls;
                      });
  const std::uint64_t n = family.front().replications;
  // The runs of every round are kept: each line's n runs were run once.
  EXPECT_EQ(calls, 3 * n);
  EXPECT_EQ(heard, 3 * n);
  EXPECT_EQ(last_total, 3 * n);
  EXPECT_GT(n, 3u);
  scenarios::Scenario fa = a;
  fa.run.replications = n;
  std::vector<scenarios::Scenario> fo = others;
  for (auto& s : fo) s.run.replications = n;
  const std::vector<Comparison> plain = Comparison::run(fa, fo, 2);
  for (std::size_t j = 0; j < 2; ++j) {
    ASSERT_TRUE(family[j].target);
    EXPECT_TRUE(family[j].target->reached);
    EXPECT_LE(row(family[j], "good_per_h").difference.half_width, widest / 2);
    ASSERT_EQ(family[j].rows.size(), plain[j].rows.size());
    for (std::size_t k = 0; k < plain[j].rows.size(); ++k) {
      EXPECT_EQ(family[j].rows[k].difference.mean, plain[j].rows[k].difference.mean);
      EXPECT_EQ(family[j].rows[k].difference.half_width, plain[j].rows[k].difference.half_width);
    }
  }
  EXPECT_NE(Comparison::text(family).find(
                fmt::format("\n  run to every difference in good_per_h +- {:g}: reached with {} "
                            "replications\n",
                            widest / 2, n)),
            std::string::npos);
}

}  // namespace
}  // namespace cropline::experiments
