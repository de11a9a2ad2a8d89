#include "scenarios/RunSpec.hpp"

#include <fmt/format.h>

namespace cropline::scenarios {
std::string RunSpec::duration(engine::Time t) {
  constexpr engine::Time::rep second = engine::Time::kTicksPerSecond;
  for (const auto& [unit, ticks] :
       {std::pair{"h", 3600 * second}, std::pair{"min", 60 * second}, std::pair{"s", second}}) {
    if (t.ticks() >= ticks && t.ticks() % ticks == 0) {
      return fmt::format("{} {}", t.ticks() / ticks, unit);
    }
  }
  return t.to_string();
}

std::string RunSpec::window() const {
  const std::string length = items     ? fmt::format("{} items", *items)
                             : horizon ? duration(*horizon)
                                       : std::string("to the last event");
  if (warmup.ticks() == 0) return length;
  return fmt::format("{} after a warm-up of {}", length, duration(warmup));
}

}  // namespace cropline::scenarios
