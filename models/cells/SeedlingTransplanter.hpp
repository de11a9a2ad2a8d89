#pragma once

#include <array>
#include <string>
#include <vector>

#include "models/cells/CropCell.hpp"
#include "models/crops/SeedlingCrop.hpp"
#include "models/equipment/Gantry.hpp"

namespace cropline::models {

// The seedling transplanting workcell: an X-Y gantry of belt actuators with the four-pin
// gripper, a chain conveyor that brings plug trays row by row and one that brings the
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
class SeedlingTransplanter final : public CropCell {
 public:
  enum class PickingOrder { row_major, serpentine, optimized };
  static constexpr std::array kPickingOrders = {PickingOrder::row_major, PickingOrder::serpentine,
                                                PickingOrder::optimized};
  struct Spec {
    std::string name;
    SeedlingCrop::Spec crop;
    AxisLimits x{3.0, 30.0, 500.0}, y{3.0, 30.0, 500.0};  // assumed servo belt axes
    double hover_m = 0.20;       // clearance over tray and pots (seedlings up to 200 mm)
    double cell_depth_m = 0.05;  // down into the plug cell
    double pot_depth_m = 0.05;   // down into the destination cell
    double pin_time_s = 0.15;    // pins in / out
    double transfer_m = 0.40;    // tray to destination row, horizontally
    int destination_per_row = 5;
    double tray_index_s = 1.0, pot_index_s = 1.0;
    bool parameter_uncertainty = false;
    PickingOrder picking_order = PickingOrder::row_major;
    double pot_pitch_m = 0.056;  // 50-cell destination tray, 280 mm across 5 pots
    bool ideal = false;          // every seedling is transplanted (deterministic runs)
  };

  SeedlingTransplanter(engine::Simulation& sim, Spec spec, FlowStats& flow);

  double period() const { return 60.0 / spec_.crop.frequency_per_min; }
  struct Segments {
    double approach_grasp, transfer, plant, back;
    double total() const { return approach_grasp + transfer + plant + back; }
  };
  // Segment times of the i-th seedling (i counts from 0 over the whole run).
  const Segments& segments(std::uint64_t i) const { return segments_[i % segments_.size()]; }
  const SeedlingCrop& crop() const { return crop_; }

  // The picking plan: the tray column of each seedling over whole rows, repeating after
  // plan.size() seedlings, a whole number of tray rows and of destination rows.
  static std::vector<int> picking_plan(const Spec& spec);
  // Segment times of every seedling of a plan: seedling i picks column plan[i] and plants into
  // pot i mod destination_per_row (the plan holds whole destination rows).
  static std::vector<Segments> plan_segments(const Spec& spec, const std::vector<int>& plan);
  static int cells_per_row(const Spec& spec) {
    return SeedlingCrop::cells_per_row(spec.crop.tray_cells);
  }
  const std::vector<int>& plan() const { return plan_; }
  static const char* order_name(PickingOrder order);

 private:
  engine::Process run() override;

  Spec spec_;
  SeedlingCrop crop_;
  std::vector<int> plan_;
  std::vector<Segments> segments_;  // of each seedling of the plan
  engine::RandomStream outcomes_;
};

}  // namespace cropline::models
