// The what-if optimiser: candidates, constraints, confirmation and the paired comparison.

#include "experiments/Optimizer.hpp"
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/InputError.hpp"

namespace cropline::experiments {
namespace {

std::string scenario(const char* file) {
  return fmt::format("{}/{}", CROPLINE_SCENARIOS_DIR, file);
}

TEST(Optimizer, ParsesVariablesAndConstraints) {
  const auto c = Optimizer::parse_constraint("success_rate>=0.95");
  EXPECT_EQ(c.kpi, "success_rate");
  EXPECT_TRUE(c.at_least);
  EXPECT_DOUBLE_EQ(c.bound, 0.95);
  EXPECT_FALSE(Optimizer::parse_constraint("wip<=3").at_least);
  const auto v = Optimizer::parse_variable("component.harvester.grippers=1,2");
  EXPECT_EQ(v.path, "component.harvester.grippers");
  EXPECT_EQ(v.values, "1,2");
  try {
    (void)Optimizer::parse_constraint("success_rate>0.95");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "--constraint takes KPI>=NUMBER or KPI<=NUMBER, such as success_rate>=0.95; got "
                 "'success_rate>0.95'");
  }
  EXPECT_THROW((void)Optimizer::parse_variable("grippers"), InputError);
  try {
    (void)Optimizer::parse_constraint("sucess_rate>=0.9");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--constraint: unknown KPI 'sucess_rate'; did you mean 'success_rate'?");
  }
  // A bound that is no number compares false with every KPI: refused, not met by none.
  for (const char* bound : {"nan", "inf", "-inf"}) {
    const std::string text = fmt::format("success_rate>={}", bound);
    try {
      (void)Optimizer::parse_constraint(text);
      FAIL() << text;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()),
                "--constraint takes KPI>=NUMBER or KPI<=NUMBER, such as success_rate>=0.95; "
                "got '" +
                    text + "'");
    }
  }
}

TEST(Optimizer, AProblemInADecisionVariableIsToldAtItsOption) {
  Optimizer::Spec spec;
  spec.scenario_path = scenario("kale_pipeline.toml");
  spec.variables = {{"component.harvester.grippers", "1, 2"},
                    {"component.harvester.finger_speed", "{ from = \"1 m/s\" }"}};
  try {
    (void)Optimizer::run(spec);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "--vary 'component.harvester.finger_speed={ from = \"1 m/s\" }': 'range' needs "
                 "'from', 'to' and 'step'");
  }
}

// Quantities and names need no quotes of their own inside the shell's.
TEST(Optimizer, ValuesThatAreNoTomlValueAreQuoted) {
  EXPECT_EQ(Optimizer::toml_values("20 deg/s,40 deg/s"), "\"20 deg/s\", \"40 deg/s\"");
  EXPECT_EQ(Optimizer::toml_values("row_major, serpentine"), "\"row_major\", \"serpentine\"");
  EXPECT_EQ(Optimizer::toml_values("1,2, 4 ,8"), "1, 2, 4, 8");
  EXPECT_EQ(Optimizer::toml_values("0.5, true, 1e3"), "0.5, true, 1e3");
  // Already quoted, with a comma or a quote inside, or an array: as written.
  EXPECT_EQ(Optimizer::toml_values("\"1, 2\", 'a,b', \"x\\\",y\""), "\"1, 2\", 'a,b', \"x\\\",y\"");
  EXPECT_EQ(Optimizer::toml_values("[1, 2], [3]"), "[1, 2], [3]");
  // A line break cannot bring in a key: the whole part is a string.
  EXPECT_EQ(Optimizer::toml_values("1\nrun = 2"), "\"1\\nrun = 2\"");
  // An empty value is left for the sweep to refuse.
  EXPECT_EQ(Optimizer::toml_values("1,,2"), "1, , 2");
}

TEST(Optimizer, UnquotedQuantitiesAreCandidates) {
  Optimizer::Spec spec;
  spec.scenario_path = scenario("kale_pipeline.toml");
  spec.variables = {{"component.harvester.finger_speed", "20 deg/s, 40 deg/s"}};
  spec.screening_replications = 2;
  spec.final_replications = 2;
  const Optimizer::Result r = Optimizer::run(spec);
  ASSERT_EQ(r.candidates.size(), 2u);
  EXPECT_EQ(r.candidates[0].values.at("component.harvester.finger_speed"), "20 deg/s");
  EXPECT_EQ(r.candidates[1].values.at("component.harvester.finger_speed"), "40 deg/s");
  // The same as the quoted list.
  spec.variables = {{"component.harvester.finger_speed", "\"20 deg/s\", \"40 deg/s\""}};
  const Optimizer::Result quoted = Optimizer::run(spec);
  ASSERT_EQ(quoted.candidates.size(), 2u);
  EXPECT_EQ(quoted.candidates[1].kpis.at("good_per_h").mean,
            r.candidates[1].kpis.at("good_per_h").mean);
}

// The kale cell with one or two grippers, 3 screening and 4 confirming replications.
Optimizer::Spec one_or_two_grippers() {
  Optimizer::Spec spec;
  spec.scenario_path = scenario("kale_pipeline.toml");
  spec.variables = {{"component.harvester.grippers", "1, 2"}};
  spec.screening_replications = 3;
  spec.final_replications = 4;
  return spec;
}

// A belt speed after the harvester changes no good kale an hour: the best and the runner-up
// tie in every replication, their lead's interval is [0, 0], and the text says that the two
// are not told apart and which command runs until they are. Two grippers lead one clearly,
// and the text says nothing of it.
TEST(Optimizer, ALeadWithinTheNoisePointsToSelect) {
  Optimizer::Spec spec = one_or_two_grippers();
  spec.variables = {{"component.belt.speed", "0.5 m/s, 0.6 m/s"}};
  const Optimizer::Result tie = Optimizer::run(spec);
  ASSERT_TRUE(tie.best_minus_runner_up);
  EXPECT_EQ(tie.best_minus_runner_up->mean, 0.0);
  const std::string hint =
      "  the lead's interval holds 0, so the two are not told apart: `cropline select` with the "
      "same --vary and a --delta runs the candidates until the best is known\n";
  EXPECT_NE(Optimizer::text(tie).find(hint), std::string::npos) << Optimizer::text(tie);
  EXPECT_EQ(Optimizer::text(Optimizer::run(one_or_two_grippers())).find("not told apart"),
            std::string::npos);
}

TEST(Optimizer, AnyNumberOfThreadsGivesTheSameResult) {
  Optimizer::Spec spec = one_or_two_grippers();
  spec.jobs = 1;
  const std::string one = Optimizer::json(Optimizer::run(spec)).dump();
  spec.jobs = 2;
  EXPECT_EQ(one, Optimizer::json(Optimizer::run(spec)).dump());
}

TEST(Optimizer, MoreGrippersWinAndCommonRandomNumbersSharpenTheComparison) {
  Optimizer::Spec spec;
  spec.scenario_path = scenario("kale_pipeline.toml");
  spec.variables = {{"component.harvester.grippers", "1, 2, 4"}};
  spec.constraints = {{"success_rate", true, 0.9}};
  spec.screening_replications = 4;
  spec.final_replications = 10;
  spec.keep = 2;
  const Optimizer::Result r = Optimizer::run(spec);
  ASSERT_EQ(r.candidates.size(), 3u);
  ASSERT_TRUE(r.best && r.runner_up);
  EXPECT_EQ(r.candidates[*r.best].values.at("component.harvester.grippers"), "4");
  EXPECT_EQ(r.candidates[*r.runner_up].values.at("component.harvester.grippers"), "2");
  EXPECT_EQ(r.candidates[*r.best].replications, 10u);
  EXPECT_EQ(r.candidates[0].replications, 4u);  // K = 1 was screened out
  EXPECT_FALSE(r.candidates[0].confirmed);
  // With the same random numbers the difference is known far better than either mean: the
  // paired interval is narrower than the two intervals' half-widths added.
  const auto& best = r.candidates[*r.best].kpis.at("good_per_h");
  const auto& second = r.candidates[*r.runner_up].kpis.at("good_per_h");
  ASSERT_TRUE(r.best_minus_runner_up);
  EXPECT_NEAR(r.best_minus_runner_up->mean, best.mean - second.mean, 1e-9);
  EXPECT_GT(r.best_minus_runner_up->lower(), 0.0);
  EXPECT_LT(r.best_minus_runner_up->half_width, best.half_width + second.half_width);
}

// A cost per gripper larger than what a gripper adds (about 450 good kale an hour) turns
// the verdict: with it, one gripper wins; the net objective is the objective less the cost
// in every replication, so the comparison stays paired.
TEST(Optimizer, CostsWeighTheDecisionVariables) {
  Optimizer::Spec spec = one_or_two_grippers();
  const Optimizer::Result free = Optimizer::run(spec);
  ASSERT_TRUE(free.best);
  EXPECT_EQ(free.candidates[*free.best].values.at("component.harvester.grippers"), "2");
  spec.costs = {Optimizer::parse_cost("component.harvester.grippers=1000")};
  const Optimizer::Result costly = Optimizer::run(spec);
  EXPECT_EQ(costly.objective, "net_good_per_h");
  ASSERT_TRUE(costly.best);
  EXPECT_EQ(costly.candidates[*costly.best].values.at("component.harvester.grippers"), "1");
  for (const auto& c : costly.candidates) {
    const double grippers = std::stod(c.values.at("component.harvester.grippers"));
    EXPECT_DOUBLE_EQ(c.cost, 1000 * grippers);
    EXPECT_DOUBLE_EQ(c.kpis.at("net_good_per_h").mean, c.kpis.at("good_per_h").mean - c.cost);
  }
  try {
    spec.costs = {Optimizer::parse_cost("component.belt.speed=3")};
    (void)Optimizer::run(spec);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "--cost component.belt.speed: not a decision variable (give it with --vary)");
  }
  EXPECT_THROW((void)Optimizer::parse_cost("component.harvester.grippers=lots"), InputError);
}

TEST(Optimizer, ConstraintsDecide) {
  Optimizer::Spec spec;
  spec.scenario_path = scenario("seedling_transplanter.toml");
  spec.variables = {{"component.workcell.frequency", "\"15 /min\", \"20 /min\", \"25 /min\""}};
  spec.constraints = {{"quality.integrity_pct", true, 90}, {"success_rate", true, 0.95}};
  spec.screening_replications = 4;
  spec.final_replications = 8;
  const Optimizer::Result r = Optimizer::run(spec);
  // Faster planting gives more seedlings an hour but breaks more root lumps: only 15 /min
  // keeps 95 % of the transplants good (Table 6 scaled by integrity).
  ASSERT_TRUE(r.best);
  EXPECT_EQ(r.candidates[*r.best].values.at("component.workcell.frequency"), "15 /min");
  EXPECT_FALSE(r.runner_up);
  EXPECT_FALSE(r.candidates[2].feasible);
  EXPECT_GT(r.candidates[2].kpis.at("good_per_h").mean, r.candidates[0].kpis.at("good_per_h").mean);
  // The trade-off curve: each frequency is on it (more throughput, less integrity).
  for (const auto& c : r.candidates) EXPECT_TRUE(c.pareto);
  const std::string text = Optimizer::text(r);
  EXPECT_EQ(text.rfind("best: component.workcell.frequency=15 /min\n", 0), 0u);
  // The quality KPI's name is wider than its column's 12 places: the column widens for it.
  EXPECT_NE(text.find("\n    good_per_h         +- quality.integrity_pct         +-  status "),
            std::string::npos)
      << text;
  // 15 /min meets 0.95 by its mean; whether by its interval too, its status says.
  const auto& q = r.candidates[0].kpis.at("quality.integrity_pct");
  const auto& success = r.candidates[0].kpis.at("success_rate");
  const bool sure = success.lower() >= 0.95;
  EXPECT_NE(text.find(fmt::format(" {:>21.4g} {:>10.3g}  {:<14} ", q.mean, q.half_width,
                                  std::string(sure ? "ok" : "unsure") + " front")),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("the interval reaches the bound: unsure") != std::string::npos, !sure)
      << text;
  EXPECT_EQ(Optimizer::json(r)["candidates"][0]["status"], sure ? "ok" : "unsure");
}

// A candidate whose screening mean misses a bound by less than its interval's half-width may
// meet it: it is confirmed, where one that misses the bound beyond its interval is not.
TEST(Optimizer, ACandidateWithinTheNoiseOfItsBoundIsConfirmed) {
  Optimizer::Spec spec;
  spec.scenario_path = scenario("seedling_transplanter.toml");
  spec.variables = {{"component.workcell.frequency", "\"15 /min\", \"25 /min\""},
                    {"component.workcell.penetration_depth", "\"35 mm\", \"40 mm\""}};
  spec.constraints = {{"success_rate", true, 0.95}};
  spec.screening_replications = 5;
  spec.final_replications = 5;  // the screening alone: what it saw of each candidate
  spec.keep = 3;
  const Optimizer::Result screened = Optimizer::run(spec);
  spec.final_replications = 20;
  const Optimizer::Result r = Optimizer::run(spec);
  ASSERT_EQ(r.candidates.size(), 4u);
  std::size_t within = 0, beyond = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& s = screened.candidates[i].kpis.at("success_rate");
    if (s.mean < 0.95 && s.upper() >= 0.95) {
      ++within;
      EXPECT_TRUE(r.candidates[i].confirmed) << i;
      EXPECT_EQ(r.candidates[i].replications, 20u) << i;
    }
    if (s.upper() < 0.95) {
      ++beyond;
      EXPECT_FALSE(r.candidates[i].confirmed) << i;
      EXPECT_EQ(Optimizer::json(r)["candidates"][i]["status"], "violates");
    }
  }
  // 15 /min at 40 mm screens at 0.946 +- 0.013; both 25 /min settings at 0.93 +- 0.005.
  EXPECT_EQ(within, 1u);
  EXPECT_EQ(beyond, 2u);
}

// Without a constraint there is no quality KPI, and its columns say so.
TEST(Optimizer, NoQualityColumnsWithoutAConstraint) {
  const Optimizer::Result r = Optimizer::run(one_or_two_grippers());
  const std::string text = Optimizer::text(r);
  EXPECT_NE(text.find("    good_per_h         +-            -         +-  status         values\n"),
            std::string::npos)
      << text;
  const auto& o = r.candidates[0].kpis.at("good_per_h");
  EXPECT_NE(text.find(fmt::format("  {:>12.4g} {:>10.3g}            -          -  ok ", o.mean,
                                  o.half_width)),
            std::string::npos)
      << text;
}

}  // namespace
}  // namespace cropline::experiments
