#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "models/calibration/CsvTable.hpp"

namespace cropline::models {

// What a table of the user's own trials must hold to stand in for one of the papers' outcome
// tables: the paper's columns in the paper's order, the paper's rows (the same levels of the
// same factors: the experiment repeated on the user's machine), counts that are whole and
// inside their totals, and printed rates that agree with the counts (to 0.1 percentage points).
// The machines' time tables are not replaceable: a user's own times are given as the
// equipment's, in the scenario.
class TrialSchema {
 public:
  // The tables a scenario may replace, by file name without ".csv".
  static const std::vector<std::string>& tables();
  static bool replaceable(std::string_view table);
  // Throws CsvError at the first place `user` departs from the schema of `table`.
  static void check(std::string_view table, const CsvTable& user);
};

}  // namespace cropline::models
