#pragma once

#include <cstdint>
#include <string_view>

#include <pcg_random.hpp>

namespace cropline::engine {

// An independent random stream (PCG64, 2^128 period) identified by (master seed, replication,
// stream name). The name is hashed, not counted, so adding a component with a new stream
// never changes the draws of another: what-if scenarios share common random numbers.
class RandomStream {
 public:
  RandomStream(std::uint64_t seed, std::uint64_t replication, std::string_view name);
  // Move-only: a copy would repeat the same numbers, two components in lockstep.
  RandomStream(RandomStream&&) noexcept = default;
  RandomStream& operator=(RandomStream&&) noexcept = default;
  RandomStream(const RandomStream&) = delete;
  RandomStream& operator=(const RandomStream&) = delete;

  std::uint64_t next_u64() { return engine_(); }
  // Uniform on [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform on (0, 1): safe for inverse distribution functions at both ends.
  double uniform_open01() { return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53; }
  bool bernoulli(double p) { return uniform01() < p; }

  // 64-bit FNV-1a of a name; stable across platforms and compilers.
  static std::uint64_t hash_name(std::string_view name);

 private:
  pcg64 engine_;
};

}  // namespace cropline::engine
