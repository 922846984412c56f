#pragma once
/// @file
/// Gains of the nested-saturation translational laws (`[gains.translational]`), by
/// saturation level i = 1, 2, 3 (sigma1 innermost) and axis. Defaults: dissertation
/// ch. 8. The laws themselves: control/translational/teel.hpp, robust_teel.hpp.

#include <array>

#include "quadmc/math/saturation.hpp"
#include "quadmc/math/switching.hpp"

namespace quadmc {

/// Sign of the inner sliding terms of the robust law.
enum class InnerSign {
  kTheorem,    ///< `theorem`: the sign the dissertation's own theorem requires (+)
  kAsPrinted,  ///< `as_printed`: the sign printed in (5.20)/(5.24) (erratum 2)
};

/// Gains of one axis by saturation level i = 1, 2, 3 (sigma1 innermost), in scalar type
/// S (double; a batch type holding each lane's sampled gains in the batched engine).
template <class S = double>
struct NestedSaturationAxisT {
  std::array<SaturationLevelT<S>, 3> level{
      {{1.2, 3.0}, {1.2, 3.0}, {1.2, 3.0}}};  ///< (L_i, M_i) [m/s^2]
  std::array<S, 3> k{0.5, 0.3, 1.5};  ///< sliding-term magnitudes k_i >= 0 (rteel only)
};
using NestedSaturationAxis = NestedSaturationAxisT<double>;

/// Parameters of the law on three axes (x, y, z). Defaults: dissertation ch. 8.
template <class S = double>
struct NestedSaturationParamsT {
  std::array<NestedSaturationAxisT<S>, 3> axis{};
  SaturationKind saturation{SaturationKind::kExp};
  SwitchingT<S> switching{SwitchingKind::kTanh, 0.001};  ///< width [m/s]
  InnerSign inner_sign{InnerSign::kTheorem};
  /// Throws std::invalid_argument naming `gains.translational.<key>`: 0 < L_i <= M_i,
  /// k_i >= 0, width > 0.
  void validate() const;
};
template <>
void NestedSaturationParamsT<double>::validate() const;
using NestedSaturationParams = NestedSaturationParamsT<double>;

}  // namespace quadmc
