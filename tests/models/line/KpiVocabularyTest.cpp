#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "models/line/KpiVocabulary.hpp"

namespace cropline::models {
namespace {

TEST(KpiVocabulary, FindsKpisAndFamilyMembers) {
  EXPECT_EQ(KpiVocabulary::find("good_per_h")->unit, "items/h");
  EXPECT_EQ(KpiVocabulary::find("failures.not_picked")->name, kpi::failures);
  EXPECT_EQ(KpiVocabulary::find("quality.integrity_pct")->name, kpi::quality);
  EXPECT_EQ(KpiVocabulary::find("good_per_hour"), nullptr);
  EXPECT_EQ(KpiVocabulary::find("failures"), &KpiVocabulary::all()[12]);
  EXPECT_EQ(KpiVocabulary::find("failures."), nullptr);  // a family needs a member
  EXPECT_EQ(KpiVocabulary::member("failures.stalk_stuck", kpi::failures), "stalk_stuck");
  EXPECT_FALSE(KpiVocabulary::member("failuresx", kpi::failures));
}

TEST(KpiVocabulary, FittedRatesCarryTheirResolution) {
  LineResult r;
  r.window_s = 7200;
  r.attempts = 240;
  r.good = 180;
  r.time_per_attempt_s = 30;
  r.time_per_attempt_se_s = 0.01;
  const auto some = KpiVocabulary::values(r, {"cycle_time_s"});
  ASSERT_EQ(some.size(), 4u);
  EXPECT_EQ(some[0], (std::pair<std::string, double>{"cycle_time_s", 30}));
  EXPECT_EQ(some[1], (std::pair<std::string, double>{"resolution.cycle_time_s", 0.01}));
  // 3600 / c^2 x se = 0.04 attempts/h, and 3/4 of that for the good ones.
  EXPECT_NEAR(some[2].second, 0.04, 1e-15);
  EXPECT_EQ(some[2].first, "resolution.attempts_per_h");
  EXPECT_NEAR(some[3].second, 0.03, 1e-15);
  engine::ConfidenceInterval ci;
  ci.mean = 30;
  ci.half_width = 0.1;
  const double res[] = {0.01, 0.03};
  EXPECT_NEAR(KpiVocabulary::resolved(ci, res).half_width, 0.14, 1e-15);
  EXPECT_EQ(KpiVocabulary::resolved(ci, {}).half_width, 0.1);
}

TEST(KpiVocabulary, ValuesOfARun) {
  LineResult r;
  r.window_s = 7200;
  r.completed = 100;
  r.throughput_per_h = 50;
  r.attempts = 200;
  r.good = 150;
  r.failures = {{"not_picked", 50}};
  r.quality = {{"lossless", 1.0}};
  const auto all = KpiVocabulary::values(r, {});
  ASSERT_EQ(all.size(), 11u);
  EXPECT_EQ(all[5], (std::pair<std::string, double>{"attempts_per_h", 100}));
  EXPECT_EQ(all[6], (std::pair<std::string, double>{"good_per_h", 75}));
  EXPECT_EQ(all[7], (std::pair<std::string, double>{"success_rate", 0.75}));
  EXPECT_EQ(all[8], (std::pair<std::string, double>{"cycle_time_s", 36}));
  EXPECT_EQ(all[9], (std::pair<std::string, double>{"failures.not_picked", 0.25}));
  EXPECT_EQ(all[10], (std::pair<std::string, double>{"quality.lossless", 1.0}));
  const auto some = KpiVocabulary::values(r, {"failures", "wip"});
  ASSERT_EQ(some.size(), 2u);
  EXPECT_EQ(some[0].first, "wip");
  EXPECT_EQ(some[1].first, "failures.not_picked");
  // A line without crop cells has no crop KPIs.
  LineResult plain;
  plain.window_s = 10;
  EXPECT_EQ(KpiVocabulary::values(plain, {}).size(), 5u);
}

TEST(KpiVocabulary, TheGlossaryInDocsIsTheDeclaration) {
  std::ifstream in(CROPLINE_TESTS_DIR "/../docs/kpis.md");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), KpiVocabulary::markdown())
      << "regenerate docs/kpis.md from KpiVocabulary::markdown()";
}

}  // namespace
}  // namespace cropline::models
