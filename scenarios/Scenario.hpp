#pragma once

#include <string>
#include <vector>

#include "models/line/LineSpec.hpp"
#include "scenarios/RunSpec.hpp"

namespace cropline::scenarios {

// A validated scenario: the line, how to run it, what to report, and the text it came from
// (kept whole, so that results can always be traced back to it).
struct Scenario {
  std::string name;
  std::string description;
  std::string path;
  std::string text;
  models::LineSpec line;
  RunSpec run;
  std::vector<std::string> kpis;  // which KPIs to report; all when empty
  bool trace = false;
  // Things the results must carry with them, such as a model used outside its data.
  std::vector<std::string> warnings;

  // Every crop cell succeeds at every attempt and no machine breaks down: what `[run]
  // deterministic = true` does. Random process times and arrivals stay as they are.
  void make_deterministic() { run.deterministic = true; }
};

}  // namespace cropline::scenarios
