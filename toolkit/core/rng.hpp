#pragma once
// Seeded randomness. Every random choice takes its seed from a config; work
// split across threads derives one stream per item (not per thread) so results
// do not depend on the thread count.
#include <cstdint>
#include <random>
#include <string>

namespace tagalong {

using Rng = std::mt19937_64;

// SplitMix64 finaliser: decorrelates nearby seeds.
inline std::uint64_t mix_seed(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
// A seed for item `a` (and sub-item `b`) of a run seeded with `base`.
inline std::uint64_t derive_seed(std::uint64_t base, std::uint64_t a, std::uint64_t b = 0) {
  return mix_seed(mix_seed(mix_seed(base) ^ a) ^ (b * 0xd1342543de82ef95ULL));
}

// A stable 64-bit key for a name (FNV-1a), for derive_seed: std::hash's
// values may change between library versions, and a result's seed must not.
inline std::uint64_t name_key(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

}  // namespace tagalong
