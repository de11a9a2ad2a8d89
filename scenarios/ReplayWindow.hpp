#pragma once

#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "engine/Time.hpp"
#include "engine/Trace.hpp"
#include "models/line/LineSpec.hpp"

namespace cropline::scenarios {

// The trace records a replay of the window [from, to] needs, sorted out as they come: those
// in the window, and of those before it what still shows in it (each machine's last state,
// each buffer's last level, each gantry's or arm's last move, which places it), so that a
// replay of a long run keeps only what it draws.
class ReplayWindow {
 public:
  ReplayWindow(const models::LineSpec& line, engine::Time from, engine::Time to);

  // Whether the record belongs in the window; one from before it that still shows is kept.
  bool take(const engine::TraceRecord& r);
  // The records kept from before the window.
  std::vector<engine::TraceRecord> before() const;

 private:
  engine::Time from_, to_;
  std::set<std::pair<std::string, std::string>> moves_;  // (resource, activity) that move
  std::map<std::pair<std::string, std::string>, engine::TraceRecord> before_;
};

}  // namespace cropline::scenarios
