#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "models/line/LineSpec.hpp"
#include "models/presets/SeedlingTransplanter.hpp"
#include "scheduling/CellSchedule.hpp"
#include "scheduling/PickingOrders.hpp"

namespace cropline::scheduling {

// What `cropline schedule` prints for a line: the cyclic schedule of every crop cell and, for
// seedling cells, their picking orders side by side. Throws SchedulingError for a line that
// has no fixed cycle.
class LineSchedule {
 public:
  static LineSchedule of(const models::LineSpec& line);

  const std::vector<CellSchedule>& cells() const { return cells_; }
  // The picking orders of a seedling cell; empty for other cells.
  const std::vector<PickingOrders::Entry>& orders(const std::string& cell) const;

  std::string text(const std::string& scenario) const;
  // {"scenario", "cells": [cell JSON with "picking_orders" for seedling cells]}
  nlohmann::json json(const std::string& scenario) const;

 private:
  std::vector<CellSchedule> cells_;
  std::map<std::string, std::vector<PickingOrders::Entry>> orders_;
};

}  // namespace cropline::scheduling
