#include "models/equipment/BreakdownSpec.hpp"

#include "models/line/ParameterReader.hpp"

namespace cropline::models {

std::optional<BreakdownSpec> BreakdownSpec::read(ParameterReader& r) {
  using Need = ParameterReader::Need;
  const auto ttf = r.distribution<engine::Dimension::time>("time_to_failure", Need::required);
  const auto ttr = r.distribution<engine::Dimension::time>("time_to_repair", Need::required);
  const auto clock = r.choice("clock", {"working", "calendar"}, Need::optional);
  const auto after = r.choice("after_repair", {"resume", "restart", "scrap"}, Need::optional);
  if (!ttf || !ttr) return std::nullopt;
  BreakdownSpec b{*ttf, *ttr, Clock::working, AfterRepair::resume};
  if (clock == "calendar") b.clock = Clock::calendar;
  if (after == "restart") b.after_repair = AfterRepair::restart;
  if (after == "scrap") b.after_repair = AfterRepair::scrap;
  return b;
}

}  // namespace cropline::models
