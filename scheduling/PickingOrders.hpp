#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "models/presets/SeedlingTransplanter.hpp"

namespace cropline::scheduling {

// The seedling cell's picking orders side by side: for each, the cycle the gantry and the
// two conveyors allow without the controller's pacing, so the fastest transplanting
// frequency the order makes feasible. The gantry's kinematics decide, through the graph.
class PickingOrders {
 public:
  struct Entry {
    std::string order;
    std::vector<int> plan;       // tray column of each seedling over the plan
    double time_per_seedling_s;  // unpaced
    double max_per_min;          // 60 / time per seedling
    std::vector<std::string> bottleneck;
  };

  static std::vector<Entry> compare(const models::SeedlingTransplanter::Spec& spec);
  static std::string text(const std::vector<Entry>& entries);
  static nlohmann::json json(const std::vector<Entry>& entries);
};

}  // namespace cropline::scheduling
