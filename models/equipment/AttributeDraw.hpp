#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/RandomStream.hpp"

namespace cropline::models {

class ParameterReader;

// An item attribute (grade, size class, variety) that a source gives each item it makes, or
// a station each item it works on (a grading table): one of `values`, drawn by `weights`.
struct AttributeDraw {
  std::string name;
  std::vector<std::string> values;
  std::vector<double> weights;  // one per value, positive; normalised when drawn

  // The [[component.attribute]] tables of a component; nullopt when one has a problem, which
  // the reader has reported.
  static std::optional<std::vector<AttributeDraw>> read(ParameterReader& r);
  // The index of the value drawn.
  std::uint8_t draw(engine::RandomStream& rng) const;
};

}  // namespace cropline::models
