#pragma once
/// @file
/// Counter-based standard normal deviates inside the time-step loop, for a double (the
/// scalar engine) or a batch of lanes (docs/design.md, "Sensors"): deviate i of lane l is
/// counter_normal's Box-Muller (math/counter_normal.hpp) on the same two words of stream
/// seed[l], with the logarithm and cosine of the instruction-set path (math/simd.hpp)
/// in place of glibc's. A lane gets the same bits in either engine and at any lane
/// count; the batch hashes, converts and transforms its W lanes per instruction. Its
/// values are counter_normal's to a few units in the last place (Highway's log: 1 ULP,
/// cos: 3 ULP).

#include <cstdint>
#include <numbers>
#include <type_traits>

#include "quadmc/math/counter_normal.hpp"
#include "quadmc/math/scalar.hpp"

namespace quadmc::qm {

/// Standard normal deviate i of the counter stream seed[l] of each lane l of S (seed
/// holds width<S> words).
template <class S>
inline S lane_normal(const std::uint64_t* seed, std::uint64_t i) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if constexpr (std::is_same_v<S, double>) {
    const double u1 = counter_unit(counter_word(seed[0], 2 * i));
    const double u2 = counter_unit(counter_word(seed[0], 2 * i + 1));
    return std::sqrt(-2.0 * qm::log(u1)) * qm::cos(kTwoPi * u2);
  } else {
    using M = typename S::MathType;
    const S u1 = M::template counter_units<S>(seed, splitmix_mix(2 * i));
    const S u2 = M::template counter_units<S>(seed, splitmix_mix(2 * i + 1));
    return qm::sqrt(-2.0 * qm::log(u1)) * qm::cos(kTwoPi * u2);
  }
}

}  // namespace quadmc::qm
