#pragma once

#include <vector>

#include "engine/Process.hpp"
#include "engine/Resource.hpp"
#include "engine/Simulation.hpp"
#include "engine/TimeWeighted.hpp"
#include "models/equipment/ShiftCalendar.hpp"

namespace cropline::models {

// A crew's working hours: when a window closes each of its people goes home once done with
// what they are doing (the calendar takes them ahead of any station waiting), and all come
// back when the next window opens. What the crew reports as at work leaves out the people
// the calendar holds.
class CrewCalendar {
 public:
  // `crew` must serve by priority (engine::Resource::Discipline::priority).
  CrewCalendar(engine::Simulation& sim, engine::Resource& crew, ShiftCalendar calendar);
  CrewCalendar(const CrewCalendar&) = delete;
  CrewCalendar& operator=(const CrewCalendar&) = delete;

  void start();
  void reset(engine::Time now) { off_.reset(now); }
  // Time-average people the calendar holds off work over the window.
  double mean_off(engine::Time now) const { return off_.mean(now); }

 private:
  engine::Process run();

  engine::Simulation& sim_;
  engine::Resource& crew_;
  ShiftCalendar calendar_;
  engine::TimeWeighted off_;
  engine::Process process_;
};

}  // namespace cropline::models
