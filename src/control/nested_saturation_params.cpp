#include "quadmc/control/nested_saturation_params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace quadmc {

template <>
void NestedSaturationParamsT<double>::validate() const {
  const char* axes = "xyz";
  for (int a = 0; a < 3; ++a) {
    for (int i = 0; i < 3; ++i) {
      const SaturationLevel& lv = axis[a].level[i];
      auto fail = [&](const char* key, double v, const char* what) {
        std::ostringstream os;
        os << "gains.translational." << key << "_" << (i + 1) << " = " << v << " (axis "
           << axes[a] << ") violates " << what;
        throw std::invalid_argument(os.str());
      };
      if (!(std::isfinite(lv.M) && lv.M > 0.0)) fail("M", lv.M, "M > 0");
      if (!(std::isfinite(lv.L) && lv.L > 0.0)) fail("L", lv.L, "L > 0");
      if (lv.L > lv.M) {
        std::ostringstream os;
        os << "gains.translational.L_" << (i + 1) << " = " << lv.L
           << " exceeds gains.translational.M_" << (i + 1) << " = " << lv.M << " (axis "
           << axes[a] << "): a saturation function needs L <= M";
        throw std::invalid_argument(os.str());
      }
      const double k = axis[a].k[i];
      if (!(std::isfinite(k) && k >= 0.0))
        fail("K", k, "K >= 0 (magnitudes; see inner_sign)");
    }
  }
  if (!(std::isfinite(switching.width) && switching.width > 0.0)) {
    std::ostringstream os;
    os << "gains.translational.width = " << switching.width << " violates width > 0";
    throw std::invalid_argument(os.str());
  }
}

}  // namespace quadmc
