// Whole deterministic lines as one event graph: cycle times worked out by hand, the
// simulator's deterministic run following the graph's earliest firing operation by operation,
// and the lines the scheduler refuses, with their reasons.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "models/line/Components.hpp"
#include "scenarios/ScenarioLoader.hpp"
#include "scheduling/ScheduleBuilder.hpp"
#include "scheduling/SchedulingError.hpp"
#include "tests/scheduling/Agreement.hpp"

namespace cropline::scheduling {
namespace {

using engine::Time;

scenarios::Scenario example(const std::string& file) {
  return scenarios::ScenarioLoader::load_file(
      fmt::format("{}/examples/{}", CROPLINE_SCENARIOS_DIR, file));
}

scenarios::Scenario from_text(const std::string& toml) {
  return scenarios::ScenarioLoader::load_string(toml, "line.toml");
}

std::string refusal(const scenarios::Scenario& s) {
  try {
    (void)ScheduleBuilder::build(s.line);
  } catch (const SchedulingError& e) {
    return e.what();
  }
  return "no error";
}

// source -> NAME ... -> sink, each component given by its TOML body.
using Parts = std::vector<std::pair<std::string, std::string>>;
std::string chain(const Parts& parts) {
  std::string out = "[scenario]\nname = \"line\"\n[run]\nhorizon = \"1 h\"\n";
  std::string last;
  std::string transfers;
  for (const auto& [name, body] : parts) {
    out += fmt::format("[[component]]\nname = \"{}\"\n{}\n", name, body);
    if (!last.empty())
      transfers += fmt::format("[[transfer]]\nfrom = \"{}\"\nto = \"{}\"\n", last, name);
    last = name;
  }
  return out + transfers;
}

TEST(WholeLine, APickingHeadHandsOverIntoABinBeforeAPacker) {
  // The head picks (5 s) and places (3 s) four plants, then hands them over one by one; the
  // packer takes one every 1.8 s. A bin of B places takes B plants beyond the one the packer
  // takes at once, and each further plant waits 1.8 s for the packer to take the one before:
  // 8 + (3 - B) x 1.8 s a cycle of four plants, until B = 3.
  for (const auto& [places, cycle] :
       std::vector<std::pair<std::size_t, double>>{{1, 11.6}, {2, 9.8}, {3, 8.0}, {5, 8.0}}) {
    SCOPED_TRACE(places);
    scenarios::Scenario s = example("cell_to_packer.toml");
    s.line.update_all<models::Buffer>([&](models::Buffer::Spec& b) { b.capacity = places; });
    const CellSchedule line = ScheduleBuilder::build(s.line).front();
    EXPECT_EQ(line.kind(), "line");
    EXPECT_EQ(line.cell(), "plants -> picker -> bin -> packer -> packed");
    EXPECT_EQ(line.items_per_cycle(), 4u);
    EXPECT_NEAR(line.cycle_time(), cycle, 1e-9);
    const std::vector<std::string> held{"picker/head", "packer", "bin"};
    const std::vector<std::string> alone{"picker/head"};
    EXPECT_EQ(line.bottleneck(), places < 3 ? held : alone);
    const Agreement a = agree(s, 30);
    EXPECT_GT(a.compared, 30u * (2 + 4) - 6);  // pick, place and four packings a cycle
    EXPECT_NEAR(a.sim_steady, cycle, 1e-9);
  }
}

TEST(WholeLine, TheTransplanterFeedsItsWateringStation) {
  // The seedling preset at 20 plants a minute (3 s a seedling, the controller's pace) into a
  // buffer before a 2 s watering station: the transplanter sets the pace. Watering 3.5 s a
  // pot binds instead, and the ten-pot buffer cannot help: 3.5 s a seedling.
  scenarios::Scenario s = example("transplanter_to_watering.toml");
  const CellSchedule paced = ScheduleBuilder::build(s.line).front();
  EXPECT_EQ(paced.items_per_cycle(), 40u);
  EXPECT_NEAR(paced.time_per_item(), 3.0, 1e-9);
  EXPECT_EQ(paced.bottleneck(), std::vector<std::string>{"workcell/controller"});
  Agreement a = agree(s, 6);
  EXPECT_GT(a.compared, 6u * 40 * 5);
  EXPECT_NEAR(a.sim_steady, 120.0, 1e-9);

  s.line.update_all<models::Station>([](models::Station::Spec& w) {
    w.process_time = engine::TimeDistribution::canonical(engine::Distribution::constant(3.5));
  });
  const CellSchedule slow = ScheduleBuilder::build(s.line).front();
  EXPECT_NEAR(slow.time_per_item(), 3.5, 1e-9);
  EXPECT_EQ(slow.bottleneck(), std::vector<std::string>{"watering"});
  a = agree(s, 6);
  EXPECT_NEAR(a.sim_steady, 140.0, 1e-9);
}

constexpr const char* kBelt = R"(type = "conveyor"
kind = "{}"
length = "1 m"
pitch = "0.25 m"
speed = "0.25 m/s")";

// A source every `interarrival`, a 2 s washer, a belt (four places, 1 s apart, 4 s long) and a
// packer of two servers, 4.4 s each.
scenarios::Scenario stations_and_belt(const std::string& interarrival, const std::string& kind) {
  return from_text(
      chain({{"feed", fmt::format("type = \"source\"\ninterarrival = \"{}\"", interarrival)},
             {"wash", "type = \"station\"\nprocess_time = \"2 s\""},
             {"belt", fmt::format(fmt::runtime(kBelt), kind)},
             {"pack", "type = \"station\"\nprocess_time = \"4.4 s\"\nservers = 2"},
             {"out", "type = \"sink\""}}));
}

TEST(WholeLine, StationsABeltAndTwoServers) {
  // Every 2.5 s from the source: the source sets the pace (the packer's two servers need
  // 2.2 s an item, the washer 2 s, the belt 1 s). Two items a period, for the two servers.
  for (const char* kind : {"accumulating", "non_accumulating"}) {
    SCOPED_TRACE(kind);
    const scenarios::Scenario s = stations_and_belt("2.5 s", kind);
    const CellSchedule line = ScheduleBuilder::build(s.line).front();
    EXPECT_EQ(line.items_per_cycle(), 2u);
    EXPECT_NEAR(line.cycle_time(), 5.0, 1e-9);
    EXPECT_EQ(line.bottleneck(), std::vector<std::string>{"feed"});
    const Agreement a = agree(s, 40);
    EXPECT_GT(a.compared, 40u * 4 - 8);  // two washes and two packings a period
    EXPECT_NEAR(a.sim_steady, 5.0, 1e-9);
  }
  // Every 2 s: the packer binds at 4.4 s for two items, and the accumulating belt fills and
  // holds the washer back.
  const scenarios::Scenario s = stations_and_belt("2 s", "accumulating");
  const CellSchedule line = ScheduleBuilder::build(s.line).front();
  EXPECT_NEAR(line.cycle_time(), 4.4, 1e-9);
  const auto b = line.bottleneck();
  EXPECT_NE(std::find(b.begin(), b.end(), "pack#0"), b.end());
  const Agreement a = agree(s, 40);
  EXPECT_NEAR(a.sim_steady, 4.4, 1e-9);
  // A non-accumulating belt there would stop under its waiting items: no fixed cycle.
  EXPECT_EQ(refusal(stations_and_belt("2 s", "non_accumulating")),
            "non-accumulating belt 'belt' would stop at 12.000 s, its item 3 waiting 0.400 s at "
            "the end: the scheduler models a non-accumulating belt only while it never stops; "
            "make it accumulating, or what follows it faster");
}

TEST(WholeLine, RefusesWhatHasNoFixedCycle) {
  EXPECT_EQ(refusal(example("three_station_line.toml")),
            "station 'cut' has a random duration (exponential(mean 1)): the scheduler needs "
            "fixed durations; simulate the line, or give it a constant");
  EXPECT_EQ(refusal(example("kale_to_two_packers.toml")),
            "conveyor 'belt' splits its items between 2 places: the scheduler needs each "
            "item's path fixed, so a line with a split has no fixed cycle");
  EXPECT_EQ(
      refusal(from_text(chain(Parts{{"feed", "type = \"source\"\nsaturated = true\nlimit = 10"},
                                    {"wash", "type = \"station\"\nprocess_time = \"2 s\""},
                                    {"out", "type = \"sink\""}}))),
      "source 'feed' has a limit: the line stops when it runs out, so it has no fixed "
      "cycle; give it an interarrival or make it saturated");
  EXPECT_EQ(refusal(from_text(chain(Parts{{"feed", "type = \"source\"\nsaturated = true"},
                                          {"chain", R"(type = "conveyor"
kind = "indexing"
length = "1 m"
pitch = "0.25 m"
index_time = "1 s")"},
                                          {"out", "type = \"sink\""}}))),
            "indexing conveyor 'chain' indexes whenever it holds an item, so its pace depends "
            "on when items come: the scheduler models belts in a line; describe an indexing "
            "conveyor as a workcell resource instead");
  EXPECT_EQ(refusal(from_text(chain(
                {{"feed", "type = \"source\"\nsaturated = true"}, {"out", "type = \"sink\""}}))),
            "line feed -> out: nothing in it takes time, so it has no cycle to schedule");
}

}  // namespace
}  // namespace cropline::scheduling
