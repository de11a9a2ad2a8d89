#include "bench/Farm.hpp"

#include <fmt/format.h>

namespace cropline::bench {
namespace {

// The reference cells' settings (scenarios/*.toml), so that each cell runs a calibrated model
// at a point the papers measured.
constexpr const char* kKale = R"(type = "kale_harvester"
grippers = 2
finger_speed = "40 deg/s"
finger_rotation = "30 deg"
arm_speed = "calibrated"
failure_policy = "skip"
inclination_weights = [0.02, 0.08, 0.40, 0.50]
)";
constexpr const char* kBroccoli = R"(type = "broccoli_picker"
arm_speed = "3.4 m/s"
time_model = "table"
ball_diameter = { distribution = "uniform", min = "135 mm", max = "185 mm" }
)";
constexpr const char* kSeedling = R"(type = "seedling_transplanter"
tray_cells = 128
crop = "tomato"
frequency = "15 /min"
spring_force = "1.2 N"
penetration_depth = "35 mm"
tray_index_time = "1.0 s"
pot_index_time = "1.0 s"
destination_per_row = 5
gantry_speed = "3 m/s"
gantry_acceleration = "30 m/s^2"
gantry_jerk = "500 m/s^3"
)";

}  // namespace

std::string Farm::scenario(std::size_t cells, std::uint64_t items) {
  std::string components, transfers;
  const auto transfer = [&](const std::string& from, const std::string& to) {
    transfers += fmt::format("[[transfer]]\nfrom = \"{}\"\nto = \"{}\"\n\n", from, to);
  };
  const char* const kinds[] = {kKale, kBroccoli, kSeedling};
  for (std::size_t i = 0; i < cells; ++i) {
    const std::size_t group = i / 2;
    components += fmt::format(
        "[[component]]\ntype = \"source\"\nname = \"feed{}\"\n"
        "saturated = true\n\n[[component]]\nname = \"cell{}\"\n{}\n",
        i, i, kinds[i % 3]);
    transfer(fmt::format("feed{}", i), fmt::format("cell{}", i));
    transfer(fmt::format("cell{}", i), fmt::format("buffer{}", group));
    if (i % 2 == 1 || i + 1 == cells) {
      components += fmt::format(
          "[[component]]\ntype = \"buffer\"\nname = \"buffer{0}\"\ncapacity = 8\n\n"
          "[[component]]\ntype = \"station\"\nname = \"pack{0}\"\n"
          "process_time = {{ distribution = \"exponential\", mean = \"1 s\" }}\n"
          "breakdowns = {{ time_to_failure = {{ distribution = \"exponential\", mean = \"1 h\" }}, "
          "time_to_repair = {{ distribution = \"exponential\", mean = \"2 min\" }} }}\n\n",
          group);
      transfer(fmt::format("buffer{}", group), fmt::format("pack{}", group));
      transfer(fmt::format("pack{}", group), "dispatch");
    }
  }
  components += "[[component]]\ntype = \"sink\"\nname = \"dispatch\"\n\n";
  return fmt::format(
      "[scenario]\nname = \"farm of {} cells\"\n\n"
      "[run]\nitems = {}\nwarmup = \"0 s\"\nreplications = 1\nseed = 2026\n\n{}{}",
      cells, items, components, transfers);
}

}  // namespace cropline::bench
