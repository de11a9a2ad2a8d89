#include <gtest/gtest.h>

#include "scenarios/Suggestion.hpp"

namespace cropline::scenarios {
namespace {

TEST(Suggestion, EditDistanceCountsTranspositionsOnce) {
  EXPECT_EQ(Suggestion::edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(Suggestion::edit_distance("statoin", "station"), 1u);
  EXPECT_EQ(Suggestion::edit_distance("", "abc"), 3u);
}

TEST(Suggestion, ClosestPlausibleWordOrNone) {
  const std::vector<std::string> keys = {"process_time", "servers", "breakdowns", "name", "type"};
  EXPECT_EQ(Suggestion::closest("proces_time", keys), "process_time");
  EXPECT_EQ(Suggestion::closest("server", keys), "servers");
  EXPECT_EQ(Suggestion::closest("colour", keys), std::nullopt);
  EXPECT_EQ(Suggestion::closest("break", keys), "breakdowns");  // the start of one key
}

}  // namespace
}  // namespace cropline::scenarios
