#include "scheduling/PickingOrders.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "scheduling/CellSchedule.hpp"
#include "scheduling/ScheduleBuilder.hpp"

namespace cropline::scheduling {

std::vector<PickingOrders::Entry> PickingOrders::compare(
    const models::SeedlingTransplanter::Spec& spec) {
  std::vector<Entry> out;
  for (const auto order : models::SeedlingTransplanter::kPickingOrders) {
    models::SeedlingTransplanter::Spec s = spec;
    s.picking_order = order;
    const std::vector<int> plan = models::SeedlingTransplanter::picking_plan(s);
    const CellSchedule c(
        s.name, "seedling_transplanter", "seedling",
        ScheduleBuilder::workcell(models::SeedlingTransplanter::describe(s, false), std::nullopt),
        plan.size());
    out.push_back({models::SeedlingTransplanter::order_name(order), plan, c.time_per_item(),
                   60.0 / c.time_per_item(), c.bottleneck()});
  }
  return out;
}

std::string PickingOrders::text(const std::vector<Entry>& entries) {
  std::string out =
      "  picking orders, unpaced (the gantry and the conveyors alone):\n"
      "    order        s per seedling  max plants/min  bottleneck\n";
  for (const Entry& e : entries) {
    out += fmt::format("    {:<12} {:>14.6f}  {:>14.3f}  {}\n", e.order, e.time_per_seedling_s,
                       e.max_per_min, fmt::join(e.bottleneck, ", "));
  }
  return out;
}

nlohmann::json PickingOrders::json(const std::vector<Entry>& entries) {
  nlohmann::json out = nlohmann::json::array();
  for (const Entry& e : entries) {
    out.push_back({{"order", e.order},
                   {"plan", e.plan},
                   {"time_per_seedling_s", e.time_per_seedling_s},
                   {"max_per_min", e.max_per_min},
                   {"bottleneck", e.bottleneck}});
  }
  return out;
}

}  // namespace cropline::scheduling
