#include "models/equipment/BreakdownSpec.hpp"

#include <fmt/format.h>

#include "models/line/ParameterReader.hpp"

namespace cropline::models {

std::optional<BreakdownSpec> BreakdownSpec::read(ParameterReader& r) {
  using Need = ParameterReader::Need;
  const auto ttf = r.distribution<engine::Dimension::time>("time_to_failure", Need::required);
  const auto ttr = r.distribution<engine::Dimension::time>("time_to_repair", Need::required);
  const auto clock = r.choice("clock", {"working", "calendar"}, Need::optional);
  const auto after = r.choice("after_repair", {"resume", "restart", "scrap"}, Need::optional);
  const auto crew = r.string("repair_crew", Need::optional);
  if (crew && clock == "calendar") {
    // A time-dependent failure clock restarts at the repair's end, which a wait for a
    // technician would move; only working-time failures are modelled with a crew.
    r.error("repair_crew",
            "a repair crew needs clock = \"working\": with calendar-time "
            "failures the wait for a technician is not modelled");
    return std::nullopt;
  }
  if (!ttf || !ttr) return std::nullopt;
  BreakdownSpec b{*ttf, *ttr, Clock::working, AfterRepair::resume, crew.value_or("")};
  if (clock == "calendar") b.clock = Clock::calendar;
  if (after == "restart") b.after_repair = AfterRepair::restart;
  if (after == "scrap") b.after_repair = AfterRepair::scrap;
  return b;
}

std::vector<BreakdownSpec> BreakdownSpec::read_modes(ParameterReader& r, const std::string& owner) {
  std::vector<BreakdownSpec> modes;
  auto add = [&](ParameterReader& at, const char* key, std::optional<BreakdownSpec> spec) {
    if (!spec) return;
    if (spec->after_repair != AfterRepair::resume) {
      at.error(key, fmt::format("{}: an operation a failure interrupts resumes after the repair; "
                                "after_repair is for stations",
                                owner));
      return;
    }
    if (!modes.empty() && spec->clock != modes.front().clock) {
      at.error("clock", fmt::format("the failure modes of {} count on one clock: give them all "
                                    "the clock of the first",
                                    owner));
      return;
    }
    for (const BreakdownSpec& other : modes) {
      if (other.mode == spec->mode) {
        at.error("name", fmt::format("{} has two failure modes named '{}'", owner, spec->mode));
        return;
      }
    }
    modes.push_back(std::move(*spec));
  };
  using Need = ParameterReader::Need;
  if (auto b = r.table("breakdowns", Need::optional)) add(r, "breakdowns", read(*b));
  for (const auto& f : r.tables("failure_mode", Need::optional)) {
    const auto mode = f->string("name", Need::required);
    auto spec = read(*f);
    if (!mode || !spec) continue;
    spec->mode = *mode;
    add(*f, "after_repair", std::move(spec));
  }
  return modes;
}

}  // namespace cropline::models
