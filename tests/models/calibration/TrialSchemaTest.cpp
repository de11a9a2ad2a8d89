#include <string>

#include <gtest/gtest.h>

#include "models/calibration/CsvError.hpp"
#include "models/calibration/CsvTable.hpp"
#include "models/calibration/EmbeddedData.hpp"
#include "models/calibration/TrialSchema.hpp"

namespace cropline::models {
namespace {

const char* const kSpeedHeader = "finger_speed_deg_s,success_rate_pct,trials,successes\n";
const char* const kSpeedRows =
    "20,92.71,96,89\n40,98.96,96,95\n60,96.88,96,93\n80,94.79,96,91\n100,95.83,96,92\n";

struct Where {
  std::size_t line, column;
  std::string message;
};

// The error a table gives as the named paper table's replacement.
Where problem(const std::string& table, const std::string& text) {
  try {
    TrialSchema::check(table, CsvTable(text, "mine.csv"));
  } catch (const CsvError& e) {
    return {e.line(), e.column(), e.what()};
  }
  return {0, 0, "accepted"};
}

void expect(const Where& got, std::size_t line, std::size_t column, const std::string& message) {
  EXPECT_EQ(got.line, line) << got.message;
  EXPECT_EQ(got.column, column) << got.message;
  EXPECT_EQ(got.message, message);
}

TEST(TrialSchema, ThePapersOwnTablesFollowTheirSchemas) {
  ASSERT_EQ(TrialSchema::tables().size(), 6u);
  for (const std::string& t : TrialSchema::tables()) {
    EXPECT_NO_THROW(TrialSchema::check(t, CsvTable(EmbeddedData::file(t + ".csv"), t))) << t;
  }
  EXPECT_FALSE(TrialSchema::replaceable("broccoli_cycle_time_by_arm_speed"));
}

TEST(TrialSchema, AColumnOutOfPlaceIsNamedAtTheHeader) {
  expect(problem("kale_grab_success_by_finger_speed",
                 std::string("# mine\nfinger_speed_deg_s,success_rate,trials,successes\n") +
                     kSpeedRows),
         2, 20,
         "expected the columns of models/data/kale_grab_success_by_finger_speed.csv, in its "
         "order: finger_speed_deg_s,success_rate_pct,trials,successes; column 2 is "
         "'success_rate'");
}

TEST(TrialSchema, RowsKeepThePapersLevels) {
  expect(problem("kale_grab_success_by_finger_speed",
                 std::string(kSpeedHeader) +
                     "20,92.71,96,89\n30,98.96,96,95\n60,96.88,96,93\n80,94.79,96,91\n100,95.83,"
                     "96,92\n"),
         3, 1,
         "expected finger_speed_deg_s '40' in row 2, as in the paper's table (rows keep the "
         "paper's levels and order), found '30'");
  // 20.0 is the level 20.
  expect(problem("kale_grab_success_by_finger_speed",
                 std::string(kSpeedHeader) +
                     "20.0,92.71,96,89\n40,98.96,96,95\n60,96.88,96,93\n80,94.79,96,91\n100,"
                     "95.83,96,92\n"),
         0, 0, "accepted");
  expect(problem("kale_grab_success_by_finger_speed",
                 std::string(kSpeedHeader) + "20,92.71,96,89\n40,98.96,96,95\n"),
         3, 1,
         "expected 5 rows, one for each row of the paper's table (the same levels, repeated on "
         "your machine), found 2");
}

TEST(TrialSchema, CountsAreWholeAndInsideTheirTotals) {
  expect(problem("kale_grab_success_by_finger_speed",
                 std::string(kSpeedHeader) +
                     "20,92.71,96,89\n40,98.96,96,95\n60,96.88,96,93\n80,101.04,96,97\n100,95.83,"
                     "96,92\n"),
         5, 14, "'successes' must be a whole number from 0 to 96 (the trials), found '97'");
  expect(problem("kale_grab_success_by_finger_speed",
                 std::string(kSpeedHeader) +
                     "20,92.71,96.5,89\n40,98.96,96,95\n60,96.88,96,93\n80,94.79,96,91\n100,"
                     "95.83,96,92\n"),
         2, 10, "'trials' must be a whole number from 1 to 1000000, found '96.5'");
  expect(problem("kale_grab_success_by_position",
                 "position,success_rate_pct,successes_if_60\nP1,80,48\nP2,85,51\nP3,85,51\n"
                 "P4,95,57\nP5,90,54\nP6,95,57\nP7,90,54\nP8,101.67,61\n"),
         9, 11,
         "'successes_if_60' must be a whole number from 0 to 60 (the paper's grabs a level), "
         "found '61'");
  expect(problem("broccoli_success_by_diameter",
                 "group,diameter_min_mm,diameter_max_mm,picks,successes,failures,success_rate_"
                 "pct,height_over_12cm\n1,135,145,10,8,3,80,9\n2,145,155,10,9,1,90,10\n3,155,"
                 "165,10,9,1,90,9\n4,165,175,10,8,2,80,10\n5,175,185,10,8,2,80,8\n"),
         2, 16, "'failures' must be a whole number from 2 to 2 (picks less successes), found '3'");
  expect(problem("seedling_transplant_performance",
                 "tray_cells,crop,fed,pickup_failures,soil_lump_breakage,seedling_damage,"
                 "discharge_failures,success_ratio_pct\n128,tomato,20,12,9,3,5,0\n128,"
                 "cucumber,640,11,6,16,7,93.75\n128,pepper,640,8,7,13,3,95.16\n72,tomato,360,"
                 "7,5,7,3,93.89\n72,cucumber,360,4,7,12,4,92.50\n72,pepper,360,8,6,10,6,"
                 "91.67\n"),
         2, 18,
         "'soil_lump_breakage' must be a whole number from 0 to 8 (the seedlings fed less the "
         "failures before it in the row), found '9'");
}

TEST(TrialSchema, PrintedRatesAgreeWithTheCounts) {
  expect(problem("kale_grab_success_by_finger_speed",
                 std::string(kSpeedHeader) +
                     "20,95,96,89\n40,98.96,96,95\n60,96.88,96,93\n80,94.79,96,91\n100,95.83,96,"
                     "92\n"),
         2, 4, "'success_rate_pct' is 95 but 89 successes of 96 give 92.71 %");
  // Rounded to one decimal is close enough (0.1 percentage points).
  expect(problem("kale_grab_success_by_finger_speed",
                 std::string(kSpeedHeader) +
                     "20,92.7,96,89\n40,99,96,95\n60,96.9,96,93\n80,94.8,96,91\n100,95.8,96,92\n"),
         0, 0, "accepted");
  expect(problem("seedling_orthogonal_L9",
                 "test,frequency_per_min,grasp_force_n,penetration_depth_mm,integrity_rate_pct\n"
                 "1,15,0.9,30,190.79\n2,15,1.2,35,93.63\n3,15,1.5,40,92.11\n4,20,0.9,35,"
                 "90.57\n5,20,1.2,40,90.24\n6,20,1.5,30,88.36\n7,25,0.9,40,88.75\n8,25,1.2,30,"
                 "88.46\n9,25,1.5,35,89.21\n"),
         2, 13,
         "'integrity_rate_pct' must be a percentage above 0 and at most 100, found '190.79'");
}

TEST(CsvTable, ProblemsCarryLineAndColumn) {
  expect(problem("kale_grab_success_by_finger_speed", std::string(kSpeedHeader) + "20,92.71,96\n"),
         2, 12, "expected 4 fields, found 3");
  expect(problem("kale_grab_success_by_finger_speed",
                 std::string(kSpeedHeader) +
                     "20,92.71,ninety,89\n40,98.96,96,95\n60,96.88,96,93\n80,94.79,96,91\n100,"
                     "95.83,96,92\n"),
         2, 10, "column 'trials' holds 'ninety', not a number");
  expect(problem("kale_grab_success_by_finger_speed",
                 std::string(kSpeedHeader) + "20,\"92.71\",96,89\n"),
         2, 4, "quoted fields are not read: write each field bare, without commas in it");
  expect(problem("kale_grab_success_by_finger_speed", "# only a comment\n"), 1, 1,
         "no header line naming the columns");
  // A spreadsheet's byte-order mark is not part of the first column's name.
  expect(problem("kale_grab_success_by_finger_speed",
                 std::string("\xEF\xBB\xBF") + kSpeedHeader + kSpeedRows),
         0, 0, "accepted");
}

}  // namespace
}  // namespace cropline::models
