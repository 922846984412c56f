#pragma once
/// @file
/// `asmc1` (dissertation 7.3, (7.22c)): u = -lambda x' - K^ sgn(s), adaptation law 1
/// (Huang) K^' = gamma |s|.

#include "quadmc/control/adaptive_gain.hpp"
#include "quadmc/control/smc_law.hpp"

namespace quadmc::smc2 {

struct Asmc1 {
  static constexpr const char* kName = "asmc1";
  template <class S>
  static S command(const SmcGains& g, const S& K_hat, const S& x1, const S& x2) {
    return -g.lambda * x2 - K_hat * g.switching(smc_surface(g, x1, x2));
  }
  template <class S>
  static void update(S& K_hat, const SmcGains& g, const S& s, double dt) {
    huang_update(K_hat, s, g.gamma, dt);
  }
};

}  // namespace quadmc::smc2
