#pragma once
/// @file
/// Theory conditions on the translational gains (DESIGN section 4), reported by
/// `quadmc check` as warnings: a user may study gains outside the theory on purpose.
///   Teel:        L_i < M_i,  M_i < L_{i+1}/2
///   robust law:  k3 > D,  k2 > k3 + D,  k1 > k2 + k3 + D,  2 k_i + M_i < L_{i+1}/2
///                (D = configured disturbance bound of the axis), inner_sign = theorem
///   no-overturn: g - M3z - k3z > max_t p_d''_z over the scenario's reference
/// plus a discrete-time check of the sliding attitude laws (K dt / width).

#include <string>
#include <vector>

#include "quadmc/sim/scenario.hpp"

namespace quadmc {

/// One evaluated condition.
struct TheoryCheck {
  std::string group;    ///< "teel", "robust", "overturn", "discrete"
  bool ok{true};        ///< condition holds
  std::string message;  ///< the condition with the numbers involved
};

/// Evaluates every condition that applies to the scenario's plant.
std::vector<TheoryCheck> check_theory(const Scenario& sc);

}  // namespace quadmc
