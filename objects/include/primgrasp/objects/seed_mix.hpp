#pragma once
/// Seeds derived from a seed and indices (object, trial, sample, ...) for deterministic
/// randomness at any thread count: each task seeds its own generator from what it is, never
/// from the order tasks run in.
#include <cstdint>

namespace primgrasp {

/// SplitMix64's finaliser: neighbouring inputs give well-separated seeds, so
/// mix_seed(mix_seed(seed) ^ index) seeds unrelated streams for index 0, 1, 2...
inline std::uint64_t mix_seed(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace primgrasp
