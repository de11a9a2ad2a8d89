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
  EXPECT_EQ(KpiVocabulary::find("failures"), &KpiVocabulary::all()[9]);
  EXPECT_EQ(KpiVocabulary::find("failures."), nullptr);  // a family needs a member
  EXPECT_EQ(KpiVocabulary::member("failures.stalk_stuck", kpi::failures), "stalk_stuck");
  EXPECT_FALSE(KpiVocabulary::member("failuresx", kpi::failures));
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
