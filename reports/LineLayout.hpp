#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "models/cells/WorkcellSpec.hpp"
#include "models/line/LineSpec.hpp"

namespace cropline::reports {

// Where a replay draws each component of a line, in page pixels: where the scenario gives a
// `position` (metres, at 100 px a metre), there; the others left to right along the line's
// graph, each in the column of its longest path from a source, stacked within the column, so
// that no two boxes overlap. Conveyors are drawn to length; a workcell's box holds its places,
// projected onto the floor (x, y) and scaled to fit.
class LineLayout {
 public:
  static constexpr double kPixelsPerMetre = 100;

  struct Place {
    std::string name;
    double x = 0, y = 0;  // page pixels
  };
  struct Box {
    std::string name, kind, role;
    double x = 0, y = 0, w = 0, h = 0;
    std::optional<double> length_m;       // a conveyor's
    std::optional<std::size_t> capacity;  // a buffer's or a conveyor's places
    std::size_t servers = 1;              // a station's
    bool scrap = false;                   // a reject bin (a sink with scrap = true)
    // A workcell's (or preset's) description and its places in the box.
    std::optional<models::WorkcellSpec> cell;
    std::vector<Place> places;
  };

  explicit LineLayout(const models::LineSpec& line);

  const std::vector<Box>& boxes() const { return boxes_; }
  // Transfers as pairs of box indices.
  const std::vector<std::array<std::size_t, 2>>& links() const { return links_; }
  double width() const { return width_; }
  double height() const { return height_; }

 private:
  std::vector<Box> boxes_;
  std::vector<std::array<std::size_t, 2>> links_;
  double width_ = 0, height_ = 0;
};

}  // namespace cropline::reports
