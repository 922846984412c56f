#pragma once
/// @file
/// `asmc2` (dissertation 7.3, (7.22d)): u = -lambda x' - K^ sgn(s), adaptation law 2
/// (Plestan) K^' = gamma |s| sign(|s| - eps) if K^ > mu, else mu.

#include "quadmc/control/adaptive_gain.hpp"
#include "quadmc/control/smc_law.hpp"

namespace quadmc::smc2 {

struct Asmc2 {
  static constexpr const char* kName = "asmc2";
  template <class S>
  static S command(const SmcGains& g, const S& K_hat, const S& x1, const S& x2) {
    return -g.lambda * x2 - K_hat * g.switching(smc_surface(g, x1, x2));
  }
  template <class S>
  static void update(S& K_hat, const SmcGains& g, const S& s, double dt) {
    plestan_update(K_hat, s, g.gamma, g.epsilon, g.mu, dt);
  }
};

}  // namespace quadmc::smc2
