#pragma once
/// @file
/// Gains of the sliding-mode laws of the smc2 example plant (`[gains.smc]`, dissertation
/// 7.3-7.4). The laws: control/smc_law.hpp (common part) and control/smc2/*.hpp.

#include "quadmc/math/switching.hpp"

namespace quadmc {

/// Gains of the smc2 laws. Defaults: dissertation 7.3-7.4.
struct SmcGains {
  double lambda{2.0};   ///< lambda (smc, asmc) / lambda1 (sbs) [1/s]
  double lambda2{0.5};  ///< lambda2 of sbs1 [1/s]
  double K{6.5};        ///< fixed gain (smc, sbs), K^(0) (asmc)
  double gamma{5.0};    ///< adaptation rate
  double mu{0.01};      ///< asmc2 lower bound of K^
  double epsilon{0.1};  ///< asmc2 boundary |s| = eps
  Switching switching{SwitchingKind::kTanh, 0.1};  ///< sgn; width 0.1 = tanh(10 s)
  void validate() const;  ///< throws std::invalid_argument naming `gains.smc.<key>`
};

}  // namespace quadmc
