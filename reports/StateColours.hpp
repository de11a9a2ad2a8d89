#pragma once

#include <array>
#include <string_view>

namespace cropline::reports {

// One colour per machine state, in the order of models::kMachineStateNames (busy, blocked,
// starved, failed, idle), shared by the report's state bars and the replay's machines.
class StateColours {
 public:
  static constexpr std::array<std::string_view, 5> kColours = {"#54a24b", "#f58518", "#eeca3b",
                                                               "#e45756", "#bab0ac"};
};

}  // namespace cropline::reports
