#include <chrono>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "scenarios/ReplicationPool.hpp"

namespace cropline::scenarios {
namespace {

// Every task's result reaches the sink once, under its index, on any number of threads.
TEST(ReplicationPool, DeliversEveryTaskOnceByItsIndex) {
  for (const unsigned jobs : {1u, 2u, 3u}) {
    std::vector<int> got(50, 0);
    ReplicationPool(jobs).run<std::size_t>(
        got.size(), [](std::size_t i) { return i * i; },
        [&](std::size_t i, std::size_t&& v) {
          EXPECT_EQ(v, i * i);
          ++got[i];
        });
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], 1) << i << " on " << jobs;
  }
}

// Tasks 5 and on throw, task 5 last of all (it waits first), so on two threads task 6 or 7
// throws before it. The error rethrown is still task 5's, the one a single thread meets: a
// command's message does not depend on the threads' timing.
TEST(ReplicationPool, RethrowsTheErrorOfTheLowestTaskThatThrew) {
  for (int attempt = 0; attempt < 10; ++attempt) {
    try {
      ReplicationPool(2).run<int>(
          40,
          [](std::size_t i) -> int {
            if (i == 5) std::this_thread::sleep_for(std::chrono::milliseconds(20));
            if (i >= 5) throw std::runtime_error("task " + std::to_string(i));
            return 0;
          },
          [](std::size_t, int&&) {});
      ADD_FAILURE() << "nothing thrown";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "task 5");
    }
  }
}

// A sink that throws stops the pool, and its error is the one rethrown.
TEST(ReplicationPool, ASinkThatThrowsStopsThePool) {
  std::size_t delivered = 0;
  EXPECT_THROW(ReplicationPool(2).run<int>(
                   1000, [](std::size_t) { return 1; },
                   [&](std::size_t, int&&) {
                     if (++delivered == 3) throw std::logic_error("sink");
                   }),
               std::logic_error);
  EXPECT_EQ(delivered, 3u);
}

}  // namespace
}  // namespace cropline::scenarios
