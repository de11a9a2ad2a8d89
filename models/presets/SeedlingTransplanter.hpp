#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/Quantity.hpp"
#include "models/cells/WorkcellSpec.hpp"
#include "models/crops/SeedlingCrop.hpp"
#include "models/equipment/Gantry.hpp"
#include "models/equipment/LinearAxis.hpp"
#include "models/line/ComponentKind.hpp"
#include "models/line/ComponentSpec.hpp"

namespace cropline::models {

// The seedling paper's transplanting workcell, as a preset: the parameters a
// `seedling_transplanter` component takes, and the workcell description (describe) that the
// line builds and the scheduler analyses from them. An X-Y gantry of belt actuators with the
// four-pin gripper, a chain conveyor that brings plug trays row by row and one that brings the
// destination trays (50-cell, 10 x 5) row by row. A cycle per seedling: approach and grasp
// (down into the cell, pins in, up), transfer, plant (down, release, up), return over the next
// cell. The controller paces cycles at 60 / frequency s; the gantry must fit its moves into
// that (a frequency it cannot reach is refused). After the last cell of a tray row has been
// grasped the tray conveyor indexes, and after the last pot of a destination row has been
// planted the pot conveyor indexes; each overlaps the gantry's other moves and delays the
// next approach or plant only if it is not done in time.
//
// The cells of a tray row are picked in a picking order; pots of a destination row sit one
// pot pitch apart along the transfer direction and are planted in turn. Which cell goes to
// which pot therefore depends on the order, and so do the gantry's moves.
class SeedlingTransplanter final {
 public:
  enum class PickingOrder { row_major, serpentine, optimized };
  static constexpr std::array kPickingOrders = {PickingOrder::row_major, PickingOrder::serpentine,
                                                PickingOrder::optimized};
  struct Spec {
    std::string name;
    SeedlingCrop::Spec crop;
    // Assumed servo belt axes (the paper gives 400 W, 3000 rpm, S-curve, not the limits).
    LinearAxis x{engine::units::m_per_s(3.0), engine::units::m_per_s2(30.0),
                 engine::units::m_per_s3(500.0)};
    LinearAxis y{engine::units::m_per_s(3.0), engine::units::m_per_s2(30.0),
                 engine::units::m_per_s3(500.0)};
    engine::Length hover = engine::units::m(0.20);        // clearance over tray and pots (seedlings
                                                          // up to 200 mm)
    engine::Length cell_depth = engine::units::m(0.05);   // down into the plug cell
    engine::Length pot_depth = engine::units::m(0.05);    // down into the destination cell
    engine::Time pin_time = engine::Time::seconds(0.15);  // pins in / out
    engine::Length transfer = engine::units::m(0.40);     // tray to destination row
    int destination_per_row = 5;
    engine::Time tray_index = engine::Time::seconds(1.0), pot_index = engine::Time::seconds(1.0);
    PickingOrder picking_order = PickingOrder::row_major;
    engine::Length pot_pitch = engine::units::m(0.056);  // 50-cell tray, 280 mm across 5 pots
    // The gantry's failure modes (`breakdowns`, `[[component.failure_mode]]`); none: it does
    // not fail.
    std::vector<BreakdownSpec> gantry_breakdowns = {};
    // The spec as a component of a line (LineSpec::components).
    operator ComponentSpecPtr() const;
  };
  // Builds a Workcell from describe(spec).
  static const ComponentKind& kind();

  struct Activity {
    static constexpr const char* start = "cycle start";
    static constexpr const char* index = "index";
    static constexpr const char* approach = "approach and grasp";
    static constexpr const char* transfer = "transfer";
    static constexpr const char* plant = "plant";
    static constexpr const char* back = "return";
  };

  static double period_of(const Spec& spec) { return 60.0 / spec.crop.frequency.per_min(); }
  struct Segments {
    double approach_grasp, transfer, plant, back;
    double total() const { return approach_grasp + transfer + plant + back; }
  };

  // The picking plan: the tray column of each seedling over whole rows, repeating after
  // plan.size() seedlings, a whole number of tray rows and of destination rows.
  static std::vector<int> picking_plan(const Spec& spec);
  // Segment times of every seedling of a plan: seedling i picks column plan[i] and plants into
  // pot i mod destination_per_row (the plan holds whole destination rows).
  static std::vector<Segments> plan_segments(const Spec& spec, const std::vector<int>& plan);
  static int cells_per_row(const Spec& spec) {
    return SeedlingCrop::cells_per_row(spec.crop.tray_cells);
  }
  static const char* order_name(PickingOrder order);
  // The machine as a workcell description, the picking plan unrolled: for each seedling of
  // the plan the gantry starts a cycle (taking the plant, as the controller starts its period),
  // approaches and grasps, transfers, plants (the outcome, delivering a good seedling) and
  // returns over the next cell; the controller paces a period from each start to the next, a
  // lag on the next start's wait (left out with `paced` false: the cycle the gantry and the
  // conveyors could reach); the
  // tray conveyor indexes after each tray row's last grasp and holds the next approach, the pot
  // conveyor after each destination row's last plant and holds the next plant. Throws
  // std::invalid_argument for a spec with problems.
  static WorkcellSpec describe(const Spec& spec, bool paced = true);
  // What the cell cannot run with, by scenario key; empty for a valid spec. With `paced`
  // false, whether the gantry keeps the controller's pace is not asked.
  static std::vector<std::pair<std::string, std::string>> problems(const Spec& spec,
                                                                   bool paced = true);

 private:
  // Whether the gantry, at its plan's segment times, keeps the controller's pace.
  static std::optional<std::pair<std::string, std::string>> pace_problem(
      const Spec& spec, const std::vector<Segments>& segments);
};

inline SeedlingTransplanter::Spec::operator ComponentSpecPtr() const {
  return make_spec<SeedlingTransplanter>(*this);
}

}  // namespace cropline::models
