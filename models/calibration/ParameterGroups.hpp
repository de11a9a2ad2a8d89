#pragma once

#include <cstddef>
#include <cstdint>

#include "models/calibration/ParameterGroup.hpp"

namespace cropline::models {

// A set of parameter groups: those drawn from their posterior in a replication, or those the
// crops of a line use.
class ParameterGroups {
 public:
  constexpr ParameterGroups() = default;
  static constexpr ParameterGroups all() { return ParameterGroups((1u << kParameterGroups) - 1); }
  static constexpr ParameterGroups only(ParameterGroup g) {
    return ParameterGroups(1u << static_cast<std::size_t>(g));
  }
  static constexpr ParameterGroups from_bits(std::uint32_t bits) { return ParameterGroups(bits); }

  constexpr bool has(ParameterGroup g) const { return (bits_ >> static_cast<std::size_t>(g)) & 1u; }
  constexpr bool empty() const { return bits_ == 0; }
  constexpr std::uint32_t bits() const { return bits_; }
  constexpr ParameterGroups operator|(ParameterGroups o) const {
    return ParameterGroups(bits_ | o.bits_);
  }
  constexpr bool operator==(const ParameterGroups&) const = default;

 private:
  constexpr explicit ParameterGroups(std::uint32_t bits) : bits_(bits) {}
  std::uint32_t bits_ = 0;
};

}  // namespace cropline::models
