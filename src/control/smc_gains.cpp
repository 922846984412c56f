#include "quadmc/control/smc_gains.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace quadmc {

void SmcGains::validate() const {
  auto fail = [](const char* key, double v, const char* what) {
    std::ostringstream os;
    os << "gains.smc." << key << " = " << v << " violates " << what;
    throw std::invalid_argument(os.str());
  };
  if (!(std::isfinite(lambda) && lambda > 0.0)) fail("lambda", lambda, "lambda > 0");
  if (!(std::isfinite(lambda2) && lambda2 >= 0.0))
    fail("lambda2", lambda2, "lambda2 >= 0");
  if (!(std::isfinite(K) && K >= 0.0)) fail("K", K, "K >= 0");
  if (!(std::isfinite(gamma) && gamma >= 0.0)) fail("gamma", gamma, "gamma >= 0");
  if (!(std::isfinite(mu) && mu > 0.0)) fail("mu", mu, "mu > 0");
  if (!(std::isfinite(epsilon) && epsilon > 0.0)) fail("epsilon", epsilon, "epsilon > 0");
  if (!(std::isfinite(switching.width) && switching.width > 0.0))
    fail("width", switching.width, "width > 0");
}

}  // namespace quadmc
