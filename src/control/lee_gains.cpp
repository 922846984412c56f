#include "quadmc/control/geometric/lee_gains.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace quadmc {

template <>
void LeeGainsT<double>::validate() const {
  auto check = [](double v, const char* key) {
    if (std::isfinite(v) && v > 0.0) return;
    std::ostringstream os;
    os << "gains.lee." << key << " = " << v << " violates " << key << " > 0";
    throw std::invalid_argument(os.str());
  };
  check(kx_per_kg, "kx");
  check(kv_per_kg, "kv");
  check(kR, "kR");
  check(kW, "kW");
}

LeeGains lee_gains_for_preset(const VehicleParams& v) {
  const double scale =
      0.5 * (v.inertia_kgm2.x() + v.inertia_kgm2.y()) / kLee2010MeanInertia;
  LeeGains g;
  g.kR = 8.81 * scale;
  g.kW = 2.54 * scale;
  return g;
}

}  // namespace quadmc
