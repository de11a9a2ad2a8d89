#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "engine/QuantityDistribution.hpp"
#include "engine/Time.hpp"
#include "models/crops/BroccoliCrop.hpp"
#include "models/crops/KaleCrop.hpp"
#include "models/crops/SeedlingCrop.hpp"
#include "models/equipment/BreakdownSpec.hpp"

namespace cropline::models {

// A workcell described as data: the equipment it owns (resources) and its cycle, the
// operations each resource performs, in order, every cycle or every N-th, with what each
// waits for. One description gives both the simulation (one process per resource) and the
// timed event graph of `cropline schedule` (see WorkcellPlan, which unrolls it).
struct WorkcellSpec {
  // An operation waits for the end of another's run `cycles_back` cycles before this one (0:
  // in this cycle); a wait on a cycle in which that operation does not run is no wait.
  struct Wait {
    Wait(std::size_t op = 0, std::uint32_t back = 0, engine::Time lag_time = {},
         std::string by = "lag")
        : operation(op), cycles_back(back), lag(lag_time), lag_by(std::move(by)) {}
    std::size_t operation;
    std::uint32_t cycles_back;
    // The waiting operation starts no sooner than this after the awaited one ends (a
    // controller's pace: the next cycle's start a period after this one's), and who keeps
    // that time, as the schedule names it.
    engine::Time lag;
    std::string lag_by;
  };
  struct Operation {
    std::string name;
    std::size_t resource = 0;
    // Constant for a cell that can be scheduled; any distribution for the simulation.
    engine::TimeDistribution duration =
        engine::TimeDistribution::canonical(engine::Distribution::constant(0));
    // Runs in cycles every-1, 2 every-1, ...: after every `every` cycles of the cell.
    std::uint32_t every = 1;
    bool takes = false;  // takes `items` items from the cell's input as it starts
    bool delivers =
        false;  // hands the oldest `items` items the cell holds to its output as it ends
    // Items taken, delivered or decided at once (K slots of a head acting together).
    std::uint32_t items = 1;
    // Performed `repeat` times in a row each time it runs (K slots one after another), each
    // repetition on its own items, with a `shift` of the resource between repetitions.
    std::uint32_t repeat = 1;
    engine::TimeDistribution shift =
        engine::TimeDistribution::canonical(engine::Distribution::constant(0));
    std::vector<Wait> after;
    // A move of a gantry between two places (their indices): the duration is the gantry's.
    std::optional<std::array<std::size_t, 2>> move;
    // Zones (their indices) the resource holds from the start of `enters` to the end of the
    // next operation of it that `leaves`.
    std::optional<std::size_t> enters, leaves;
    // The operation whose end decides the outcome of the oldest undecided item the cell holds,
    // drawn from the cell's crop model; a failed item is not delivered.
    bool outcome = false;
    // A grasp's failure policy: failed items are grasped again, up to `retries` more rounds,
    // each round taking the operation's duration again and `retry_time` (re-opening,
    // re-positioning). The outcomes are drawn as the operation starts, since they set its length.
    std::uint32_t retries = 0;
    engine::Time retry_time;
    // Stop for clearing: when any of the operation's items has failed (after its retries), the
    // cell stops this long to clear it, and the operation ends that much later.
    std::optional<engine::Time> clearing_time;
  };
  // The calibrated crop model bound to the outcome operations, if any.
  struct Crop {
    enum class Kind { none, kale, broccoli, seedling };
    Kind kind = Kind::none;
    KaleCrop::Spec kale = KaleCrop::mature_greenhouse();
    // A kale retry's failure probabilities are this times the first grasp's (1: independent).
    double retry_failure_factor = 1.0;
    engine::LengthDistribution ball_diameter = BroccoliCrop::paper_diameters();
    double field_failure_factor = 1.0;
    SeedlingCrop::Spec seedling;
  };
  struct Place {
    std::string name;
    std::array<double, 3> at{};  // metres
  };
  // How a resource moves between places, for the operations that are moves (SI units, angles
  // in degrees as a scenario gives them). A resource without is given by durations alone.
  struct Kinematics {
    enum class Kind { tool_arm, joint_arm, gantry };
    Kind kind = Kind::gantry;
    // tool_arm and gantry: the tool's or each axis's limits; an infinite jerk is trapezoidal.
    double speed = 0, acceleration = 0, jerk = std::numeric_limits<double>::infinity();
    bool sequential = false;                      // gantry: one axis after another
    std::optional<std::array<double, 3>> travel;  // gantry: the axes' lengths
    // joint_arm: two revolute joints in the horizontal plane and a vertical axis.
    double link1 = 0, link2 = 0, joint_speed_deg = 0, joint_acceleration_deg = 0,
           vertical_speed = 0, vertical_acceleration = 0;
  };

  std::string name;
  std::vector<std::string> resources;
  // Each resource's failure modes (its `breakdowns`, then its further failure modes), all on
  // one clock; an operation a failure interrupts resumes after the repair. Empty: it does not
  // fail.
  std::vector<std::vector<BreakdownSpec>> breakdowns;
  std::vector<std::optional<Kinematics>> kinematics;  // per resource, or none for any
  std::vector<Place> places;
  // Space that one resource at a time may occupy; occupations take turns in the plan's order.
  std::vector<std::string> zones;
  Crop crop;
  std::vector<Operation> operations;  // each resource's in the order it performs them
};

}  // namespace cropline::models
