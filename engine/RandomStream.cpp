#include "engine/RandomStream.hpp"

namespace cropline::engine {
namespace {

// SplitMix64 finaliser: spreads nearby keys (replication 0, 1, 2...) across the seed space.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

pcg64 make_engine(std::uint64_t seed, std::uint64_t replication, std::uint64_t name_hash) {
  const std::uint64_t k0 = mix(seed ^ mix(replication ^ mix(name_hash)));
  const std::uint64_t k1 = mix(k0);
  const std::uint64_t k2 = mix(k1);
  const std::uint64_t k3 = mix(k2);
  const pcg_extras::pcg128_t state = (static_cast<pcg_extras::pcg128_t>(k0) << 64) | k1;
  const pcg_extras::pcg128_t stream = (static_cast<pcg_extras::pcg128_t>(k2) << 64) | k3;
  return pcg64(state, stream);
}

}  // namespace

RandomStream::RandomStream(std::uint64_t seed, std::uint64_t replication, std::string_view name)
    : engine_(make_engine(seed, replication, hash_name(name))) {}

std::uint64_t RandomStream::hash_name(std::string_view name) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace cropline::engine
