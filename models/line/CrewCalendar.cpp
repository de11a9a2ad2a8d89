#include "models/line/CrewCalendar.hpp"

#include <limits>

#include "engine/Lease.hpp"

namespace cropline::models {

CrewCalendar::CrewCalendar(engine::Simulation& sim, engine::Resource& crew, ShiftCalendar calendar)
    : sim_(sim), crew_(crew), calendar_(std::move(calendar)), off_(sim.now()) {}

void CrewCalendar::start() {
  process_ = run();
  sim_.start(process_, crew_.name() + "/calendar");
}

engine::Process CrewCalendar::run() {
  // Ahead of every station's request: lower goes first.
  constexpr int kFirst = std::numeric_limits<int>::min();
  for (;;) {
    if (calendar_.working(sim_.now())) {
      co_await sim_.delay(calendar_.next_end(sim_.now()) - sim_.now());
      continue;
    }
    std::vector<engine::Lease> home;
    home.reserve(crew_.capacity());
    for (std::size_t k = 0; k < crew_.capacity(); ++k) {
      home.push_back(co_await crew_.acquire(kFirst));
      off_.add(sim_.now(), 1);
    }
    // Back when the next window opens (at once, if one finished its work after it opened).
    co_await sim_.delay(calendar_.next_start(sim_.now()) - sim_.now());
    off_.add(sim_.now(), -double(home.size()));
    home.clear();
  }
}

}  // namespace cropline::models
