#include "scheduling/LineSchedule.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "scheduling/ScheduleBuilder.hpp"

namespace cropline::scheduling {

LineSchedule LineSchedule::of(const models::LineSpec& line) {
  LineSchedule s;
  s.cells_ = ScheduleBuilder::build(line);
  for (const auto& comp : line.components) {
    if (const auto* seedling = models::LineSpec::get<models::SeedlingTransplanter>(comp)) {
      s.orders_[seedling->name] = PickingOrders::compare(*seedling);
    }
  }
  return s;
}

const std::vector<PickingOrders::Entry>& LineSchedule::orders(const std::string& cell) const {
  static const std::vector<PickingOrders::Entry> none;
  const auto it = orders_.find(cell);
  return it == orders_.end() ? none : it->second;
}

std::string LineSchedule::text(const std::string& scenario) const {
  std::string out = fmt::format("{}: cyclic schedule\n", scenario);
  for (const CellSchedule& c : cells_) {
    out += c.text();
    if (const auto& o = orders(c.cell()); !o.empty()) out += PickingOrders::text(o);
  }
  return out;
}

nlohmann::json LineSchedule::json(const std::string& scenario) const {
  nlohmann::json cells = nlohmann::json::array();
  for (const CellSchedule& c : cells_) {
    nlohmann::json j = c.json();
    if (const auto& o = orders(c.cell()); !o.empty()) j["picking_orders"] = PickingOrders::json(o);
    cells.push_back(std::move(j));
  }
  return {{"scenario", scenario}, {"cells", cells}};
}

}  // namespace cropline::scheduling
