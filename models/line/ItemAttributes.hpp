#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "models/equipment/AttributeDraw.hpp"

namespace cropline::models {

struct LineSpec;

// The attributes items of a line carry, gathered from the sources and stations that give them,
// in the order the line first names them (an item's Item::attributes holds one value each).
class ItemAttributes {
 public:
  struct Attribute {
    std::string name;
    std::vector<std::string> values;
  };

  // Throws LineError when two components give one attribute different values, or the line
  // names more attributes than an item carries.
  explicit ItemAttributes(const LineSpec& spec);

  const std::vector<Attribute>& all() const { return all_; }
  std::optional<std::size_t> index_of(const std::string& name) const;
  // The attributes a source or station gives, or nullptr for another kind.
  static const std::vector<AttributeDraw>* given_by(const LineSpec& spec, std::size_t component);
  // The values of a crop cell's outcome attribute: "good", then its crop's ways of failing (an
  // item's value is its Verdict::failure); empty for a component that is no crop cell.
  static std::vector<std::string> outcome_values(const LineSpec& spec, std::size_t component);

 private:
  std::vector<Attribute> all_;
};

}  // namespace cropline::models
