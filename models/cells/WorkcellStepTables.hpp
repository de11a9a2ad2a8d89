#pragma once

#include <cstddef>
#include <memory>
#include <unordered_map>
#include <vector>

#include "models/cells/WorkcellStep.hpp"

namespace cropline::models {

// The steps of a line's workcells, one table for all the cells whose steps are equal: a farm
// of 33 identical transplanters, each with 213 steps, reads 13 KiB instead of 450 KiB,
// which fits the cache beside everything else the cells touch (docs/performance.md). A
// table is never changed once shared; a cell holds its own reference, so that the tables may
// go before the cells.
class WorkcellStepTables {
 public:
  // The table equal to `steps`: one shared before, else `steps` itself, now shared.
  std::shared_ptr<const WorkcellSteps> share(WorkcellSteps steps);
  // How many different tables there are.
  std::size_t size() const;

 private:
  std::unordered_map<std::size_t, std::vector<std::shared_ptr<const WorkcellSteps>>> by_hash_;
};

}  // namespace cropline::models
