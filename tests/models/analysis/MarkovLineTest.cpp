#include <cmath>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "models/analysis/MarkovLine.hpp"
#include "models/line/Components.hpp"

namespace cropline::models {
namespace {

// Two stations and B waiting places: the number of parts past the first station (in the
// buffer, on the second, or held blocked on the first) is a birth-death chain on 0..B+2 with
// birth rate mu1 and death rate mu2, so pi_k is proportional to (mu1 / mu2)^k.
double two_station_throughput(double mu1, double mu2, std::size_t b) {
  const double rho = mu1 / mu2;
  const double states = static_cast<double>(b) + 3;
  const double p0 = rho == 1 ? 1 / states : (1 - rho) / (1 - std::pow(rho, states));
  return mu2 * (1 - p0);
}

TEST(MarkovLine, OneStationRunsAtItsRate) {
  const MarkovLine m({0.7}, {});
  EXPECT_NEAR(m.throughput(), 0.7, 1e-12);
  EXPECT_NEAR(m.busy()[0], 1.0, 1e-12);
}

TEST(MarkovLine, TwoStationsMatchTheBirthDeathChain) {
  for (const std::size_t b : {0u, 1u, 2u, 5u}) {
    for (const double mu2 : {1.0, 1.2, 0.8}) {
      const MarkovLine m({1.0, mu2}, {b});
      EXPECT_NEAR(m.throughput(), two_station_throughput(1.0, mu2, b), 1e-12)
          << "B = " << b << ", mu2 = " << mu2;
      EXPECT_EQ(m.state_count(), b + 3);
    }
  }
  // Equal rates, no buffer: two thirds of the rate.
  EXPECT_NEAR(MarkovLine({1.0, 1.0}, {0}).throughput(), 2.0 / 3, 1e-12);
}

TEST(MarkovLine, SharesAddUpAndFlowIsConserved) {
  const MarkovLine m({1.0, 1.1, 1.0}, {1, 2});
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(m.busy()[i] + m.blocked()[i] + m.starved()[i], 1.0, 1e-12);
  }
  // Every station passes the same flow: rate times busy share.
  EXPECT_NEAR(1.0 * m.busy()[0], m.throughput(), 1e-12);
  EXPECT_NEAR(1.1 * m.busy()[1], m.throughput(), 1e-12);
  EXPECT_LT(m.throughput(), 1.0);
}

// A line as a scenario gives it: its stations keep their names, in line order, and the text
// and JSON carry the chain's own numbers.
TEST(MarkovLine, AnalysisOfALineNamesItsStations) {
  using engine::Distribution;
  LineSpec s;
  s.components = {
      Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}},
      Station::Spec{"wash", engine::in_seconds(Distribution::exponential(1.0)), 1, {}, {}},
      Buffer::Spec{"b1", 2},
      Station::Spec{
          "pack_by_hand", engine::in_seconds(Distribution::exponential(1 / 1.1)), 1, {}, {}},
      Sink::Spec{"out"}};
  s.transfers = {{"feed", "wash"}, {"wash", "b1"}, {"b1", "pack_by_hand"}, {"pack_by_hand", "out"}};
  const MarkovLine m = MarkovLine::of_line(s);
  EXPECT_NEAR(m.throughput(), two_station_throughput(1.0, 1.1, 2), 1e-12);
  EXPECT_EQ(m.station_name(0), "wash");
  EXPECT_EQ(m.station_name(1), "pack_by_hand");
  EXPECT_EQ(MarkovLine({1.0}, {}).station_name(0), "station 1");
  const std::string text = m.text("line");
  EXPECT_EQ(text.substr(0, text.find('\n')), "line: exact steady state of 5 states");
  EXPECT_NE(text.find(fmt::format("\n  wash          busy {:.4f}  blocked {:.4f}  starved 0.0000\n",
                                  m.busy()[0], m.blocked()[0])),
            std::string::npos)
      << text;
  const nlohmann::json j = m.json("line");
  EXPECT_EQ(j["scenario"], "line");
  EXPECT_EQ(j["states"], 5);
  EXPECT_DOUBLE_EQ(j["throughput_per_h"].get<double>(), 3600 * m.throughput());
  ASSERT_EQ(j["stations"].size(), 2u);
  EXPECT_EQ(j["stations"][1]["name"], "pack_by_hand");
  EXPECT_DOUBLE_EQ(j["stations"][1]["starved"].get<double>(), m.starved()[1]);
}

TEST(MarkovLine, BadInputIsRefused) {
  try {
    MarkovLine({1.0, 1.0}, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "2 stations need 1 buffers between them, got 0");
  }
  EXPECT_THROW(MarkovLine({1.0, -1.0}, {1}), std::invalid_argument);
}

}  // namespace
}  // namespace cropline::models
