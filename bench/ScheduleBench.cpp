// What the scheduler costs: building a cell's event graph and analysing it (Howard's maximum
// cycle ratio, the earliest firing to its periodic regime, the periodic schedule), and the
// 2-opt picking order.

#include <benchmark/benchmark.h>

#include "models/presets/KaleHarvester.hpp"
#include "models/presets/SeedlingTransplanter.hpp"
#include "scheduling/CellSchedule.hpp"
#include "scheduling/ScheduleBuilder.hpp"

namespace {

using namespace cropline;

models::SeedlingTransplanter::Spec seedling(models::SeedlingTransplanter::PickingOrder order) {
  models::SeedlingTransplanter::Spec s;
  s.name = "workcell";
  s.picking_order = order;
  return s;
}

void BM_SeedlingSchedule(benchmark::State& state) {
  const auto spec = seedling(models::SeedlingTransplanter::PickingOrder::row_major);
  std::size_t ops = 0;
  for (auto _ : state) {
    const scheduling::CellSchedule c(
        "workcell", "seedling_transplanter", "seedling",
        scheduling::ScheduleBuilder::workcell(models::SeedlingTransplanter::describe(spec),
                                              std::nullopt),
        40);
    ops = c.graph().operations().size();
    benchmark::DoNotOptimize(c.cycle_time());
  }
  state.counters["operations"] = static_cast<double>(ops);
}
BENCHMARK(BM_SeedlingSchedule)->Unit(benchmark::kMillisecond);

void BM_KaleSchedule(benchmark::State& state) {
  models::KaleHarvester::Spec spec;
  spec.name = "harvester";
  spec.crop = models::KaleCrop::mature_greenhouse();
  spec.grippers = static_cast<std::size_t>(state.range(0));
  spec.arms = 2;
  spec.pipeline_index = engine::Time::seconds(1.5);
  const scheduling::ScheduleBuilder::Belt belt{"belt", 0.2, 30, 6.0};
  for (auto _ : state) {
    const scheduling::CellSchedule c(
        "harvester", "kale_harvester", "kale",
        scheduling::ScheduleBuilder::workcell(models::KaleHarvester::describe(spec), belt),
        2 * spec.grippers);
    benchmark::DoNotOptimize(c.cycle_time());
  }
}
BENCHMARK(BM_KaleSchedule)->Arg(1)->Arg(8)->Unit(benchmark::kMillisecond);

void BM_TwoOptPickingOrder(benchmark::State& state) {
  const auto spec = seedling(models::SeedlingTransplanter::PickingOrder::optimized);
  for (auto _ : state) {
    benchmark::DoNotOptimize(models::SeedlingTransplanter::picking_plan(spec));
  }
}
BENCHMARK(BM_TwoOptPickingOrder)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
