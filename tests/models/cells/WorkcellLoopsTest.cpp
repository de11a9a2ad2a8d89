// Loops over patterns written out: the picking orders, each iteration's moves to its point,
// and the waits and holds inside, into and out of a loop.

#include <cmath>

#include <gtest/gtest.h>

#include "models/cells/WorkcellLoops.hpp"
#include "models/cells/WorkcellPlan.hpp"

namespace cropline::models {
namespace {

using Order = std::vector<std::size_t>;

TEST(WorkcellLoops, PickingOrdersOverAGrid) {
  // A 2 x 3 grid, numbered row by row: 0 1 2 / 3 4 5.
  EXPECT_EQ(WorkcellLoops::order_of("row_major", 2, 3), (Order{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(WorkcellLoops::order_of("column_major", 2, 3), (Order{0, 3, 1, 4, 2, 5}));
  EXPECT_EQ(WorkcellLoops::order_of("serpentine", 2, 3), (Order{0, 1, 2, 5, 4, 3}));
  EXPECT_EQ(WorkcellLoops::order_of("serpentine", 1, 4), (Order{0, 1, 2, 3}));
}

WorkcellSpec::Operation op(std::string name, std::size_t resource, double seconds) {
  WorkcellSpec::Operation o;
  o.name = std::move(name);
  o.resource = resource;
  o.duration = engine::TimeDistribution::canonical(engine::Distribution::constant(seconds));
  return o;
}

// A gantry over a 2 x 3 tray (points 0.1 m apart in x, rows 0.2 m apart in y) and a drop
// place; the tray conveyor indexes after each row. Moves take their straight distance in
// seconds (a mover of 1 m/s with no acceleration), so each is worked out by hand below.
struct Tray {
  WorkcellSpec spec;
  WorkcellLoops loops;
  std::vector<std::vector<std::size_t>> holds;
};

Tray tray(const std::string& order) {
  Tray t;
  WorkcellSpec& s = t.spec;
  s.name = "cell";
  s.resources = {"gantry", "tray"};
  s.places.push_back({"drop", {0.5, 0, 0}});
  WorkcellLoops::Pattern p;
  p.name = "tray";
  p.first_place = 1;
  p.rows = 2;
  p.columns = 3;
  for (std::size_t r = 0; r < 2; ++r) {
    for (std::size_t c = 0; c < 3; ++c) {
      s.places.push_back(
          {"tray[" + std::to_string(r * 3 + c + 1) + "]", {0.1 * double(c), 0.2 * double(r), 0}});
    }
  }
  t.loops.patterns.push_back(p);
  s.operations = {op("grasp", 0, 0.5), op("carry", 0, 0), op("place", 0, 0.3), op("return", 0, 0),
                  op("index", 1, 1.0)};
  s.operations[0].takes = true;
  s.operations[2].delivers = true;
  s.operations[4].every = 3;  // every row of the loop
  t.loops.loops.push_back({0, WorkcellLoops::order_of(order, 2, 3), {0, 1, 2, 3, 4}});
  using End = WorkcellLoops::End;
  t.loops.moves = {{1, {End{0, true, false}, End{0, false, false}}},
                   {3, {End{0, false, false}, End{0, true, true}}}};
  s.operations[4].after.push_back({1, 0});  // the index after this iteration's carry
  t.holds.resize(5);
  t.holds[4] = {0};  // and it holds the next grasp
  return t;
}

double distance(const WorkcellSpec& s, std::size_t a, std::size_t b) {
  double d = 0;
  for (std::size_t k = 0; k < 3; ++k) d += std::pow(s.places[a].at[k] - s.places[b].at[k], 2);
  return std::sqrt(d);
}

TEST(WorkcellLoops, EachIterationMovesToItsPoint) {
  const Tray t = tray("serpentine");
  const auto mover = [&](std::size_t, std::size_t a, std::size_t b) {
    return distance(t.spec, a, b);
  };
  const WorkcellSpec w = t.loops.expand(t.spec, t.holds, mover);
  // Six iterations of grasp, carry, place, return, and the index after the 3rd and 6th.
  ASSERT_EQ(w.operations.size(), 6u * 4 + 2);
  EXPECT_EQ(w.operations[0].name, "grasp 1");
  EXPECT_EQ(w.operations[11].name, "return 3");
  EXPECT_EQ(w.operations[12].name, "index 3");
  EXPECT_EQ(w.operations[25].name, "index 6");
  // Serpentine: tray[1], [2], [3], then the second row back, [6], [5], [4]; place k + 1 is
  // tray point k. Iteration 4 carries from tray[6] at (0.2, 0.2) to the drop at (0.5, 0):
  // sqrt(0.09 + 0.04) s; its return goes to tray[5] at (0.1, 0.2): sqrt(0.16 + 0.04) s.
  const auto& carry4 = w.operations[13 + 1];
  EXPECT_EQ(carry4.name, "carry 4");
  EXPECT_EQ(w.places[(*carry4.move)[0]].name, "tray[6]");
  EXPECT_NEAR(carry4.duration.canonical().mean(), std::sqrt(0.13), 1e-12);
  const auto& return4 = w.operations[13 + 3];
  EXPECT_EQ(w.places[(*return4.move)[1]].name, "tray[5]");
  EXPECT_NEAR(return4.duration.canonical().mean(), std::sqrt(0.2), 1e-12);
  // The last return goes to the next pass's first point, tray[1] at the origin: 0.5 s.
  const auto& return6 = w.operations[25 - 1];
  EXPECT_EQ(return6.name, "return 6");
  EXPECT_EQ(w.places[(*return6.move)[1]].name, "tray[1]");
  EXPECT_NEAR(return6.duration.canonical().mean(), 0.5, 1e-12);
}

TEST(WorkcellLoops, WaitsAndHoldsFollowTheIterations) {
  const Tray t = tray("row_major");
  const auto mover = [](std::size_t, std::size_t, std::size_t) { return 0.25; };
  const WorkcellSpec w = t.loops.expand(t.spec, t.holds, mover);
  // The index after row 1 waits for carry 3 of this pass and holds grasp 4; the one after
  // row 2 waits for carry 6 and holds the next pass's grasp 1.
  const auto& index3 = w.operations[12];
  ASSERT_EQ(index3.after.size(), 1u);
  EXPECT_EQ(w.operations[index3.after[0].operation].name, "carry 3");
  EXPECT_EQ(index3.after[0].cycles_back, 0u);
  const auto& grasp4 = w.operations[13];
  ASSERT_EQ(grasp4.after.size(), 1u);
  EXPECT_EQ(w.operations[grasp4.after[0].operation].name, "index 3");
  EXPECT_EQ(grasp4.after[0].cycles_back, 0u);
  const auto& grasp1 = w.operations[0];
  ASSERT_EQ(grasp1.after.size(), 1u);
  EXPECT_EQ(w.operations[grasp1.after[0].operation].name, "index 6");
  EXPECT_EQ(grasp1.after[0].cycles_back, 1u);
  // The plan of the written-out cell: one cycle of six items.
  const WorkcellPlan plan(w);
  EXPECT_EQ(plan.items(), 6u);
  EXPECT_EQ(plan.cycles(), 1u);
}

TEST(WorkcellLoops, AnOperationOutsideSeesTheLoopsLastRun) {
  Tray t = tray("row_major");
  // The index out of the loop, once a pass, after "carry": the last carry of the pass.
  t.loops.loops[0].operations = {0, 1, 2, 3};
  t.spec.operations[4].every = 1;
  const WorkcellSpec w =
      t.loops.expand(t.spec, t.holds, [](std::size_t, std::size_t, std::size_t) { return 0.1; });
  ASSERT_EQ(w.operations.size(), 6u * 4 + 1);
  const auto& index = w.operations.back();
  EXPECT_EQ(index.name, "index");
  ASSERT_EQ(index.after.size(), 1u);
  EXPECT_EQ(w.operations[index.after[0].operation].name, "carry 6");
  // It holds only the first grasp of the next pass.
  std::size_t held = 0;
  for (const auto& o : w.operations) {
    for (const auto& a : o.after) held += w.operations[a.operation].name == "index" ? 1 : 0;
  }
  EXPECT_EQ(held, 1u);
  EXPECT_EQ(w.operations[0].after.size(), 1u);
}

TEST(WorkcellLoops, AMoveThatCannotBeMadeNamesItsIteration) {
  const Tray t = tray("row_major");
  const auto mover = [&](std::size_t, std::size_t a, std::size_t b) {
    if (t.spec.places[b].name == "tray[5]") throw std::invalid_argument("out of reach");
    return distance(t.spec, a, b);
  };
  try {
    (void)t.loops.expand(t.spec, t.holds, mover);
    FAIL() << "a move out of reach went unnoticed";
  } catch (const WorkcellLoops::Error& e) {
    EXPECT_STREQ(e.what(), "operation 'return 4' from 'drop' to 'tray[5]': out of reach");
    EXPECT_EQ(e.loop, 0u);
    EXPECT_EQ(e.operation, 3u);
  }
}

}  // namespace
}  // namespace cropline::models
