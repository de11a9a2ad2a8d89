#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace cropline::models {

// What a machine is doing, for its state timer. Blocked: holding a finished part that the next
// buffer has no room for. Starved: waiting for a part. Failed: broken down or under repair.
// Idle: outside its working hours.
enum MachineState : std::size_t { busy, blocked, starved, failed, idle };

inline constexpr std::array<const char*, 5> kMachineStateNames = {"busy", "blocked", "starved",
                                                                  "failed", "idle"};

inline std::vector<std::string> machine_state_names() {
  return {kMachineStateNames.begin(), kMachineStateNames.end()};
}

}  // namespace cropline::models
