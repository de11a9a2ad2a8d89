// No allocation per item in a steady state: every reference line, once warm, runs a window of
// simulated time without a single call to operator new (this binary counts them). What a run
// needs per item (coroutine frames of sub-processes, store slots, a cell's grasp buffers) is
// pooled or kept from item to item.

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "engine/Simulation.hpp"
#include "models/line/Line.hpp"
#include "scenarios/ScenarioLoader.hpp"

namespace {

std::atomic<std::uint64_t> g_allocations{0};

// Out of line, so that GCC does not pair the malloc and free across the replaced operators.
[[gnu::noinline]] void release(void* p) noexcept {
  std::free(p);
}

}  // namespace

void* operator new(std::size_t bytes) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(bytes ? bytes : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t bytes) {
  return operator new(bytes);
}
void operator delete(void* p) noexcept {
  release(p);
}
void operator delete[](void* p) noexcept {
  release(p);
}
void operator delete(void* p, std::size_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  release(p);
}

namespace cropline {
namespace {

struct Window {
  std::uint64_t events;
  std::uint64_t allocations;
};

// Warm for `warm` simulated seconds, then count over the next `window`.
Window steady(const std::string& file, double warm, double window) {
  const scenarios::Scenario s =
      scenarios::ScenarioLoader::load_file(fmt::format("{}/{}", CROPLINE_SCENARIOS_DIR, file));
  engine::Simulation sim(s.run.seed, 0);
  models::Line line(sim, s.line, s.run.options());
  sim.run_until(engine::Time::seconds(warm));
  const std::uint64_t events = sim.events_processed();
  const std::uint64_t before = g_allocations.load();
  sim.run_until(engine::Time::seconds(warm + window));
  return {sim.events_processed() - events, g_allocations.load() - before};
}

class SteadyState : public ::testing::TestWithParam<const char*> {};

TEST_P(SteadyState, AllocatesNothingPerItem) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP()
      << "under AddressSanitizer the arena quarantines freed blocks in lists that allocate";
#endif
  const Window w = steady(GetParam(), 3600, 8 * 3600);
  EXPECT_GT(w.events, 2000u);
  EXPECT_EQ(w.allocations, 0u) << w.allocations << " allocations in " << w.events << " events";
}

INSTANTIATE_TEST_SUITE_P(ReferenceLines, SteadyState,
                         ::testing::Values("kale_pipeline.toml", "kale_pipeline_k4.toml",
                                           "kale_pipeline_two_arms.toml", "broccoli_row.toml",
                                           "seedling_transplanter.toml",
                                           "examples/three_station_line.toml",
                                           "examples/unreliable_machine.toml"));
// (Not the M/M/1 line: its buffer is unbounded, so a longest queue yet grows the buffer, a
// doubling each time, as it should.)

}  // namespace
}  // namespace cropline
