#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "engine/Tally.hpp"
#include "models/equipment/GripperHead.hpp"

namespace cropline::models {
namespace {

using namespace engine::literals;

GripperHead head(std::size_t k, GripperHead::FailurePolicy policy, std::size_t retries = 0,
                 engine::Time retry_time = engine::Time::zero()) {
  return GripperHead({"head", k, 0.1, 2_s, 1_s, policy, retries, 10_s, retry_time});
}

TEST(GripperHead, RetriesRaiseSuccessToOneMinusQToTheRPlusOne) {
  // p = 0.8, two retries: success 1 - 0.2^3 = 0.992. With K = 4, the number of rounds is the
  // most any gripper needs: E[rounds] = sum over r = 0..2 of 1 - (1 - 0.2^r)^4.
  const double p = 0.8, q = 1 - p;
  const std::size_t k = 4, r = 2;
  const GripperHead h = head(k, GripperHead::FailurePolicy::retry, r);
  const auto model = GripperHead::bernoulli(p);
  engine::RandomStream rng(3, 0, "grasp");
  const int n = 50000;
  engine::Tally success, rounds;
  for (int i = 0; i < n; ++i) {
    const auto g = h.grasp(k, model, rng);
    success.add(static_cast<double>(g.successes()) / k);
    rounds.add(static_cast<double>(g.rounds));
    ASSERT_EQ(g.duration, 2_s * static_cast<std::int64_t>(g.rounds));
  }
  const double ps = 1 - std::pow(q, r + 1);
  double er = 0;
  for (std::size_t j = 0; j <= r; ++j) er += 1 - std::pow(1 - std::pow(q, j), double(k));
  // Five standard errors of each mean (per-grasp success share has variance <= ps(1-ps)/k).
  EXPECT_NEAR(success.mean(), ps, 5 * std::sqrt(ps * (1 - ps) / k / n));
  EXPECT_NEAR(rounds.mean(), er, 5 * rounds.stddev() / std::sqrt(double(n)));
}

TEST(GripperHead, EachRetryRoundAddsTheRetryTime) {
  // Fails at the first two attempts, then succeeds: three rounds of 2 s and two retries of
  // 0.5 s. The model sees each attempt's index, so that a retry may fail differently.
  engine::RandomStream rng(4, 0, "grasp");
  std::vector<std::size_t> seen;
  const auto model = [&](std::size_t, std::size_t attempt, engine::RandomStream&) {
    seen.push_back(attempt);
    return attempt < 2 ? std::size_t{1} : std::size_t{0};
  };
  GripperHead::Grasp g;
  head(1, GripperHead::FailurePolicy::retry, 3, 500_ms).grasp_into(1, model, rng, g);
  EXPECT_EQ(g.rounds, 3u);
  EXPECT_EQ(g.duration, 7_s);
  EXPECT_EQ(g.successes(), 1u);
  EXPECT_EQ(seen, (std::vector<std::size_t>{0, 1, 2}));
}

TEST(GripperHead, SkipTakesOneRoundAndClearingAddsItsTime) {
  engine::RandomStream rng(4, 0, "grasp");
  const auto never = GripperHead::bernoulli(0.0);
  const auto g = head(2, GripperHead::FailurePolicy::skip).grasp(2, never, rng);
  EXPECT_EQ(g.duration, 2_s);
  EXPECT_EQ(g.successes(), 0u);
  const auto c = head(2, GripperHead::FailurePolicy::stop_for_clearing).grasp(2, never, rng);
  EXPECT_EQ(c.duration, 12_s);
  EXPECT_TRUE(c.cleared);
  const auto always = GripperHead::bernoulli(1.0);
  const auto ok = head(2, GripperHead::FailurePolicy::stop_for_clearing).grasp(2, always, rng);
  EXPECT_EQ(ok.duration, 2_s);
  EXPECT_FALSE(ok.cleared);
}

TEST(GripperHead, MoreItemsThanGrippersIsRefused) {
  engine::RandomStream rng(4, 0, "grasp");
  try {
    (void)head(2, GripperHead::FailurePolicy::skip).grasp(3, GripperHead::bernoulli(1), rng);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "gripper head 'head' has 2 grippers, asked to grasp 3");
  }
}

}  // namespace
}  // namespace cropline::models
