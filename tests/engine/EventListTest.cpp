#include <algorithm>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "engine/detail/DaryHeap.hpp"
#include "engine/detail/EventList.hpp"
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
    this->list.push({t, static_cast<std::uint64_t>(t)});
  }
  EXPECT_EQ(this->list.size(), 5u);
  EXPECT_EQ(this->list.top().time, 1);
  for (std::int64_t t = 1; t <= 5; ++t) EXPECT_EQ(this->list.pop().time, t);
  EXPECT_TRUE(this->list.empty());
}

TYPED_TEST(EventListTest, EqualTimesPopByOrderWhateverTheInsertion) {
  // Same time: order decides (priority above sequence), not where the heap put them, and
  // each entry keeps its target.
  const std::vector<std::uint64_t> orders = {7, 3, 9, 1, 8, 2, 6, 4, 5, 0};
  for (const auto o : orders) this->list.push({10, (o << EventEntry::kTargetBits) | (100 + o)});
  for (std::uint64_t o = 0; o < orders.size(); ++o) {
    const EventEntry e = this->list.pop();
    EXPECT_EQ(e.order >> EventEntry::kTargetBits, o);
    EXPECT_EQ(e.target(), 100 + o);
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
      const EventEntry e{now + time(rng), (seq << EventEntry::kTargetBits) | (seq % 1000)};
      ++seq;
      this->list.push(e);
      reference.push(e);
    } else {
      const EventEntry a = this->list.pop(), b = reference.pop();
      ASSERT_EQ(a.time, b.time);
      ASSERT_EQ(a.order, b.order);
      now = a.time;
    }
    ASSERT_EQ(this->list.size(), reference.size());
  }
  while (!reference.empty()) {
    ASSERT_EQ(this->list.pop().order, reference.pop().order);
  }
  EXPECT_TRUE(this->list.empty());
}

// The list the simulation uses: heap plus a queue of entries due now. Against the sorted
// reference under a load where most pushes are due at the clock's own time, with priorities
// mixed in (an urgent entry pushed after a normal one at the same instant must overtake it).
TEST(EventList, RunsInTheOrderOfASortedListWhateverIsDueNow) {
  detail::EventList list;
  SortedVectorList reference;
  std::mt19937_64 rng(2026);
  std::uniform_int_distribution<std::int64_t> later(1, 30);
  std::uniform_int_distribution<int> action(0, 9), prio(0, 2);
  std::uint64_t seq = 0;
  std::int64_t now = 0;
  std::size_t from_now = 0;
  for (int step = 0; step < 50000; ++step) {
    const int a = action(rng);
    if (reference.empty() || a < 6) {
      const std::int64_t at = a < 4 ? now : now + later(rng);
      from_now += at == now;
      const std::uint64_t order =
          (static_cast<std::uint64_t>(prio(rng)) << EventEntry::kPriorityShift) |
          (seq << EventEntry::kTargetBits) | (seq % 1000);
      ++seq;
      const EventEntry e{at, order};
      ASSERT_TRUE(list.push(e, now));
      reference.push(e);
    } else {
      ASSERT_EQ(list.top().order, reference.top().order);
      const EventEntry x = list.pop(), y = reference.pop();
      ASSERT_EQ(x.time, y.time);
      ASSERT_EQ(x.order, y.order);
      now = x.time;
    }
    ASSERT_EQ(list.size(), reference.size());
  }
  while (!reference.empty()) ASSERT_EQ(list.pop().order, reference.pop().order);
  EXPECT_TRUE(list.empty());
  EXPECT_GT(from_now, 10000u);  // the queue was exercised, not only the heap
}

// Renumbering hands over every entry, heap and queue alike, in the order they would run, and
// what it rewrites (a new order that keeps that order) runs in the same order afterwards.
TEST(EventList, RenumberKeepsTheOrderAndTakesBackWhatItRewrote) {
  detail::EventList list;
  SortedVectorList reference;
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> later(0, 20);
  std::uint64_t seq = 1000;
  for (int i = 0; i < 500; ++i) {
    const std::int64_t at = i % 3 == 0 ? 0 : later(rng);  // a third due now, in the queue
    const EventEntry e{at, (seq++ << EventEntry::kTargetBits) | std::uint64_t(i)};
    ASSERT_TRUE(list.push(e, 0));
    reference.push(e);
  }
  std::vector<EventEntry> handed;
  list.renumber([&](std::vector<EventEntry>& all) {
    handed = all;
    for (std::size_t i = 0; i < all.size(); ++i) {
      all[i].order = (std::uint64_t(i) << EventEntry::kTargetBits) | all[i].target();
    }
  });
  ASSERT_EQ(handed.size(), 500u);
  EXPECT_TRUE(std::is_sorted(handed.begin(), handed.end()));
  for (std::uint64_t i = 0; i < 500; ++i) {
    const EventEntry got = list.pop(), want = reference.pop();
    ASSERT_EQ(got.time, want.time);
    ASSERT_EQ(got.target(), want.target());
    ASSERT_EQ(got.order >> EventEntry::kTargetBits, i);
  }
  EXPECT_TRUE(list.empty());
}

// The limit holds for both parts: entries due now count as much as later ones.
TEST(EventList, RefusesToGrowPastItsLimit) {
  for (const std::int64_t delay : {0, 5}) {
    detail::EventList list;
    list.limit_growth(100);
    std::uint64_t seq = 0;
    while (list.push({delay, seq}, 0)) ++seq;
    EXPECT_EQ(list.size(), 100u) << "delay " << delay;
    EXPECT_EQ(list.pop().order, 0u);
    EXPECT_TRUE(list.push({delay, seq}, 0));
  }
}

// Every arrangement of four entries, with equal times told apart by order and times at the
// ends of their range (the keys flip a signed time's sign bit): the least is std::min's.
TEST(DaryHeap, LeastOfFourIsTheLeastOfEveryArrangement) {
  const std::int64_t big = std::numeric_limits<std::int64_t>::max();
  const std::vector<std::vector<EventEntry>> sets = {
      {{1, 0}, {2, 1}, {3, 2}, {4, 3}},
      {{7, 9}, {7, 2}, {7, 5}, {7, 8}},
      {{0, 4}, {big, 0}, {0, 3}, {big - 1, 1}},
      {{-5, 1}, {-5, 0}, {3, 0}, {big, 0}},
  };
  for (std::vector<EventEntry> set : sets) {
    std::sort(set.begin(), set.end());
    do {
      std::vector<EventEntry> h = {{0, 0}};  // the least of four starts past the parent
      h.insert(h.end(), set.begin(), set.end());
      const std::size_t got = detail::least_of_four(h.data(), 1);
      const auto want = std::min_element(h.begin() + 1, h.end()) - h.begin();
      ASSERT_EQ(got, std::size_t(want)) << "least " << h[want].time << "/" << h[want].order;
    } while (std::next_permutation(set.begin(), set.end()));
  }
}

TEST(DaryHeap, EntriesAreSmallAndPlain) {
  static_assert(std::is_trivially_copyable_v<EventEntry>);
  EXPECT_EQ(sizeof(EventEntry), 16u);
  DaryHeap<4> heap(1000);
  EXPECT_GE(heap.capacity(), 1000u);
  EXPECT_EQ(heap.name(), "4-ary heap");
}

}  // namespace
}  // namespace cropline::engine
