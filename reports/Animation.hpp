#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/Time.hpp"
#include "scenarios/Scenario.hpp"

namespace cropline::reports {

// `cropline animate`: one replication of a scenario replayed in one self-contained HTML page
// (every script inside, no request made): the line laid out (LineLayout), items riding belts
// and filling buffers, gantries and arms moving between their places, the items a head holds,
// failed grasps flagged, machines coloured by state as in the report, with play, pause, speed,
// a scrub bar, the clock and counters.
//
// The run's trace is written to a temporary file as the run goes, never held whole, and the
// page is written from it piece by piece: a long window costs disk, not memory. The page
// carries the trace's events only, and interpolates between them.
class Animation {
 public:
  static constexpr double kDefaultWindowS = 600;

  struct Options {
    std::uint64_t replication = 0;
    engine::Time from{};
    // Default: the scenario's horizon, at most kDefaultWindowS after `from`.
    std::optional<engine::Time> to;
  };

  // The page's description of a line: the layout (LineLayout), and for each workcell what
  // each of its traced operations does (the places it moves between, the items it takes and
  // hands on), with the states' colours. A replay's data is this with the trace's "from",
  // "to", "names", "activities" and "records".
  static nlohmann::json line_data(const models::LineSpec& line);

  // Throws InputError for a window that is empty or outside the run, or an output that is an
  // input.
  static void write(const scenarios::Scenario& scenario, const Options& options,
                    const std::string& path, const std::vector<std::string>& inputs);
};

}  // namespace cropline::reports
