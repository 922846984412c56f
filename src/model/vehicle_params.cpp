#include "quadmc/model/vehicle_params.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace quadmc {

namespace {

void require(bool ok, const char* field, double value, const char* constraint) {
  if (ok) return;
  std::ostringstream os;
  os << "vehicle." << field << " = " << value << " violates " << constraint;
  throw std::invalid_argument(os.str());
}

}  // namespace

Eigen::Matrix3d VehicleParams::inertia() const {
  const double ixy = products_kgm2.x(), ixz = products_kgm2.y(), iyz = products_kgm2.z();
  Eigen::Matrix3d J;
  J << inertia_kgm2.x(), -ixy, -ixz,  //
      -ixy, inertia_kgm2.y(), -iyz,   //
      -ixz, -iyz, inertia_kgm2.z();
  return inertia_scale * J;
}

void VehicleParams::validate() const {
  require(std::isfinite(mass_kg) && mass_kg > 0.0, "mass", mass_kg, "mass > 0");
  const char* names[3] = {"inertia_xx", "inertia_yy", "inertia_zz"};
  for (int i = 0; i < 3; ++i) {
    require(std::isfinite(inertia_kgm2[i]) && inertia_kgm2[i] > 0.0, names[i],
            inertia_kgm2[i], "inertia > 0");
  }
  const char* pnames[3] = {"inertia_xy", "inertia_xz", "inertia_yz"};
  for (int i = 0; i < 3; ++i) {
    require(std::isfinite(products_kgm2[i]), pnames[i], products_kgm2[i], "finite");
  }
  if (products_kgm2.squaredNorm() > 0.0) {
    const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia())
                            .eigenvalues()
                            .minCoeff();
    require(lmin > 0.0, "inertia_xy", products_kgm2.x(),
            "a positive definite inertia matrix (products of inertia too large)");
  }
  require(std::isfinite(inertia_scale) && inertia_scale > 0.0, "inertia_scale",
          inertia_scale, "inertia_scale > 0");
  require(std::isfinite(arm_m) && arm_m > 0.0, "arm", arm_m, "arm > 0");
  require(std::isfinite(yaw_moment_ratio_m) && yaw_moment_ratio_m > 0.0,
          "yaw_moment_ratio", yaw_moment_ratio_m, "yaw_moment_ratio > 0");
  require(std::isfinite(thrust_to_weight) && thrust_to_weight > 0.0, "thrust_to_weight",
          thrust_to_weight, "thrust_to_weight > 0");
}

const std::vector<std::string>& vehicle_preset_names() {
  static const std::vector<std::string> names{"os4", "hummingbird", "crazyflie", "unit",
                                              "lee2010"};
  return names;
}

VehicleParams vehicle_preset(std::string_view name) {
  VehicleParams v;  // defaults are os4
  if (name == "os4") {
    // ETH/EPFL OS4 (dissertation ref. [10]); c_Q/c_T = d/b = 7.5e-7 / 3.13e-5.
    v.mass_kg = 0.65;
    v.inertia_kgm2 = {7.5e-3, 7.5e-3, 1.3e-2};
    v.arm_m = 0.23;
    v.yaw_moment_ratio_m = 7.5e-7 / 3.13e-5;
  } else if (name == "hummingbird") {
    v.mass_kg = 0.50;
    v.inertia_kgm2 = {3.65e-3, 3.68e-3, 7.03e-3};
    v.arm_m = 0.17;
    v.yaw_moment_ratio_m = 0.0244;
  } else if (name == "crazyflie") {
    v.mass_kg = 0.027;
    v.inertia_kgm2 = {1.4e-5, 1.4e-5, 2.17e-5};
    v.arm_m = 0.0397;
    v.yaw_moment_ratio_m = 0.0251;
  } else if (name == "lee2010") {
    // Lee, Leok, McClamroch, CDC 2010, section V: d = 0.315 m, c_tau_f = 8.004e-4 m.
    v.mass_kg = 4.34;
    v.inertia_kgm2 = {0.0820, 0.0845, 0.1377};
    v.arm_m = 0.315;
    v.yaw_moment_ratio_m = 8.004e-4;
  } else if (name == "unit") {
    v.mass_kg = 1.0;
    v.inertia_kgm2 = {1.0, 1.0, 1.0};
    v.arm_m = 1.0;
    v.yaw_moment_ratio_m = 0.1;
  } else {
    throw std::invalid_argument("unknown vehicle preset '" + std::string(name) +
                                "' (known: os4, hummingbird, crazyflie, unit)");
  }
  return v;
}

}  // namespace quadmc
