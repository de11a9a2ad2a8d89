#pragma once

#include <string_view>
#include <vector>

namespace cropline::models {

// The papers' tables (models/data/*.csv), compiled into the library so that calibration never
// depends on where the program runs from.
class EmbeddedData {
 public:
  // The text of one table by file name; throws std::out_of_range for an unknown name.
  static std::string_view file(std::string_view name);
  static std::vector<std::string_view> names();
};

}  // namespace cropline::models
