#pragma once

#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "engine/Simulation.hpp"
#include "engine/Time.hpp"
#include "models/line/Line.hpp"
#include "scenarios/Scenario.hpp"

// What the fuzzer (tests/fuzz) and the loader's tests share to try a scenario with hostile
// values: where its quantities are, the extreme numbers to put there, and a short run.
namespace cropline::testing {

// Numbers for a quantity that keeps its unit: a crawling or racing machine, a duration near
// the clock's range of 292 years. Each alone may be in range; what follows from it (a belt's
// ride, a gantry's move, a time plus a duration) need not be.
inline const std::vector<std::string> kExtremeNumbers = {"0",     "1e-300", "1e-15", "1e15",
                                                         "1e300", "4e9",    "9e9"};

// The first quoted quantity's number ("3.5" of `speed = "3.5 m/s"`) at or after `from`: where
// it starts and its length; none when there is none.
struct QuantityNumber {
  std::size_t at, length;
};
inline std::optional<QuantityNumber> quantity_at(const std::string& text, std::size_t from) {
  for (std::size_t at = text.find("= \"", from); at != std::string::npos;
       at = text.find("= \"", at + 1)) {
    const std::size_t digits = at + 3;
    const std::size_t end = text.find_first_not_of("0123456789.eE+-", digits);
    if (end != digits && end != std::string::npos && text[end] == ' ') {
      return QuantityNumber{digits, end - digits};
    }
  }
  return std::nullopt;
}

// One replication of at most a minute simulated, with the kernel's runaway limits lowered so
// that a flood is caught in a fraction of a second.
inline void run_briefly(const scenarios::Scenario& s) {
  engine::Simulation sim(s.run.seed, 0);
  sim.set_limits(100'000, 1'000'000);
  models::Line line(sim, s.line, s.run.options());
  const engine::Time minute = engine::Time::seconds(60);
  (void)line.run({std::min(s.run.warmup, minute), minute, std::nullopt});
}

}  // namespace cropline::testing
