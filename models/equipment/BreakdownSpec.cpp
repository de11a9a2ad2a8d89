#include "models/equipment/BreakdownSpec.hpp"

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

}  // namespace cropline::models
