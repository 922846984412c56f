#include "quadmc/control/command_filter.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace quadmc {

void CommandFilterParams::validate() const {
  auto check = [](double v, const char* key) {
    if (!(std::isfinite(v) && v > 0.0)) {
      std::ostringstream os;
      os << "gains.attitude." << key << " = " << v << " violates " << key << " > 0";
      throw std::invalid_argument(os.str());
    }
  };
  check(wn_rad_s, "filter_wn");
  check(zeta, "filter_zeta");
}

template <>
CommandFilterT<double>::CommandFilterT(const CommandFilterParams& p, double dt_s)
    : wn2_(p.wn_rad_s * p.wn_rad_s), two_zeta_wn_(2.0 * p.zeta * p.wn_rad_s) {
  // Augmented system [x, xd, u]' = [[0,1,0],[-wn2,-2 zeta wn, wn2],[0,0,0]] [x, xd, u].
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  A(0, 1) = 1.0;
  A(1, 0) = -wn2_;
  A(1, 1) = -two_zeta_wn_;
  A(1, 2) = wn2_;
  const Eigen::Matrix3d E = (A * dt_s).exp();
  phi_ = E.topLeftCorner<2, 2>();
  gamma_ = E.topRightCorner<2, 1>();
}

}  // namespace quadmc
