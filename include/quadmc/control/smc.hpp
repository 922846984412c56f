#pragma once
/// @file
/// Sliding-mode laws of the dissertation's second-order example (ch. 7)
///   x'' = I sin x + delta(t) + u,  s = x' + lambda x:
///   smc   (7.12): u = -lambda x' - K sgn(s)
///   asmc1 (7.22c): u = -lambda x' - K^ sgn(s),  K^' = gamma |s|
///   asmc2 (7.22d): same u,  K^' = gamma |s| sign(|s| - eps) if K^ > mu, else mu
///   sbs1  (7.37a): u = -(1 + l1 l2) x1 - (l1 + l2) x2 - K sgn(x2 + l1 x1)
///   sbs2  (7.35) : u = -l1 x2 - K sgn(x2 + l1 x1)   (erratum 7: no "- 1", no -l1^2 x1)

#include <cmath>
#include <string>

#include "quadmc/math/switching.hpp"

namespace quadmc {

/// Law of the smc2 plant.
enum class SmcLaw { kSmc, kAsmc1, kAsmc2, kSbs1, kSbs2 };
std::string smc_law_name(SmcLaw l);

/// Gains of the smc2 laws. Defaults: dissertation 7.3-7.4.
struct SmcGains {
  double lambda{2.0};   ///< lambda (smc, asmc) / lambda1 (sbs)
  double lambda2{0.5};  ///< lambda2 of sbs1
  double K{6.5};        ///< fixed gain (smc, sbs), K^(0) (asmc)
  double gamma{5.0};    ///< adaptation rate
  double mu{0.01};      ///< asmc2 lower bound of K^
  double epsilon{0.1};  ///< asmc2 boundary |s| = eps
  Switching switching{SwitchingKind::kTanh, 0.1};  ///< sgn; width 0.1 = tanh(10 s)
  void validate() const;  ///< throws std::invalid_argument naming `gains.smc.<key>`
};

/// Mutable state of an smc2 law (adaptive gain).
struct SmcState {
  double gain{NAN};  ///< K^ (asmc) or K (fixed-gain laws)
};

/// Sliding variable the law switches on.
template <SmcLaw L>
inline double smc_surface(const SmcGains& g, double x1, double x2) {
  return x2 + g.lambda * x1;
}

/// Control u of law L at state (x1, x2).
template <SmcLaw L>
inline double smc_command(const SmcGains& g, const SmcState& st, double x1, double x2) {
  const double s = smc_surface<L>(g, x1, x2);
  if constexpr (L == SmcLaw::kSmc) {
    return -g.lambda * x2 - g.K * g.switching(s);
  } else if constexpr (L == SmcLaw::kAsmc1 || L == SmcLaw::kAsmc2) {
    return -g.lambda * x2 - st.gain * g.switching(s);
  } else if constexpr (L == SmcLaw::kSbs1) {
    return -(1.0 + g.lambda * g.lambda2) * x1 - (g.lambda + g.lambda2) * x2 -
           g.K * g.switching(s);
  } else {
    return -g.lambda * x2 - g.K * g.switching(s);
  }
}

/// Advances the adaptive gain by dt [s] (explicit Euler; asmc2 projected onto K^ >= mu).
template <SmcLaw L>
inline void smc_update(SmcState& st, const SmcGains& g, double s, double dt) {
  const double a = std::fabs(s);
  if constexpr (L == SmcLaw::kAsmc1) {
    st.gain += dt * g.gamma * a;
  } else if constexpr (L == SmcLaw::kAsmc2) {
    const double rate =
        st.gain > g.mu
            ? g.gamma * a * (a > g.epsilon ? 1.0 : (a < g.epsilon ? -1.0 : 0.0))
            : g.mu;
    st.gain = std::fmax(st.gain + dt * rate, g.mu);
  }
}

}  // namespace quadmc
