#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/ConfidenceInterval.hpp"
#include "scenarios/RunSummary.hpp"

namespace cropline::scenarios {
namespace {

engine::ConfidenceInterval share(double mean, double half_width) {
  engine::ConfidenceInterval ci;
  ci.mean = mean;
  ci.half_width = half_width;
  ci.n = 5;
  return ci.within(0, 1);
}

// Busy and starved as given, the other three states none of the time.
RunSummary::Machine machine(std::string name, double busy, double half_width) {
  RunSummary::Machine m{std::move(name), {}};
  m.states.push_back({"busy", share(busy, half_width), std::nullopt});
  m.states.push_back({"blocked", share(0, 0), std::nullopt});
  m.states.push_back({"starved", share(1 - busy, half_width), std::nullopt});
  m.states.push_back({"failed", share(0, 0), std::nullopt});
  m.states.push_back({"idle", share(0, 0), std::nullopt});
  return m;
}

// A cell's parts have names longer than the first column, and a share near 1 with a wide
// interval is written with its clipped ends: both once pushed the columns out of line.
TEST(RunSummary, MachineColumnsFitTheirWidestEntries) {
  RunSummary r;
  r.scenario = "line";
  r.machines.push_back(machine("workcell", 0.516, 0));
  r.machines.push_back(machine("workcell/tray conveyor", 0.031, 0));
  r.machines.push_back(machine("press", 0.95, 0.09));
  const std::string table = r.to_table();
  const std::string expected =
      "\n"
      "  machine                                busy           blocked           starved"
      "            failed              idle\n"
      "  workcell                      51.6 +- 0.0 %      0.0 +- 0.0 %     48.4 +- 0.0 %"
      "      0.0 +- 0.0 %      0.0 +- 0.0 %\n"
      "  workcell/tray conveyor         3.1 +- 0.0 %      0.0 +- 0.0 %     96.9 +- 0.0 %"
      "      0.0 +- 0.0 %      0.0 +- 0.0 %\n"
      "  press                  95.0 [86.0, 100.0] %      0.0 +- 0.0 % 5.0 [0.0, 14.0] %"
      "      0.0 +- 0.0 %      0.0 +- 0.0 %\n";
  ASSERT_GE(table.size(), expected.size());
  EXPECT_EQ(table.substr(table.size() - expected.size()), expected);
}

// A KPI named after a user's sink can be longer than the column of names; the means stay in
// one column, whether an interval is given by its half-width or by its clipped ends.
TEST(RunSummary, KpiMeansStayInOneColumn) {
  RunSummary r;
  r.scenario = "line";
  engine::ConfidenceInterval ci;
  ci.mean = 12.5;
  ci.half_width = 0.25;
  ci.n = 5;
  r.kpis.push_back({"throughput_per_h", ci, std::nullopt});
  r.kpis.push_back({"items.packed_boxes_from_the_second_line", ci, std::nullopt});
  r.kpis.push_back({"failures.not_grasped", share(0.0007, 0.0029), std::nullopt});
  const std::string table = r.to_table();
  EXPECT_NE(
      table.find("  throughput_per_h                                12.5000 +- 0.2500\n"
                 "  items.packed_boxes_from_the_second_line         12.5000 +- 0.2500\n"
                 "  failures.not_grasped                             0.0007 [0.0000, 0.0036]\n"),
      std::string::npos)
      << table;
}

// The first line says what was run: how many runs, each over which window, from which seed.
TEST(RunSummary, TheHeaderNamesEachRunsWindow) {
  RunSummary r;
  r.scenario = "line";
  r.replications = 3;
  r.seed = 7;
  r.window = "8 h after a warm-up of 5 min";
  EXPECT_EQ(r.to_table().substr(0, r.to_table().find('\n')),
            "line: 3 replications, each 8 h after a warm-up of 5 min, seed 7, 95 % confidence "
            "intervals");
  r.replications = 20;
  r.outer_draws = 10;
  EXPECT_EQ(r.to_table().substr(0, r.to_table().find('\n')),
            "line: 20 runs, each 8 h after a warm-up of 5 min, 2 at each of 10 posterior draws of "
            "the calibrated parameters, seed 7");
}

}  // namespace
}  // namespace cropline::scenarios
