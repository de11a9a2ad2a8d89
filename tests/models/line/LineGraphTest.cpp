#include <string>

#include <gtest/gtest.h>

#include "models/line/Components.hpp"
#include "models/line/LineError.hpp"
#include "models/line/LineGraph.hpp"
#include "tests/models/line/LineTestSupport.hpp"

namespace cropline::models {
namespace {

using engine::Distribution;

LineSpec serial() {
  LineSpec s;
  s.components = {
      Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}},
      Station::Spec{"m1", engine::in_seconds(Distribution::exponential(1.0)), 1, {}, {}},
      Buffer::Spec{"b1", 2},
      Station::Spec{"m2", engine::in_seconds(Distribution::exponential(1.0)), 1, {}, {}},
      Sink::Spec{"out"}};
  s.transfers = {{"feed", "m1"}, {"m1", "b1"}, {"b1", "m2"}, {"m2", "out"}};
  return s;
}

std::string error_of(const LineSpec& s) {
  try {
    LineGraph g(s);
  } catch (const LineError& e) {
    return e.what();
  }
  return "no error";
}

TEST(LineGraph, SerialLineInFlowOrder) {
  const LineSpec s = serial();
  const LineGraph g(s);
  EXPECT_EQ(g.topological_order(), (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(g.downstream(2), std::optional<std::size_t>(3));
  EXPECT_EQ(g.upstream(3), (std::vector<std::size_t>{2}));
  EXPECT_EQ(g.index_of("b1"), 2u);
}

TEST(LineGraph, ProblemsAreNamed) {
  LineSpec s = serial();
  s.transfers[3].to = "outt";
  EXPECT_EQ(error_of(s), "transfer to unknown component 'outt'");

  s = serial();
  s.components.push_back(Sink::Spec{"m1"});
  EXPECT_EQ(error_of(s), "component 'm1' is declared twice");

  s = serial();
  s.transfers.pop_back();
  EXPECT_EQ(error_of(s), "station 'm2' sends its items nowhere");

  s = serial();
  s.transfers.push_back({"m2", "b1"});
  EXPECT_EQ(error_of(s),
            "station 'm2' has 2 transfers out: give it a route rule (round_robin, probability, "
            "shortest_queue, first_available, priority, attribute) to say how it chooses, or put a "
            "buffer "
            "after it that the next machines share");

  s = serial();
  s.components.push_back(
      Station::Spec{"m3", engine::in_seconds(Distribution::constant(1)), 1, {}, {}});
  s.transfers.push_back({"m3", "out"});
  EXPECT_EQ(error_of(s), "station 'm3' receives no items");

  s = serial();
  s.transfers[1] = {"m1", "m1"};
  EXPECT_EQ(error_of(s), "component 'm1' transfers to itself");

  s = serial();
  s.transfers[0] = {"feed", "b1"};
  s.transfers[1] = {"m1", "out"};
  EXPECT_EQ(error_of(s), "station 'm1' receives no items");

  s = serial();
  s.components[2] = Buffer::Spec{"b1", Buffer::unbounded};
  s.components.erase(s.components.begin() + 1);
  s.transfers = {{"feed", "b1"}, {"b1", "m2"}, {"m2", "out"}};
  EXPECT_EQ(error_of(s),
            "saturated source 'feed' feeds unbounded buffer 'b1', which would fill without end");

  s = serial();
  s.transfers.push_back({"out", "m1"});
  EXPECT_EQ(error_of(s), "sink 'out' cannot pass items on");

  s = serial();
  s.transfers[2] = {"b1", "out"};
  EXPECT_EQ(error_of(s), "buffer 'b1' feeds sink 'out' directly: nothing would take items off it");

  LineSpec empty;
  EXPECT_EQ(error_of(empty), "the line has no components");
}

TEST(LineGraph, ErrorsPointAtTheComponentOrTransfer) {
  LineSpec s = serial();
  s.transfers[2].from = "b2";
  try {
    LineGraph g(s);
    FAIL();
  } catch (const LineError& e) {
    EXPECT_EQ(e.transfer(), std::optional<std::size_t>(2));
    EXPECT_FALSE(e.component().has_value());
  }
}

TEST(LineGraph, ASplitNeedsARouteAndARouteNeedsASplit) {
  LineSpec s = split_line(RouteRule::round_robin, 1.0);
  const LineGraph g(s);
  ASSERT_EQ(g.downstreams(1).size(), 2u);
  EXPECT_EQ(g.downstreams(1)[1].component, 3u);
  EXPECT_EQ(g.downstreams(1)[1].transfer, 2u);
  EXPECT_EQ(g.downstream(1), std::nullopt);  // no single place

  s.routes["pack_a"] = RouteRule::round_robin;
  EXPECT_EQ(error_of(s),
            "station 'pack_a' has a route rule but 1 transfer out: a route chooses between "
            "several");

  s = split_line(RouteRule::round_robin, 1.0);
  s.transfers[1].weight = 0.7;
  EXPECT_EQ(error_of(s),
            "the transfer from 'wash' to 'pack_a' has a weight, which only a route by "
            "probability uses");
  s.routes["wash"] = RouteRule::probability;
  EXPECT_EQ(error_of(s), "no error");

  s = split_line(RouteRule::first_available, 1.0);
  s.transfers[2].priority = 2;
  EXPECT_EQ(error_of(s),
            "the transfer from 'wash' to 'pack_b' has a priority, which only a route by "
            "priority uses");

  s = serial();
  s.routes["b1"] = RouteRule::round_robin;
  EXPECT_EQ(error_of(s),
            "buffer 'b1' has a route rule: the machines a buffer feeds take its items as they "
            "come free; give the rule to the component that feeds it");
}

TEST(LineGraph, ABufferMayFeedSeveralMachines) {
  LineSpec s = serial();
  s.components.push_back(
      Station::Spec{"m3", engine::in_seconds(Distribution::constant(1)), 1, {}, {}});
  s.transfers.push_back({"b1", "m3"});
  s.transfers.push_back({"m3", "out"});
  EXPECT_EQ(error_of(s), "no error");
}

TEST(LineGraph, ALoopThatCanFillAndWaitOnItselfIsNamed) {
  // Inspection sends a share back to rework, which returns it to the inspection's buffer.
  LineSpec s;
  s.components = {
      Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}}, Buffer::Spec{"queue", 4},
      Station::Spec{"inspect", engine::in_seconds(Distribution::constant(1.0)), 1, {}, {}},
      Station::Spec{"rework", engine::in_seconds(Distribution::constant(5.0)), 1, {}, {}},
      Sink::Spec{"out"}};
  s.transfers = {{"feed", "queue"},
                 {"queue", "inspect"},
                 {"inspect", "out"},
                 {"inspect", "rework"},
                 {"rework", "queue"}};
  s.routes["inspect"] = RouteRule::probability;
  EXPECT_EQ(error_of(s),
            "the loop queue -> inspect -> rework -> queue can deadlock: once every place on it "
            "is full, each waits for the next; give a buffer on it capacity = \"unbounded\", or "
            "let a component on it send by first_available to a sink");
  // An unbounded buffer on the loop always takes what comes back.
  s.components[1] = Buffer::Spec{"queue", Buffer::unbounded};
  s.components[0] = Source::Spec{"feed",
                                 Source::Mode::interarrival,
                                 engine::in_seconds(Distribution::exponential(2.0)),
                                 {},
                                 {}};
  EXPECT_EQ(error_of(s), "no error");
  EXPECT_FALSE(LineGraph(s).acyclic());
  // So does an inspection that can always send to the sink instead.
  s.components[1] = Buffer::Spec{"queue", 4};
  s.routes["inspect"] = RouteRule::first_available;
  EXPECT_EQ(error_of(s), "no error");
}

TEST(LineGraph, LoopsHaveNoFlowOrder) {
  LineSpec s = serial();
  // m2 sends back to b1 and only a second path reaches the sink: a rework loop.
  s.components.push_back(
      Station::Spec{"check", engine::in_seconds(Distribution::constant(1)), 1, {}, {}});
  s.transfers = {{"feed", "m1"}, {"m1", "b1"}, {"b1", "m2"}, {"m2", "check"}, {"check", "out"}};
  EXPECT_TRUE(LineGraph(s).acyclic());
}

}  // namespace
}  // namespace cropline::models
