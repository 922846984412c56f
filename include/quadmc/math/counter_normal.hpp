#pragma once
/// @file
/// Counter-based standard normal deviates (docs/design.md, "Wind and drag", "Sensors"):
/// deviate i of stream `seed` is a pure function of (seed, i), so a simulation draws the
/// same noise whatever the thread, shard or order of evaluation.

#include <cmath>
#include <cstdint>
#include <numbers>

namespace quadmc {

/// splitmix64's finaliser: a bijection of 64-bit words with good avalanche.
inline std::uint64_t splitmix_mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Word i of the counter-based stream `seed`.
inline std::uint64_t counter_word(std::uint64_t seed, std::uint64_t i) {
  return splitmix_mix(seed ^ splitmix_mix(i));
}

/// Uniform deviate in (0, 1) from a word (53 bits, never 0 or 1).
inline double counter_unit(std::uint64_t w) {
  return (static_cast<double>(w >> 11) + 0.5) * 0x1.0p-53;
}

/// Standard normal deviate i of stream `seed` (Box-Muller on words 2i and 2i + 1, the
/// cosine branch).
inline double counter_normal(std::uint64_t seed, std::uint64_t i) {
  const double u1 = counter_unit(counter_word(seed, 2 * i));
  const double u2 = counter_unit(counter_word(seed, 2 * i + 1));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace quadmc
