#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "models/calibration/CalibrationReport.hpp"
#include "models/calibration/CalibrationSet.hpp"
#include "models/calibration/EmbeddedData.hpp"
#include "models/calibration/Fitted.hpp"

namespace cropline::models {
namespace {

// A finger speed table of the paper's shape with `successes` of `trials` at every speed.
std::string flat_speeds(int successes, int trials) {
  std::string t = "finger_speed_deg_s,success_rate_pct,trials,successes\n";
  for (int v : {20, 40, 60, 80, 100}) {
    t += fmt::format("{},{:.2f},{},{}\n", v, 100.0 * successes / trials, trials, successes);
  }
  return t;
}

CalibrationSet with(const std::string& table, const std::string& text) {
  TrialData d;
  d.replace(table, "mine.csv", text);
  return CalibrationSet(std::move(d));
}

TEST(CalibrationSet, CropsWithoutTrialsShareThePapersFits) {
  const CalibrationSet set = with("kale_grab_success_by_finger_speed", flat_speeds(90, 96));
  EXPECT_EQ(&set.broccoli(), &fitted<BroccoliCalibration>());
  EXPECT_EQ(&set.seedling(), &fitted<SeedlingCalibration>());
  EXPECT_NE(&set.kale(), &fitted<KaleCalibration>());
}

TEST(CalibrationSet, ThePapersOwnTableGivesThePapersFit) {
  const CalibrationSet set =
      with("kale_grab_success_by_finger_speed",
           std::string(EmbeddedData::file("kale_grab_success_by_finger_speed.csv")));
  EXPECT_EQ(set.kale().coefficients(), fitted<KaleCalibration>().coefficients());
  EXPECT_EQ(set.kale().covariance(), fitted<KaleCalibration>().covariance());
}

TEST(CalibrationSet, TrialsWithoutASpeedEffectGiveNone) {
  // The same 90 of 96 at every speed: by the design's symmetry every speed's effect is equal,
  // so success no longer depends on finger speed, at any cell.
  const CalibrationSet set = with("kale_grab_success_by_finger_speed", flat_speeds(90, 96));
  const KaleCalibration& k = set.kale();
  for (std::size_t p = 0; p < KaleCalibration::kPositions; ++p) {
    for (std::size_t i = 0; i < KaleCalibration::kInclinations; ++i) {
      EXPECT_NEAR(k.success(p, i, 20), k.success(p, i, 100), 1e-9);
      EXPECT_NEAR(k.success(p, i, 20), k.success(p, i, 50), 1e-9);
    }
  }
  for (const auto& m : k.marginals()) {
    if (m.factor == "finger_speed") {
      EXPECT_NEAR(m.fitted_rate, k.marginals().back().fitted_rate, 1e-9);
    }
  }
}

TEST(CalibrationSet, FourTimesTheTrialsNarrowTheSpeedEffect) {
  // The paper's counts repeated four times over. The speed contrast's variance has a part from
  // the speed data, which falls to a quarter, and a part from the position and inclination
  // effects that the marginal's average over cells carries in, which does not fall: the ratio
  // lies above 1/4, and near it, for the speed data carry most of it.
  std::string t = "finger_speed_deg_s,success_rate_pct,trials,successes\n";
  for (const auto& [v, s] : {std::pair{20, 89}, {40, 95}, {60, 93}, {80, 91}, {100, 92}}) {
    t += fmt::format("{},{:.2f},{},{}\n", v, 100.0 * s / 96, 4 * 96, 4 * s);
  }
  const CalibrationSet set = with("kale_grab_success_by_finger_speed", t);
  const KaleCalibration& k = set.kale();
  const KaleCalibration& paper = fitted<KaleCalibration>();
  // Coefficient 14 is the 100 deg/s effect against 20 deg/s (after mu, 7 positions and 3
  // inclinations; the experiments' effects follow it).
  const Eigen::Index c = 14;
  const double ratio = k.covariance()(c, c) / paper.covariance()(c, c);
  EXPECT_GT(ratio, 0.25);
  EXPECT_LT(ratio, 0.30);
}

TEST(CalibrationSet, SeedlingAndBroccoliTrialsReplaceTheirTables) {
  std::string l9 = "test,frequency_per_min,grasp_force_n,penetration_depth_mm,integrity_rate_pct\n";
  const int design[9][3] = {{15, 0, 30}, {15, 1, 35}, {15, 2, 40}, {20, 0, 35}, {20, 1, 40},
                            {20, 2, 30}, {25, 0, 40}, {25, 1, 30}, {25, 2, 35}};
  const char* force[] = {"0.9", "1.2", "1.5"};
  for (int r = 0; r < 9; ++r) {
    l9 += fmt::format("{},{},{},{},90\n", r + 1, design[r][0], force[design[r][1]], design[r][2]);
  }
  // Integrity the same at every setting: the failure modes no longer scale with frequency.
  const CalibrationSet seedlings = with("seedling_orthogonal_L9", l9);
  const SeedlingCalibration& s = seedlings.seedling();
  EXPECT_DOUBLE_EQ(s.grand_mean(), 90.0);
  EXPECT_NEAR(s.damage_factor(25, 1.2, 35), 1.0, 1e-12);
  EXPECT_GT(fitted<SeedlingCalibration>().damage_factor(25, 1.2, 35), 1.0);

  const std::string broccoli =
      "group,diameter_min_mm,diameter_max_mm,picks,successes,failures,success_rate_pct,height_"
      "over_12cm\n1,135,145,20,20,0,100,20\n2,145,155,10,9,1,90,10\n3,155,165,10,9,1,90,9\n4,"
      "165,175,10,8,2,80,10\n5,175,185,10,8,2,80,8\n";
  const CalibrationSet heads = with("broccoli_success_by_diameter", broccoli);
  const BroccoliCalibration& b = heads.broccoli();
  EXPECT_DOUBLE_EQ(b.groups()[0].rate(), 1.0);
  EXPECT_DOUBLE_EQ(b.groups()[0].picks, 20.0);
  EXPECT_DOUBLE_EQ(fitted<BroccoliCalibration>().groups()[0].rate(), 0.8);
}

TEST(CalibrationReport, ShowsTheTrialsFitBesideThePapers) {
  const CalibrationSet set = with("kale_grab_success_by_finger_speed", flat_speeds(90, 96));
  const nlohmann::json j = CalibrationReport::trials_json(set);
  ASSERT_EQ(j["tables"].size(), 1u);
  EXPECT_EQ(j["tables"][0]["file"], "mine.csv");
  int from_trials = 0;
  for (const auto& m : j["kale"]["marginals"]) {
    if (!m["from_trials"].get<bool>()) continue;
    ++from_trials;
    EXPECT_DOUBLE_EQ(m["measured"].get<double>(), 90.0 / 96);
    EXPECT_TRUE(m["inside"].get<bool>());
  }
  EXPECT_EQ(from_trials, 5);
  const std::string text = CalibrationReport::trials_text(set);
  EXPECT_NE(text.find("kale_grab_success_by_finger_speed <- mine.csv"), std::string::npos);
  EXPECT_NE(text.find("position     P1             80.00%   79.51%   (the paper's table: not "
                      "replaced)"),
            std::string::npos)
      << text;
}

}  // namespace
}  // namespace cropline::models
