#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "scheduling/EventGraph.hpp"

namespace cropline::scheduling {

// One crop cell of a line (or, of kind "line", a whole line: WholeLine) as a timed event graph, and
// what its analysis says: the cycle time, the critical circuit, where the earliest firing becomes
// periodic and the periodic schedule. A cycle of the graph may cover several items (K kale per arm
// and cycle, or a whole picking plan of seedlings).
class CellSchedule {
 public:
  CellSchedule(std::string cell, std::string kind, std::string item, EventGraph graph,
               std::size_t items_per_cycle);

  const std::string& cell() const { return cell_; }
  const std::string& kind() const { return kind_; }
  const std::string& item() const { return item_; }
  const EventGraph& graph() const { return graph_; }
  std::size_t items_per_cycle() const { return items_per_cycle_; }

  double cycle_time() const { return critical_.cycle_time; }
  double time_per_item() const { return cycle_time() / static_cast<double>(items_per_cycle_); }
  double items_per_hour() const { return 3600.0 / time_per_item(); }
  const EventGraph::Cycle& critical() const { return critical_; }
  const EventGraph::Regime& regime() const { return regime_; }
  const std::vector<double>& offsets() const { return offsets_; }
  // The resources on the critical circuit, in the order they first appear on it.
  std::vector<std::string> bottleneck() const;
  // The earliest firing the analysis looked at to find the regime: [cycle][operation].
  const std::vector<std::vector<engine::Time>>& firing() const { return firing_; }

  std::string text() const;
  nlohmann::json json() const;

 private:
  std::string cell_, kind_, item_;
  EventGraph graph_;
  std::size_t items_per_cycle_;
  EventGraph::Cycle critical_;
  std::vector<std::vector<engine::Time>> firing_;
  EventGraph::Regime regime_;
  std::vector<double> offsets_;
};

}  // namespace cropline::scheduling
