#pragma once

#include <array>
#include <cstddef>
#include <string_view>

namespace cropline::models {

// The groups of calibrated parameters whose posterior uncertainty a forecast carries, each
// resting on one experiment of a paper. An uncertainty study weighs each group by drawing it
// alone from its posterior (the others at their estimates) and asks how much repeating its
// experiment would narrow the forecast.
enum class ParameterGroup : std::size_t {
  kale_position,
  kale_inclination,
  kale_finger_speed,
  broccoli_diameter,
  broccoli_damage,
  broccoli_cut_height,
  seedling_failure_modes,
  seedling_integrity,
};

struct ParameterGroupInfo {
  std::string_view name;    // as in outputs: "kale.position"
  std::string_view crop;    // the crop whose cells use it
  std::string_view source;  // the experiment it rests on
};

inline constexpr std::size_t kParameterGroups = 8;

inline constexpr std::array<ParameterGroupInfo, kParameterGroups> kParameterGroupInfo = {{
    {"kale.position", "kale", "kale paper Fig. 17: 480 grabs over stalk positions P1..P8"},
    {"kale.inclination", "kale", "kale paper Fig. 18: 480 grabs over four inclination classes"},
    {"kale.finger_speed", "kale", "kale paper Fig. 19: 480 grabs over five finger speeds"},
    {"broccoli.diameter", "broccoli", "broccoli paper Table 3: 50 picks in five diameter groups"},
    {"broccoli.damage", "broccoli", "broccoli paper Sec. 5.2: 100 heads picked, none damaged"},
    {"broccoli.cut_height", "broccoli",
     "broccoli paper Tables 3 and 4: 8 of 100 heads cut at 12 cm or less"},
    {"seedling.failure_modes", "seedling",
     "seedling paper Table 6: the four failure modes in 640 or 360 seedlings per tray and crop"},
    {"seedling.integrity", "seedling",
     "seedling paper Table 4: root-lump integrity in the nine tests of the L9 array"},
}};

constexpr const ParameterGroupInfo& info(ParameterGroup g) {
  return kParameterGroupInfo[static_cast<std::size_t>(g)];
}

}  // namespace cropline::models
