#include "quadmc/control/attitude_gains.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace quadmc {

template <>
void AttitudeGainsT<double>::validate() const {
  auto fail = [](const std::string& key, double v, const char* what) {
    std::ostringstream os;
    os << "gains.attitude." << key << " = " << v << " violates " << what;
    throw std::invalid_argument(os.str());
  };
  for (int i = 0; i < 3; ++i) {
    auto key = [i](const char* name) {
      std::string k = name;
      k += '_';
      k += static_cast<char>('1' + i);
      return k;
    };
    if (!(std::isfinite(lambda1[i]) && lambda1[i] > 0.0))
      fail(key("lambda1"), lambda1[i], "lambda1 > 0");
    if (!(std::isfinite(lambda2[i]) && lambda2[i] > 0.0))
      fail(key("lambda2"), lambda2[i], "lambda2 > 0");
    if (!(std::isfinite(lambda3[i]) && lambda3[i] >= 0.0))
      fail(key("lambda3"), lambda3[i], "lambda3 >= 0");
    if (!(std::isfinite(K[i]) && K[i] >= 0.0)) fail(key("K"), K[i], "K >= 0");
  }
  if (!(std::isfinite(gamma) && gamma >= 0.0)) fail("gamma", gamma, "gamma >= 0");
  if (!(std::isfinite(mu) && mu > 0.0)) fail("mu", mu, "mu > 0");
  if (!(std::isfinite(epsilon) && epsilon > 0.0)) fail("epsilon", epsilon, "epsilon > 0");
  if (!(std::isfinite(switching.width) && switching.width > 0.0))
    fail("width", switching.width, "width > 0");
}

}  // namespace quadmc
