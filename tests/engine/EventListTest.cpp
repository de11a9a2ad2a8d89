#include <algorithm>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "engine/detail/DaryHeap.hpp"
#include "tests/engine/SortedVectorList.hpp"

namespace cropline::engine {
namespace {

using detail::DaryHeap;
using detail::EventEntry;

template <class List>
class EventListTest : public ::testing::Test {
 protected:
  List list;
};

using Implementations = ::testing::Types<DaryHeap<2>, DaryHeap<4>, DaryHeap<8>, SortedVectorList>;
TYPED_TEST_SUITE(EventListTest, Implementations);

TYPED_TEST(EventListTest, StartsEmpty) {
  EXPECT_TRUE(this->list.empty());
  EXPECT_EQ(this->list.size(), 0u);
}

TYPED_TEST(EventListTest, PopsInTimeOrder) {
  for (const std::int64_t t : {5, 1, 4, 2, 3}) {
    this->list.push({t, static_cast<std::uint64_t>(t), 0});
  }
  EXPECT_EQ(this->list.size(), 5u);
  EXPECT_EQ(this->list.top().time, 1);
  for (std::int64_t t = 1; t <= 5; ++t) EXPECT_EQ(this->list.pop().time, t);
  EXPECT_TRUE(this->list.empty());
}

TYPED_TEST(EventListTest, EqualTimesPopByOrderWhateverTheInsertion) {
  // Same time: order decides (priority above sequence), not where the heap put them.
  const std::vector<std::uint64_t> orders = {7, 3, 9, 1, 8, 2, 6, 4, 5, 0};
  for (const auto o : orders) this->list.push({10, o, o});
  for (std::uint64_t o = 0; o < orders.size(); ++o) {
    const EventEntry e = this->list.pop();
    EXPECT_EQ(e.order, o);
    EXPECT_EQ(e.target, o);
  }
}

TYPED_TEST(EventListTest, MatchesSortedReferenceUnderRandomLoad) {
  SortedVectorList reference;
  std::mt19937_64 rng(12345);
  std::uniform_int_distribution<std::int64_t> time(0, 50);  // many ties on purpose
  std::uniform_int_distribution<int> action(0, 2);
  std::uint64_t seq = 0;
  std::int64_t now = 0;
  for (int step = 0; step < 20000; ++step) {
    if (reference.empty() || action(rng) != 0) {
      const EventEntry e{now + time(rng), seq, seq};
      ++seq;
      this->list.push(e);
      reference.push(e);
    } else {
      const EventEntry a = this->list.pop(), b = reference.pop();
      ASSERT_EQ(a.time, b.time);
      ASSERT_EQ(a.order, b.order);
      ASSERT_EQ(a.target, b.target);
      now = a.time;
    }
    ASSERT_EQ(this->list.size(), reference.size());
  }
  while (!reference.empty()) {
    ASSERT_EQ(this->list.pop().order, reference.pop().order);
  }
  EXPECT_TRUE(this->list.empty());
}

TEST(DaryHeap, EntriesAreSmallAndPlain) {
  static_assert(std::is_trivially_copyable_v<EventEntry>);
  EXPECT_EQ(sizeof(EventEntry), 24u);
  DaryHeap<4> heap(1000);
  EXPECT_GE(heap.capacity(), 1000u);
  EXPECT_EQ(heap.name(), "4-ary heap");
}

}  // namespace
}  // namespace cropline::engine
