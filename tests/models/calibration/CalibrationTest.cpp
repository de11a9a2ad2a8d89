#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>

#include "engine/RandomStream.hpp"
#include "engine/Tally.hpp"
#include "models/calibration/AssumptionLedger.hpp"
#include "models/calibration/BinomialInterval.hpp"
#include "models/calibration/BroccoliCalibration.hpp"
#include "models/calibration/CalibrationReport.hpp"
#include "models/calibration/CsvError.hpp"
#include "models/calibration/CsvTable.hpp"
#include "models/calibration/EmbeddedData.hpp"
#include "models/calibration/KaleCalibration.hpp"
#include "models/calibration/ParameterGroups.hpp"
#include "models/calibration/SeedlingCalibration.hpp"

namespace cropline::models {
namespace {

TEST(CsvTable, ReadsCommentsHeaderAndNumbers) {
  const CsvTable t("# source\na,b\n1,x\n2.5,y\n", "t");
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.comments().front(), " source");
  EXPECT_DOUBLE_EQ(t.number(1, "a"), 2.5);
  EXPECT_EQ(t.text(0, "b"), "x");
  try {
    (void)t.number(0, "b");
    FAIL();
  } catch (const CsvError& e) {
    EXPECT_EQ(e.line(), 3u);
    EXPECT_EQ(e.column(), 3u);
    EXPECT_STREQ(e.what(), "column 'b' holds 'x', not a number");
  }
  EXPECT_THROW(CsvTable("a,b\n1\n", "bad"), std::invalid_argument);
}

TEST(EmbeddedData, HoldsEveryTable) {
  EXPECT_EQ(EmbeddedData::names().size(), 11u);
  EXPECT_NE(EmbeddedData::file("broccoli_cycle_time_by_arm_speed.csv").find("11.37"),
            std::string_view::npos);
  EXPECT_THROW((void)EmbeddedData::file("nope.csv"), std::out_of_range);
}

TEST(BinomialInterval, ClopperPearsonKnownValues) {
  // 42 of 50: 0.7089..0.9283 (exact interval).
  const auto ci = BinomialInterval::clopper_pearson(42, 50);
  EXPECT_NEAR(ci.lower, 0.70889, 1e-4);
  EXPECT_NEAR(ci.upper, 0.92829, 1e-4);
  EXPECT_DOUBLE_EQ(BinomialInterval::clopper_pearson(10, 10).upper, 1.0);
}

TEST(KaleCalibration, FitsEveryPublishedMarginalInsideItsBinomialInterval) {
  const KaleCalibration k = KaleCalibration::fit();
  ASSERT_EQ(k.marginals().size(), 17u);
  for (const auto& m : k.marginals()) {
    // The counts, which the printed percentages round to two decimals.
    EXPECT_NEAR(m.calibrated_rate, m.published_rate, 5e-5) << m.factor << " " << m.level;
    const auto ci = BinomialInterval::clopper_pearson(m.published_rate * m.trials, m.trials);
    EXPECT_TRUE(ci.contains(m.fitted_rate)) << m.factor << " " << m.level;
    // 17 coefficients for 17 marginals: each is fitted to its Jeffreys-adjusted rate
    // (s + 1/2) / (n + 1), within half a trial of the printed one.
    EXPECT_NEAR(m.fitted_rate, (m.calibrated_rate * m.trials + 0.5) / (m.trials + 1), 1e-9)
        << m.factor << " " << m.level;
  }
  // The speed experiment succeeded more often than the other two (460 against 429 and 426 of
  // 480): its effect is positive, the inclination experiment's about nil.
  const auto e = k.experiment_effects();
  EXPECT_EQ(e[0], 0.0);
  EXPECT_GT(e[2], 0.5);
  EXPECT_LT(std::abs(e[1]), 0.2);
  EXPECT_LT(k.iterations(), 50);
}

TEST(KaleCalibration, FailureKindsAddUpAndFollowTheirFactors) {
  const KaleCalibration k = KaleCalibration::fit();
  for (std::size_t p = 0; p < 8; ++p) {
    for (std::size_t i = 0; i < 4; ++i) {
      const auto f = k.failures(p, i, 40);
      EXPECT_NEAR(f[0] + f[1] + f[2], 1 - k.success(p, i, 40), 1e-12);
    }
  }
  // Low kale fails mostly by its leaves; a front position by the stalk.
  const auto low = k.failures(3, 0, 40);
  EXPECT_GT(low[2], low[0] + low[1]);
  const auto front = k.failures(0, 3, 40);
  EXPECT_GT(front[1], front[2]);
  EXPECT_THROW((void)k.success(0, 0, 120), std::invalid_argument);
  EXPECT_NO_THROW((void)k.success(0, 0, 120, true));
}

TEST(KaleCalibration, PosteriorDrawsScatterAroundTheFit) {
  const KaleCalibration k = KaleCalibration::fit();
  engine::RandomStream rng(1, 0, "posterior");
  engine::Tally eta, p;
  const auto logit = [](double x) { return std::log(x / (1 - x)); };
  for (int i = 0; i < 2000; ++i) {
    const double s = k.draw(rng).success(0, 0, 40);
    eta.add(logit(s));
    p.add(s);
  }
  // The logit is linear in the coefficients, so its draws are normal about the fitted logit:
  // their mean is within 3 standard errors of it. The rate's spread reflects 60 to 120 grabs
  // a level.
  EXPECT_NEAR(eta.mean(), logit(k.success(0, 0, 40)), 3 * eta.stddev() / std::sqrt(2000.0));
  EXPECT_GT(p.stddev(), 0.02);
  EXPECT_LT(p.stddev(), 0.15);
}

TEST(BroccoliCalibration, LeastSquaresFitAndLeaveOneOut) {
  const BroccoliCalibration b = BroccoliCalibration::fit();
  // Closed-form simple regression on 1/v, computed independently: slope = Sxy / Sxx.
  const double v[] = {2.2, 2.5, 2.8, 3.1, 3.4}, reach[] = {2.86, 2.57, 2.33, 2.31, 2.27};
  double mx = 0, my = 0;
  for (int i = 0; i < 5; ++i) {
    mx += 1 / v[i] / 5;
    my += reach[i] / 5;
  }
  double sxy = 0, sxx = 0;
  for (int i = 0; i < 5; ++i) {
    sxy += (1 / v[i] - mx) * (reach[i] - my);
    sxx += (1 / v[i] - mx) * (1 / v[i] - mx);
  }
  EXPECT_NEAR(b.reach_fit().b, sxy / sxx, 1e-9);
  EXPECT_NEAR(b.reach_fit().a, my - sxy / sxx * mx, 1e-9);
  EXPECT_DOUBLE_EQ(b.pick_time(), 2.02);
  ASSERT_EQ(b.rows().size(), 5u);
  // The fit is within 2 % at four speeds and 3.3 % high at 3.1 m/s, where Table 4 bends.
  for (const auto& r : b.rows()) {
    const double err = std::abs(r.fit_total - r.total) / r.total;
    if (r.speed == 3.1) {
      EXPECT_NEAR(err, 0.033, 0.001);
    } else {
      EXPECT_LT(err, 0.02) << r.speed;
    }
    // Leaving a row out can only predict it worse than fitting it.
    EXPECT_GE(std::abs(r.loo_total - r.total), std::abs(r.fit_total - r.total) - 1e-12);
  }
  // The table model reproduces every row, and refuses speeds outside it.
  for (const auto& r : b.rows()) {
    EXPECT_NEAR(b.cycle_time(r.speed, BroccoliCalibration::TimeModel::table), r.total, 1e-9);
  }
  EXPECT_THROW((void)b.cycle_time(3.8, BroccoliCalibration::TimeModel::fit), std::invalid_argument);
  EXPECT_THROW((void)b.cycle_time(3.8, BroccoliCalibration::TimeModel::table, true),
               std::invalid_argument);
  EXPECT_NO_THROW((void)b.cycle_time(3.8, BroccoliCalibration::TimeModel::fit, true));
  EXPECT_DOUBLE_EQ(b.success(150), 0.9);
  EXPECT_DOUBLE_EQ(b.success(215), 0.0);  // wider than the opening
}

TEST(BroccoliCalibration, ADrawsOddsAreThoseOfItsOwnGroupsAndCounts) {
  // A pick reads each group's odds, set once from the groups and the cut-too-low counts: a
  // draw must set them afresh from what it drew, for either group of parameters alone too.
  const BroccoliCalibration fitted = BroccoliCalibration::fit();
  engine::RandomStream rng(7, 0, "broccoli posterior");
  for (const ParameterGroups groups :
       {ParameterGroups::all(), ParameterGroups::only(ParameterGroup::broccoli_diameter),
        ParameterGroups::only(ParameterGroup::broccoli_cut_height)}) {
    const BroccoliCalibration b = fitted.draw(rng, groups);
    const double low = b.cut_too_low_count() / b.cut_too_low_heads();
    EXPECT_EQ(low == fitted.cut_too_low_count() / fitted.cut_too_low_heads(),
              !groups.has(ParameterGroup::broccoli_cut_height));
    std::size_t moved = 0;
    for (std::size_t g = 0; g < b.groups().size(); ++g) {
      const BroccoliCalibration::Group& group = b.groups()[g];
      const double middle = (group.diameter_min_mm + group.diameter_max_mm) / 2;
      const BroccoliCalibration::Odds odds = b.odds(middle);
      EXPECT_EQ(odds.success, group.successes / group.picks) << g;
      EXPECT_EQ(odds.cut_too_low, std::min(low, 1 - odds.success)) << g;
      EXPECT_EQ(b.success(middle), odds.success);
      EXPECT_EQ(b.cut_too_low(middle), odds.cut_too_low);
      moved += odds.success != fitted.success(middle);
    }
    EXPECT_EQ(moved, groups.has(ParameterGroup::broccoli_diameter) ? b.groups().size() : 0u);
  }
}

// A ball's group, found by counting lower bounds, is the one its diameter lies in by Table 3:
// [min, max), the last group's max included; none outside them.
TEST(BroccoliCalibration, ABallsGroupIsTheOneItsDiameterLiesIn) {
  const BroccoliCalibration b = BroccoliCalibration::fit();
  const auto& groups = b.groups();
  ASSERT_EQ(groups.size(), 5u);
  const auto lies_in = [&](double d) {
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const bool last = g + 1 == groups.size();
      if (d >= groups[g].diameter_min_mm &&
          (d < groups[g].diameter_max_mm || (last && d <= groups[g].diameter_max_mm))) {
        return g;
      }
    }
    return groups.size();
  };
  std::vector<double> diameters = {std::nan(""), -1.0, 0.0, 209.0, 210.0, 1e9};
  for (const BroccoliCalibration::Group& g : groups) {
    for (const double d : {g.diameter_min_mm, g.diameter_max_mm}) {
      diameters.insert(diameters.end(), {std::nextafter(d, 0.0), d, std::nextafter(d, 1e3)});
    }
  }
  for (double d = 130.0; d <= 190.0; d += 0.125) diameters.push_back(d);
  for (const double d : diameters) {
    const std::size_t g = lies_in(d);
    EXPECT_EQ(b.group_of(d), g) << d;
    if (g == groups.size()) {
      // Wider than the opening is no group's and fails outright; the rest are refused.
      if (!(d > BroccoliCalibration::kOpeningMm)) {
        EXPECT_THROW((void)b.odds(d), std::invalid_argument) << d;
      }
      continue;
    }
    EXPECT_EQ(b.odds(d).success, groups[g].rate()) << d;
  }
  EXPECT_EQ(b.group_of(135.0), 0u);
  EXPECT_EQ(b.group_of(145.0), 1u);
  EXPECT_EQ(b.group_of(std::nextafter(145.0, 0.0)), 0u);
  EXPECT_EQ(b.group_of(185.0), 4u);
  EXPECT_EQ(b.group_of(std::nextafter(185.0, 1e3)), 5u);
  EXPECT_EQ(b.group_of(std::nextafter(135.0, 0.0)), 5u);
  EXPECT_EQ(b.group_of(std::nan("")), 5u);
}

TEST(SeedlingCalibration, MainEffectsReproduceThePublishedLevelMeans) {
  const SeedlingCalibration s = SeedlingCalibration::fit();
  // The paper prints the K means: A 92.18/89.72/88.81, B 90.04/90.78/89.89, C 89.20/91.14/90.37.
  const double published[3][3] = {
      {92.18, 89.72, 88.81}, {90.04, 90.78, 89.89}, {89.20, 91.14, 90.37}};
  for (std::size_t f = 0; f < 3; ++f) {
    for (std::size_t l = 0; l < 3; ++l)
      EXPECT_NEAR(s.factors()[f].means[l], published[f][l], 0.006);
  }
  // Integrity falls with frequency by exactly the main effect.
  EXPECT_NEAR(s.integrity(15, 1.2, 35) - s.integrity(20, 1.2, 35), 92.18 - 89.72, 0.01);
  EXPECT_NEAR(s.integrity(20, 1.2, 35) - s.integrity(25, 1.2, 35), 89.72 - 88.81, 0.01);
  EXPECT_DOUBLE_EQ(s.damage_factor(15, 1.2, 35), 1.0);
  EXPECT_GT(s.damage_factor(25, 1.2, 35), s.damage_factor(20, 1.2, 35));
  EXPECT_THROW((void)s.integrity(30, 1.2, 35), std::invalid_argument);
  // At the Table 6 point the model is the table.
  for (const auto& p : s.table()) {
    const auto probs = s.failure_probabilities(p.tray_cells, p.crop, 15, 1.2, 35);
    double fail = 0;
    for (double x : probs) fail += x;
    EXPECT_NEAR(100 * (1 - fail), p.published_success_pct, 0.01) << p.tray_cells << p.crop;
  }
  EXPECT_THROW((void)s.performance(50, "tomato"), std::invalid_argument);
}

TEST(CalibrationReport, TextAndJsonCarryEveryModel) {
  const auto j = CalibrationReport::json();
  EXPECT_EQ(j["kale"]["marginals"].size(), 17u);
  EXPECT_EQ(j["broccoli"]["timing"].size(), 5u);
  EXPECT_EQ(j["seedling"]["performance"].size(), 6u);
  const std::string t = CalibrationReport::text();
  EXPECT_NE(t.find("reconciliation"), std::string::npos);
  EXPECT_NE(t.find("assumption"), std::string::npos);
}

}  // namespace
}  // namespace cropline::models

namespace cropline::models {
namespace {

TEST(AssumptionLedger, TheDocsAreTheDeclaration) {
  std::ifstream in(CROPLINE_TESTS_DIR "/../docs/assumptions.md");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), AssumptionLedger::markdown())
      << "regenerate docs/assumptions.md from AssumptionLedger::markdown()";
}

TEST(AssumptionLedger, EveryAssumptionNamesAKeyOfItsKindAndAReason) {
  for (const Assumption& a : AssumptionLedger::all()) {
    EXPECT_FALSE(a.alternatives.empty()) << a.key;
    EXPECT_GT(a.source.size(), 20u) << a.key;
    for (const std::string& v : a.alternatives) EXPECT_NE(v, a.default_value) << a.key;
  }
}

}  // namespace
}  // namespace cropline::models
