// The scheduler against the simulator: run deterministic, every cell's traced operations
// start and end exactly where the event graph's earliest firing puts them, from the first
// cycle to the periodic regime. Also the shapes the scheduler refuses.

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include "engine/Trace.hpp"
#include "models/line/Components.hpp"
#include "scenarios/InputFile.hpp"
#include "scenarios/ScenarioLoader.hpp"
#include "scenarios/ScenarioRunner.hpp"
#include "scheduling/ScheduleBuilder.hpp"
#include "scheduling/SchedulingError.hpp"
#include "tests/scheduling/Agreement.hpp"

namespace cropline::scheduling {
namespace {

using engine::Time;

scenarios::Scenario reference(const std::string& file) {
  return scenarios::ScenarioLoader::load_file(fmt::format("{}/{}", CROPLINE_SCENARIOS_DIR, file));
}

template <class Cell>
const typename Cell::Spec& cell_of(const scenarios::Scenario& s) {
  if (const auto* spec = s.line.first<Cell>()) return *spec;
  throw std::logic_error("no such cell");
}

TEST(ScheduleBuilder, KaleReferenceCellFollowsItsGraph) {
  const Agreement a = agree(reference("kale_pipeline.toml"), 40);
  EXPECT_GT(a.compared, 40u * 6 - 7);
  // The arm alone: reach, grasp, draw out, swing, release, return.
  scenarios::Scenario s = reference("kale_pipeline.toml");
  const auto seg = models::KaleHarvester::segments_of(cell_of<models::KaleHarvester>(s));
  EXPECT_NEAR(a.cycle_time, seg.total(), 6e-9);
  EXPECT_NEAR(a.sim_steady, a.cycle_time, 1e-9);
}

TEST(ScheduleBuilder, AKaleCellWithItsBeltOnTheOtherSide) {
  // The reference cell written out and its belt moved behind the arm: the arm alone still sets
  // the cycle, its six operations with the swing and the return retimed from the joint limits
  // the preset calibrated, as the preset retimes them with its belt point there.
  const Agreement a = agree(reference("examples/kale_belt_other_side.toml"), 30);
  EXPECT_NEAR(a.sim_steady, a.cycle_time, 1e-9);
  scenarios::Scenario preset = reference("kale_pipeline.toml");
  preset.line.update_all<models::KaleHarvester>([](models::KaleHarvester::Spec& k) {
    k.belt_point = {0.0, -0.6, 0.05};
  });
  const auto seg = models::KaleHarvester::segments_of(cell_of<models::KaleHarvester>(preset));
  EXPECT_NEAR(a.cycle_time, seg.total(), 1e-9);
  const auto paper = models::KaleHarvester::segments_of(
      cell_of<models::KaleHarvester>(reference("kale_pipeline.toml")));
  EXPECT_GT(seg.swing, paper.swing + 0.5);  // the long way round
}

TEST(ScheduleBuilder, KaleWithOneToEightGrippers) {
  for (const std::size_t k : {1u, 2u, 4u, 8u}) {
    scenarios::Scenario s = reference("kale_pipeline.toml");
    s.line.update_all<models::KaleHarvester>([&](models::KaleHarvester::Spec& spec) {
      spec.grippers = k;
      spec.pipeline_index = Time::seconds(0.3 * static_cast<double>(k));  // K holes at 0.33 m/s
    });
    const auto& spec = cell_of<models::KaleHarvester>(s);
    const Agreement a = agree(s, 30);
    SCOPED_TRACE(k);
    EXPECT_GT(a.compared, 30u * 7 - 8);
    EXPECT_NEAR(a.sim_steady, a.cycle_time, 1e-9);
    // The belt takes a kale every 0.2 s, so with K kale to hand over the arm waits
    // (K - 1) x 0.2 s on it before returning. The pipeline's index follows the draw-out and
    // binds where it is longer than the arm's swing, release, hand-overs and return.
    const auto seg = models::KaleHarvester::segments_of(spec);
    const double arm = seg.total() + 0.2 * static_cast<double>(k - 1);
    const double pipe = seg.reach_in + seg.grasp + seg.draw_out + spec.pipeline_index.to_seconds();
    EXPECT_NEAR(a.cycle_time, std::max(arm, pipe), 1e-8);
  }
}

TEST(ScheduleBuilder, TwoArmsShareThePipelineAndTheBelt) {
  const scenarios::Scenario s = reference("kale_pipeline_two_arms.toml");
  const Agreement a = agree(s, 40);
  EXPECT_GE(a.compared, 40u * 13 - 2);  // index and 2 x 6 arm operations a cycle
  EXPECT_NEAR(a.sim_steady, a.cycle_time, 1e-9);
  const CellSchedule cell = ScheduleBuilder::build(s.line).front();
  EXPECT_EQ(cell.items_per_cycle(), 4u);
  // Each arm's own cycle binds: its six operations and, with two kale to hand to a belt that
  // takes one every 0.2 s, one headway; the arms hand over in turn within it.
  const auto seg = models::KaleHarvester::segments_of(cell_of<models::KaleHarvester>(s));
  EXPECT_NEAR(a.cycle_time, seg.total() + 0.2, 1e-8);
  const auto b = cell.bottleneck();
  EXPECT_NE(std::find(b.begin(), b.end(), "harvester/arm2"), b.end());
}

TEST(ScheduleBuilder, DeterministicRunsIntervalsHoldTheScheduledTimePerItem) {
  // Every replication of a deterministic run is the same, so the Student t interval has no
  // width: what holds the exact value is the fitted slope's resolution. The staggered arms
  // and grippers make cycles of 2 to 4 attempts, which the span over the attempts resolved
  // only to O(1/n) (1.9052 s against 1.906112 s for the two arms).
  for (const char* file :
       {"kale_pipeline.toml", "kale_pipeline_k2.toml", "kale_pipeline_k4.toml",
        "kale_pipeline_two_arms.toml", "broccoli_row.toml", "seedling_transplanter.toml"}) {
    SCOPED_TRACE(file);
    scenarios::Scenario s = reference(file);
    s.make_deterministic();
    s.run.replications = 2;
    const double exact = ScheduleBuilder::build(s.line).front().time_per_item();
    const auto ci = scenarios::ScenarioRunner::run(s).kpi("cycle_time_s");
    EXPECT_TRUE(ci.contains(exact)) << ci.lower() << " .. " << ci.upper() << " against " << exact;
    EXPECT_NEAR(ci.mean, exact, 1e-5);
    EXPECT_LT(ci.half_width, 2e-4);
  }
}

TEST(ScheduleBuilder, AWorkcellGivenByDurationsFollowsItsGraph) {
  // The gantry's cycle is 0.6 + 0.5 + 1.2 + 0.4 + 1.0 = 3.7 s. The tray indexes for 1.5 s
  // once the 8th seedling's transfer ends; the gantry needs 0.4 + 1.0 s for plant and return:
  // holding the next approach, the index delays it by 0.1 s every 8 seedlings (29.7 s); holding
  // only the grasp, the 0.6 s approach covers it (29.6 s). The pot conveyor's 0.8 s index
  // after every 2 plants is covered by the 3.3 s from one plant to the next.
  for (const auto& [file, cycle] :
       {std::pair{"examples/workcell_by_durations.toml", 29.7},
        std::pair{"examples/workcell_by_durations_grasp_hold.toml", 29.6}}) {
    SCOPED_TRACE(file);
    const scenarios::Scenario s = reference(file);
    const Agreement a = agree(s, 12);
    EXPECT_NEAR(a.cycle_time, cycle, 1e-9);
    EXPECT_GE(a.compared, 12u * 45 - 10);
    EXPECT_NEAR(a.sim_steady, a.cycle_time, 1e-9);
    EXPECT_EQ(ScheduleBuilder::build(s.line).front().items_per_cycle(), 8u);
  }
  // A pot conveyor of 3.5 s binds: plants 3, 5, 7 and 9 wait 3.5 - 3.3 = 0.2 s each, and the
  // tray index (holding the grasp) still does not: 29.6 + 4 x 0.2 = 30.4 s.
  scenarios::Scenario s = reference("examples/workcell_by_durations_grasp_hold.toml");
  s.line.update_all<models::Workcell>([](models::WorkcellSpec& w) {
    for (auto& op : w.operations) {
      if (op.name == "pot_index") {
        op.duration = engine::TimeDistribution::canonical(engine::Distribution::constant(3.5));
      }
    }
  });
  const Agreement a = agree(s, 12);
  EXPECT_NEAR(a.cycle_time, 30.4, 1e-9);
  EXPECT_NEAR(a.sim_steady, a.cycle_time, 1e-9);
  const auto bottleneck = ScheduleBuilder::build(s.line).front().bottleneck();
  EXPECT_NE(std::find(bottleneck.begin(), bottleneck.end(), "cell/pot_conveyor"), bottleneck.end());
}

TEST(ScheduleBuilder, AControllersPaceIsALagFromOneCycleStartToTheNext) {
  // The gantry's cycle is 0.6 + 0.5 + 1.2 + 0.4 + 1.0 = 3.7 s; the controller starts one every
  // 4 s, so the pace binds: 4 s a seedling, the gantry waiting 0.3 s. At a 3 s pace the
  // gantry's own 3.7 s binds instead.
  scenarios::Scenario s = reference("examples/paced_workcell.toml");
  const Agreement a = agree(s, 30);
  EXPECT_NEAR(a.cycle_time, 4.0, 1e-9);
  EXPECT_NEAR(a.sim_steady, a.cycle_time, 1e-9);
  EXPECT_GE(a.compared, 30u * 6 - 6);
  EXPECT_EQ(ScheduleBuilder::build(s.line).front().bottleneck(),
            (std::vector<std::string>{"cell/gantry", "cell/controller"}));
  s.line.update_all<models::Workcell>(
      [](models::WorkcellSpec& w) { w.operations[0].after[0].lag = Time::seconds(3.0); });
  const Agreement fast = agree(s, 30);
  EXPECT_NEAR(fast.cycle_time, 3.7, 1e-9);
  EXPECT_NEAR(fast.sim_steady, fast.cycle_time, 1e-9);
}

TEST(ScheduleBuilder, TwoGantriesTakeTurnsOverOneTray) {
  // A 0.5 m move at 1 m/s and 2 m/s^2 (trapezoidal) takes 0.5 / 1 + 1 / 2 = 1.0 s. Each
  // gantry's cycle is move in 1.0, pick 0.8, move out 1.0, place 0.4: 3.2 s. The tray zone is
  // held from move in to move out, 2.8 s, by each gantry in turn: 5.6 s for 2 seedlings. Without
  // the zone the gantries work side by side: 3.2 s for 2.
  scenarios::Scenario s = reference("examples/two_gantries_one_tray.toml");
  const Agreement a = agree(s, 20);
  EXPECT_NEAR(a.cycle_time, 5.6, 1e-9);
  EXPECT_NEAR(a.sim_steady, a.cycle_time, 1e-9);
  EXPECT_GE(a.compared, 20u * 8 - 4);
  s.line.update_all<models::Workcell>([](models::WorkcellSpec& w) {
    for (auto& op : w.operations) op.enters = op.leaves = std::nullopt;
  });
  const Agreement free = agree(s, 20);
  EXPECT_NEAR(free.cycle_time, 3.2, 1e-9);
  EXPECT_NEAR(free.sim_steady, free.cycle_time, 1e-9);
}

TEST(ScheduleBuilder, TwoRobotsShareOnePipelineAndOneBelt) {
  // A 0.5 m tool move at 1 m/s and 4 m/s^2 takes 0.5 / 1 + 1 / 4 = 0.75 s. Each robot: reach
  // 0.75, grasp 0.6, carry 0.75, release 0.3: 2.4 s for the two robots' two kale. The index
  // (0.8 s after both grasps) is covered by the 1.05 s of carry and release.
  const Agreement free = agree(reference("examples/two_robots_one_pipeline.toml"), 20);
  EXPECT_NEAR(free.cycle_time, 2.4, 1e-9);
  EXPECT_NEAR(free.sim_steady, free.cycle_time, 1e-9);
  // With the belt a zone held from carry to release, robot b's carry waits for robot a's
  // release, and robot a's next reach for the index after robot b's next grasp: a's carry and
  // release, b's carry and release, b's reach and grasp, the index, a's reach and grasp, back
  // to a's carry two cycles on: 1.05 + 1.05 + 1.35 + 0.8 + 1.35 = 5.6 s over 2 cycles.
  const scenarios::Scenario zoned = reference("examples/two_robots_shared_belt.toml");
  const Agreement a = agree(zoned, 20);
  EXPECT_NEAR(a.cycle_time, 2.8, 1e-9);
  EXPECT_NEAR(a.sim_steady, a.cycle_time, 1e-9);
  const CellSchedule cell = ScheduleBuilder::build(zoned.line).front();
  EXPECT_EQ(cell.critical().tokens, 2);
  EXPECT_EQ(cell.bottleneck(),
            (std::vector<std::string>{"cell/robot_b", "cell/pipeline", "cell/robot_a"}));
}

TEST(ScheduleBuilder, AHeadWhoseSlotsGraspOneAfterAnother) {
  // Approach 0.5, K grasps of 0.4 with K - 1 shifts of 0.2, carry 1.0, release of all K 0.3,
  // return 1.0: 2.6 + 0.6 K s for K plants.
  for (const std::uint32_t k : {1u, 2u, 4u}) {
    SCOPED_TRACE(k);
    scenarios::Scenario s = reference("examples/k_slot_head.toml");
    s.line.update_all<models::Workcell>([&](models::WorkcellSpec& w) {
      w.operations[1].repeat = k;
      w.operations[3].items = k;
    });
    const Agreement a = agree(s, 20);
    EXPECT_NEAR(a.cycle_time, 2.6 + 0.6 * k, 1e-9);
    EXPECT_NEAR(a.sim_steady, a.cycle_time, 1e-9);
    EXPECT_GE(a.compared, 20u * (2 * k + 3) - (2 * k + 3));
    const CellSchedule cell = ScheduleBuilder::build(s.line).front();
    EXPECT_EQ(cell.items_per_cycle(), k);
  }
}

// A straight move of d m by a tool-speed arm of 1 m/s and 2 m/s^2: trapezoidal from 0.5 m.
double straight(double d) {
  return d >= 0.5 ? d + 0.5 : 2 * std::sqrt(d / 2);
}

TEST(ScheduleBuilder, APipelineSectionWrittenAsALoop) {
  // Four holes 0.1 m apart, the belt 0.5 m from the first: at each hole a 0.5 s grasp, the
  // carry to the belt, a 0.3 s release and the return to the next hole in the order; the
  // pipeline's 1.5 s index follows the last carry and holds the next section's first grasp.
  const std::string file =
      fmt::format("{}/examples/pipeline_section_loop.toml", CROPLINE_SCENARIOS_DIR);
  const double x[] = {0.0, 0.1, 0.2, 0.3};
  for (const auto& order :
       std::vector<std::vector<int>>{{1, 2, 3, 4}, {4, 3, 2, 1}, {2, 4, 1, 3}}) {
    SCOPED_TRACE(order[0]);
    std::string text = scenarios::InputFile::read(file);
    const std::string named = "order = \"row_major\"";
    text.replace(text.find(named), named.size(),
                 fmt::format("order = [{}]", fmt::join(order, ", ")));
    const scenarios::Scenario s = scenarios::ScenarioLoader::load_string(text, file);
    double cycle = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      const double here = x[order[k] - 1], next = x[order[(k + 1) % 4] - 1];
      cycle += 0.5 + straight(0.5 - here) + 0.3 + straight(0.5 - next);
    }
    // After the last carry the robot releases and returns; the index may outlast them.
    const double tail = 0.3 + straight(0.5 - x[order[0] - 1]);
    cycle += std::max(0.0, 1.5 - tail);
    const Agreement a = agree(s, 20);
    EXPECT_NEAR(a.cycle_time, cycle, 1e-9);
    EXPECT_NEAR(a.sim_steady, cycle, 1e-9);
    EXPECT_GE(a.compared, 20u * 17 - 17);
  }
  // The file's own order, row by row: 9.803 s of work and a 0.2 s wait for the index.
  EXPECT_NEAR(ScheduleBuilder::build(reference("examples/pipeline_section_loop.toml").line)
                  .front()
                  .cycle_time(),
              2 * (1 + std::sqrt(0.8) + std::sqrt(0.6) + std::sqrt(0.4)) + 3.2 + 0.2, 1e-9);
}

TEST(ScheduleBuilder, AGantryOverATrayGridInAPickingOrder) {
  // A 2 x 3 tray, columns 0.1 m apart in x and rows 0.1 m apart in y, and a drop 0.5 m along x
  // from the first column: each move's slowest axis is x (the axes move together, 1 m/s and
  // 2 m/s^2), so carries take 0.5, 0.4, 0.3 m of x in each row and the returns the same
  // distances again (every move starts or ends at the drop), whatever the order: twice each
  // of 0.5, 0.4 and 0.3 m out and back; picks 0.4 s, places 0.3 s.
  const std::string toml = R"(
[scenario]
name = "tray grid"
[run]
horizon = "1 h"
[[component]]
type = "source"
name = "trays"
saturated = true
[[component]]
type = "workcell"
name = "cell"
[[component.resource]]
name = "gantry"
kind = "gantry"
speed = "1 m/s"
acceleration = "2 m/s^2"
travel = ["0.6 m", "0.2 m", "0.1 m"]
[[component.pattern]]
name = "tray"
kind = "grid"
origin = ["0 m", "0 m", "0 m"]
rows = 2
columns = 3
column_step = ["0.1 m", "0 m", "0 m"]
row_step = ["0 m", "0.1 m", "0 m"]
[[component.place]]
name = "drop"
at = ["0.5 m", "0 m", "0 m"]
[[component.loop]]
over = "tray"
order = "ORDER"
operations = ["pick", "carry", "place", "back"]
[[component.operation]]
name = "pick"
by = "gantry"
duration = "0.4 s"
takes = true
[[component.operation]]
name = "carry"
by = "gantry"
move = ["tray", "drop"]
[[component.operation]]
name = "place"
by = "gantry"
duration = "0.3 s"
delivers = true
[[component.operation]]
name = "back"
by = "gantry"
move = ["drop", "tray+1"]
[[component]]
type = "sink"
name = "out"
[[transfer]]
from = "trays"
to = "cell"
[[transfer]]
from = "cell"
to = "out"
)";
  const double cycle = 4 * (straight(0.5) + straight(0.4) + straight(0.3)) + 6 * 0.7;
  for (const std::string order : {"row_major", "serpentine", "column_major"}) {
    SCOPED_TRACE(order);
    std::string text = toml;
    text.replace(text.find("ORDER"), 5, order);
    const scenarios::Scenario s = scenarios::ScenarioLoader::load_string(text, "tray.toml");
    const Agreement a = agree(s, 20);
    EXPECT_EQ(ScheduleBuilder::build(s.line).front().items_per_cycle(), 6u);
    EXPECT_NEAR(a.cycle_time, cycle, 1e-9);
    EXPECT_NEAR(a.sim_steady, cycle, 1e-9);
  }
}

TEST(ScheduleBuilder, TheBroccoliPickerDescribedHasThePickersCycle) {
  // Table 4 at 3.4 m/s: 2.27 + 2.02 + 7.08 = 11.37 s, the preset's description and the one
  // written out alike. With a two-gripper head, a second clamp and cut after a 0.5 s shift, both
  // released together: 2.27 + 2 x 2.02 + 0.5 + 7.08 = 13.89 s for two heads.
  const double picker =
      ScheduleBuilder::build(reference("broccoli_row.toml").line).front().cycle_time();
  const Agreement described = agree(reference("examples/broccoli_row_described.toml"), 20);
  EXPECT_NEAR(described.cycle_time, picker, 1e-9);
  EXPECT_NEAR(described.cycle_time, 11.37, 1e-9);
  EXPECT_NEAR(described.sim_steady, described.cycle_time, 1e-9);
  const Agreement two = agree(reference("examples/broccoli_two_gripper_head.toml"), 20);
  EXPECT_NEAR(two.cycle_time, 13.89, 1e-9);
  EXPECT_NEAR(two.sim_steady, two.cycle_time, 1e-9);
}

TEST(ScheduleBuilder, AWorkcellWithARandomDurationIsSimulatedNotScheduled) {
  scenarios::Scenario s = reference("examples/workcell_by_durations.toml");
  s.line.update_all<models::Workcell>([](models::WorkcellSpec& w) {
    w.operations[2].duration =
        engine::TimeDistribution::canonical(engine::Distribution::uniform(1.0, 1.4));
  });
  try {
    (void)ScheduleBuilder::build(s.line);
    FAIL();
  } catch (const SchedulingError& e) {
    EXPECT_STREQ(e.what(),
                 "workcell 'cell': operation 'transfer' has a random duration (uniform(1, 1.4)): "
                 "the scheduler needs fixed durations; simulate the cell, or give the operation "
                 "a constant");
  }
}

TEST(ScheduleBuilder, SlowPipelineBecomesTheBottleneck) {
  scenarios::Scenario s = reference("kale_pipeline_two_arms.toml");
  s.line.update_all<models::KaleHarvester>(
      [](models::KaleHarvester::Spec& k) { k.pipeline_index = Time::seconds(6.0); });
  const CellSchedule cell = ScheduleBuilder::build(s.line).front();
  const auto seg = models::KaleHarvester::segments_of(cell_of<models::KaleHarvester>(s));
  // Index, then reach in, grasp and draw out again: nothing of the arms' way back matters.
  EXPECT_NEAR(cell.cycle_time(), 6.0 + seg.reach_in + seg.grasp + seg.draw_out, 1e-8);
  const auto b = cell.bottleneck();
  EXPECT_NE(std::find(b.begin(), b.end(), "harvester/pipeline"), b.end());
  const Agreement a = agree(s, 30);
  EXPECT_NEAR(a.sim_steady, a.cycle_time, 1e-9);
}

TEST(ScheduleBuilder, BroccoliReferenceCell) {
  const Agreement a = agree(reference("broccoli_row.toml"), 50);
  EXPECT_NEAR(a.cycle_time, 11.37, 1e-9);  // Table 4 at 3.4 m/s
  EXPECT_EQ(a.compared, 50u * 3 - 1);      // the last release ends at the horizon
  EXPECT_NEAR(a.sim_steady, 11.37, 1e-9);
}

TEST(ScheduleBuilder, SeedlingCellPacedAtFifteenPerMinute) {
  const Agreement a = agree(reference("seedling_transplanter.toml"), 4);
  EXPECT_NEAR(a.cycle_time, 40 * 4.0, 1e-9);  // 40 seedlings, 5 tray rows of 8, 8 pot rows
  EXPECT_GT(a.compared, 3u * 40 * 4);
}

TEST(ScheduleBuilder, SeedlingCellWhereTheConveyorsBind) {
  // At 25 plants/min (2.4 s) the gantry still fits a seedling, but a 3 s tray index after each
  // row of 8 and a 2.5 s pot index after each row of 5 no longer hide behind its moves.
  using Order = models::SeedlingTransplanter::PickingOrder;
  for (const Order order : {Order::row_major, Order::serpentine, Order::optimized}) {
    scenarios::Scenario s = reference("seedling_transplanter.toml");
    s.line.update_all<models::SeedlingTransplanter>([&](models::SeedlingTransplanter::Spec& spec) {
      spec.crop.frequency = engine::units::per_min(25);
      spec.crop.allow_extrapolation = true;
      spec.tray_index = Time::seconds(3.0);
      spec.pot_index = Time::seconds(2.5);
      spec.picking_order = order;
    });
    const auto& spec = cell_of<models::SeedlingTransplanter>(s);
    SCOPED_TRACE(models::SeedlingTransplanter::order_name(order));
    const Agreement a = agree(s, 5);
    const auto plan = models::SeedlingTransplanter::picking_plan(spec);
    EXPECT_GT(a.cycle_time, 2.4 * static_cast<double>(plan.size()) + 0.1);
    EXPECT_GT(a.compared, 4u * 4 * plan.size());
    EXPECT_NEAR(a.sim_steady, a.cycle_time, 1e-9);
  }
}

TEST(ScheduleBuilder, ABeltThatWouldFillHoldsTheCellBack) {
  // Eight kale handed over at once to a belt of five places that takes one every 0.2 s: the
  // cell's own graph, which does not count the belt's places, would have six aboard at a time,
  // so the whole line's graph, which does, schedules it, and the deterministic run follows it.
  scenarios::Scenario s = reference("kale_pipeline.toml");
  s.line.update_all<models::KaleHarvester>([](models::KaleHarvester::Spec& k) { k.grippers = 8; });
  const double roomy = ScheduleBuilder::build(s.line).front().cycle_time();
  s.line.update_all<models::Conveyor>(
      [](models::Conveyor::Spec& belt) { belt.length = engine::units::m(0.5); });  // 5 kale
  const CellSchedule line = ScheduleBuilder::build(s.line).front();
  EXPECT_EQ(line.kind(), "line");
  EXPECT_EQ(line.items_per_cycle(), 8u);
  // The belt lets a kale off its end as the sixth comes on, each 0.2 s after the last: five
  // places are just enough, and the cycle is the roomy belt's.
  EXPECT_NEAR(line.cycle_time(), roomy, 1e-9);
  const Agreement a = agree(s, 30);
  EXPECT_GT(a.compared, 30u * 7 - 7);
  EXPECT_NEAR(a.sim_steady, line.cycle_time(), 1e-9);
}

}  // namespace
}  // namespace cropline::scheduling
