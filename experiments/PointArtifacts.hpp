#pragma once

#include <map>
#include <string>

#include "experiments/Sweep.hpp"

namespace cropline::experiments {

// What a report shows of a point besides its runs, computed when the batch runs and stored
// with it, so that the report of a store is a view of what the store holds:
// - "components": every component's name, kind and role;
// - "schedule": the line's cyclic schedule (as `cropline schedule --json`), or why it has none;
// - "cycle": one cycle of the line's first activity in a traced run of replication 0 (the
//   second, so that the start-up is over), its length and every activity in it;
// - "replay", for the first point of each study: the trace of that cycle for a replay beside
//   its Gantt chart (every record in it, and each machine's state, buffer's level and mover's
//   place as it begins), with the resources' and activities' names as tables;
// - "uncertainty", under parameter uncertainty: each parameter group's variance of each KPI's
//   long-run value with that group alone drawn, {kpi: {group: variance}}, over the sweep's
//   replications at each draw.
// - "sensitivity", for the first point of each study (`first_of_study`): each named
//   assumption at its alternatives (Sensitivity), by good_per_h where the line has crop cells
//   and by throughput_per_h otherwise.
class PointArtifacts {
 public:
  static std::map<std::string, std::string> compute(const SweepPoint& point,
                                                    bool first_of_study = false);
};

}  // namespace cropline::experiments
