#include "quadmc/model/wind.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "quadmc/math/counter_normal.hpp"

namespace quadmc {

namespace {

constexpr double kFt = 0.3048;  // m per ft

void require(bool ok, const char* field, double value, const char* constraint) {
  if (ok) return;
  std::ostringstream os;
  os << "wind." << field << " = " << value << " violates " << constraint;
  throw std::invalid_argument(os.str());
}

// Cholesky factor of a symmetric positive semi-definite 2 x 2 matrix.
Eigen::Matrix2d chol2(const Eigen::Matrix2d& m) {
  Eigen::Matrix2d l = Eigen::Matrix2d::Zero();
  l(0, 0) = std::sqrt(std::max(0.0, m(0, 0)));
  if (l(0, 0) > 0.0) l(1, 0) = m(1, 0) / l(0, 0);
  l(1, 1) = std::sqrt(std::max(0.0, m(1, 1) - l(1, 0) * l(1, 0)));
  return l;
}

}  // namespace

double DrydenScales::psd(int i, double w) const {
  const double s2 = sigma_m_s[i] * sigma_m_s[i], L = length_m[i], V = airspeed_m_s;
  const double x2 = (L * w / V) * (L * w / V);
  if (i == 0) return s2 * (2.0 * L / (std::numbers::pi * V)) / (1.0 + x2);
  return s2 * (L / (std::numbers::pi * V)) * (1.0 + 3.0 * x2) / ((1.0 + x2) * (1.0 + x2));
}

bool WindParams::turbulence() const {
  return w20_m_s > 0.0 || (sigma_m_s.array() > 0.0).any();
}

DrydenScales WindParams::scales() const {
  DrydenScales s;
  s.airspeed_m_s = mean_m_s.norm();
  if ((sigma_m_s.array() > 0.0).any()) {
    s.sigma_m_s = sigma_m_s;
    s.length_m = length_m;
    return s;
  }
  // MIL-F-8785C low altitude (h < 1000 ft), h in ft.
  const double h = altitude_m / kFt, k = 0.177 + 0.000823 * h;
  const double sw = 0.1 * w20_m_s, suv = sw / std::pow(k, 0.4);
  const double luv = h / std::pow(k, 1.2) * kFt, lw = h * kFt;
  s.sigma_m_s = Eigen::Vector3d(suv, suv, sw);
  s.length_m = Eigen::Vector3d(luv, luv, lw);
  return s;
}

void WindParams::validate() const {
  for (int i = 0; i < 3; ++i) {
    require(std::isfinite(mean_m_s[i]), "mean_m_s", mean_m_s[i], "finite");
    require(std::isfinite(drag_kg_s[i]) && drag_kg_s[i] >= 0.0, "drag_kg_s", drag_kg_s[i],
            "drag_kg_s >= 0");
    require(std::isfinite(sigma_m_s[i]) && sigma_m_s[i] >= 0.0, "sigma_m_s", sigma_m_s[i],
            "sigma_m_s >= 0");
    require(std::isfinite(length_m[i]) && length_m[i] >= 0.0, "length_m", length_m[i],
            "length_m >= 0");
  }
  require(std::isfinite(w20_m_s) && w20_m_s >= 0.0, "w20_m_s", w20_m_s, "w20_m_s >= 0");
  require(std::isfinite(altitude_m) && altitude_m >= 3.0 && altitude_m <= 300.0,
          "altitude_m", altitude_m, "3 <= altitude_m <= 300 (the low-altitude model)");
  if ((sigma_m_s.array() > 0.0).any())
    for (int i = 0; i < 3; ++i)
      require(length_m[i] > 0.0, "length_m", length_m[i],
              "length_m > 0 on every axis when wind.sigma_m_s is given");
  if (turbulence())
    require(mean_m_s.norm() >= 0.1, "mean_m_s", mean_m_s.norm(),
            "|mean_m_s| >= 0.1 with turbulence (the frozen turbulence passes at the mean "
            "wind speed)");
  if (turbulence() || mean_m_s.norm() > 0.0)
    require(
        drag(), "drag_kg_s", drag_kg_s.maxCoeff(),
        "drag_kg_s > 0 on some axis with wind (the wind acts through the rotor drag)");
}

DrydenFilter::DrydenFilter(const DrydenScales& s, double h) : s_(s) {
  const double V = s.airspeed_m_s;
  const double a = std::exp(-V * h / s.length_m[0]);
  a_u_ = a;
  b_u_ = s.sigma_m_s[0] * std::sqrt(1.0 - a * a);
  for (int c = 0; c < 2; ++c) {
    const double T = s.length_m[c + 1] / V, K = s.sigma_m_s[c + 1] * std::sqrt(T);
    const double e = std::exp(-h / T);
    Eigen::Matrix2d phi;
    phi << 1.0 + h / T, h, -h / (T * T), 1.0 - h / T;
    phi_[c] = e * phi;
    // Stationary covariance of x'' + (2/T) x' + x / T^2 = unit white noise.
    const Eigen::Matrix2d P = Eigen::Vector2d(T * T * T / 4.0, T / 4.0).asDiagonal();
    chol_[c] = chol2(P - phi_[c] * P * phi_[c].transpose());
    p_chol_[c] = chol2(P);
    c_[c] = Eigen::RowVector2d(K / (T * T), std::sqrt(3.0) * K / T);
  }
}

std::vector<Eigen::Vector3d> DrydenFilter::series(std::size_t n,
                                                  std::uint64_t seed) const {
  std::vector<Eigen::Vector3d> out(n);
  std::uint64_t draw = 0;
  double spare = 0.0;
  bool have = false;
  auto normal = [&]() {  // Box-Muller, two deviates per pair of words
    if (have) {
      have = false;
      return spare;
    }
    const double u1 = counter_unit(counter_word(seed, draw++)),
                 u2 = counter_unit(counter_word(seed, draw++));
    const double r = std::sqrt(-2.0 * std::log(u1)), ang = 2.0 * std::numbers::pi * u2;
    spare = r * std::sin(ang);
    have = true;
    return r * std::cos(ang);
  };
  double u = s_.sigma_m_s[0] * normal();
  Eigen::Vector2d x[2];
  for (int c = 0; c < 2; ++c) {
    const double n0 = normal(), n1 = normal();
    x[c] = p_chol_[c] * Eigen::Vector2d(n0, n1);
  }
  for (std::size_t k = 0; k < n; ++k) {
    out[k] = Eigen::Vector3d(u, c_[0] * x[0], c_[1] * x[1]);
    u = a_u_ * u + b_u_ * normal();
    for (int c = 0; c < 2; ++c) {
      const double n0 = normal(), n1 = normal();
      x[c] = phi_[c] * x[c] + chol_[c] * Eigen::Vector2d(n0, n1);
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> wind_gusts(const WindParams& wind, double h, std::size_t n,
                                        std::uint64_t seed) {
  if (!wind.turbulence()) return {};
  std::vector<Eigen::Vector3d> g = DrydenFilter(wind.scales(), h).series(n, seed);
  // Wind axes: u along the horizontal direction of the mean wind (north if it is
  // vertical), v to its right, w down.
  const Eigen::Vector2d hz = wind.mean_m_s.head<2>();
  const double psi = hz.norm() > 0.0 ? std::atan2(hz.y(), hz.x()) : 0.0;
  const double c = std::cos(psi), s = std::sin(psi);
  for (auto& v : g)
    v = Eigen::Vector3d(c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z());
  return g;
}

}  // namespace quadmc
