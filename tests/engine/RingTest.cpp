#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "engine/detail/Ring.hpp"

namespace cropline::engine::detail {
namespace {

TEST(Ring, FirstInFirstOutThroughGrowthAndWraparound) {
  Ring<std::string> r;
  int next_in = 0, next_out = 0;
  // Push and pop in uneven rounds, so that the buffer wraps around and grows mid-wrap.
  for (int round = 0; round < 50; ++round) {
    for (int i = 0; i < round % 7 + 3; ++i) r.push_back(std::to_string(next_in++));
    for (int i = 0; i < round % 5 + 1 && !r.empty(); ++i) {
      EXPECT_EQ(r.front(), std::to_string(next_out++));
      r.pop_front();
    }
    ASSERT_EQ(r.size(), static_cast<std::size_t>(next_in - next_out));
    if (!r.empty()) {
      EXPECT_EQ(r[r.size() - 1], std::to_string(next_in - 1));
    }
  }
}

TEST(Ring, DestroysWhatItHolds) {
  auto token = std::make_shared<int>(7);
  {
    Ring<std::shared_ptr<int>> r;
    for (int i = 0; i < 20; ++i) r.push_back(token);
    r.pop_front();
    EXPECT_EQ(token.use_count(), 20);
  }
  EXPECT_EQ(token.use_count(), 1);
}

}  // namespace
}  // namespace cropline::engine::detail
