// Dryden turbulence (wind.hpp): the exactly discretised shaping filters reproduce the
// variance (within 5 %) and the MIL-F-8785C spectrum (Welch estimate within 15 % of the
// analytic PSD, band by band over a decade around V / L), and the exact autocorrelation
// at a step as long as the correlation time (where an Euler discretisation is far off);
// the low-altitude scales follow the handbook formulas; bad values name the key.

#include "quadmc/model/wind.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <unsupported/Eigen/FFT>
#include <vector>

namespace quadmc {
namespace {

DrydenScales test_scales() {
  DrydenScales s;
  s.sigma_m_s = {1.0, 0.8, 0.5};
  s.length_m = {20.0, 20.0, 5.0};
  s.airspeed_m_s = 10.0;
  return s;
}

double mean_square(const std::vector<Eigen::Vector3d>& g, int c) {
  double m = 0.0, q = 0.0;
  for (const auto& v : g) m += v[c];
  m /= static_cast<double>(g.size());
  for (const auto& v : g) q += (v[c] - m) * (v[c] - m);
  return q / static_cast<double>(g.size() - 1);
}

TEST(Dryden, VarianceAndWelchSpectrumMatchTheHandbookForm) {
  const DrydenScales s = test_scales();
  const double h = 0.05;
  const std::size_t n = std::size_t{1} << 19, seg = 4096;
  const auto g = DrydenFilter(s, h).series(n, 2026);
  // Hann window, 50 % overlap; one-sided PSD per rad/s.
  std::vector<double> w(seg);
  double w2 = 0.0;
  for (std::size_t i = 0; i < seg; ++i) {
    w[i] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * i / seg);
    w2 += w[i] * w[i];
  }
  Eigen::FFT<double> fft;
  for (int c = 0; c < 3; ++c) {
    const double var = mean_square(g, c), s2 = s.sigma_m_s[c] * s.sigma_m_s[c];
    EXPECT_NEAR(var / s2, 1.0, 0.05) << "component " << c;
    std::vector<double> psd(seg / 2 + 1, 0.0), x(seg);
    int segments = 0;
    std::vector<std::complex<double>> X;
    for (std::size_t start = 0; start + seg <= n; start += seg / 2, ++segments) {
      for (std::size_t i = 0; i < seg; ++i) x[i] = g[start + i][c] * w[i];
      fft.fwd(X, x);
      for (std::size_t k = 0; k <= seg / 2; ++k) psd[k] += std::norm(X[k]);
    }
    const double dw = 2.0 * std::numbers::pi / (seg * h);
    for (auto& p : psd) p *= 2.0 * h / (2.0 * std::numbers::pi * w2 * segments);
    // Five log-spaced bands over the decade around w0 = V / L.
    const double w0 = s.airspeed_m_s / s.length_m[c];
    for (int b = 0; b < 5; ++b) {
      const double lo = w0 * std::pow(10.0, -0.5 + 0.2 * b),
                   hi = lo * std::pow(10.0, 0.2);
      double est = 0.0, ana = 0.0;
      int bins = 0;
      for (std::size_t k = 1; k <= seg / 2; ++k) {
        const double wk = k * dw;
        if (wk < lo || wk >= hi) continue;
        est += psd[k];
        ana += s.psd(c, wk);
        ++bins;
      }
      ASSERT_GT(bins, 2) << "component " << c << " band " << b;
      EXPECT_NEAR(est / ana, 1.0, 0.15)
          << "component " << c << " band [" << lo << ", " << hi << ") rad/s";
    }
  }
}

TEST(Dryden, AnalyticPsdIntegratesToTheVariance) {
  const DrydenScales s = test_scales();
  for (int c = 0; c < 3; ++c) {
    // Substitute w = (V / L) tan(t): the integral over [0, inf) on t in [0, pi/2).
    double sum = 0.0;
    const int m = 200000;
    const double k = s.airspeed_m_s / s.length_m[c];
    for (int i = 0; i < m; ++i) {
      const double t = (i + 0.5) * (0.5 * std::numbers::pi / m), c2 = std::cos(t);
      sum += s.psd(c, k * std::tan(t)) * k / (c2 * c2) * (0.5 * std::numbers::pi / m);
    }
    EXPECT_NEAR(sum, s.sigma_m_s[c] * s.sigma_m_s[c], 1e-6) << c;
  }
}

TEST(Dryden, ExactDiscretisationAtAStepAsLongAsTheCorrelationTime) {
  // h = L / V: an Euler step would give lag-1 correlation 0 (u) and a wrong variance.
  DrydenScales s = test_scales();
  s.length_m = {10.0, 10.0, 10.0};
  const double h = 1.0, T = 1.0;  // V = 10 m/s
  const auto g = DrydenFilter(s, h).series(400000, 7);
  for (int c = 0; c < 3; ++c) {
    const double s2 = s.sigma_m_s[c] * s.sigma_m_s[c];
    EXPECT_NEAR(mean_square(g, c) / s2, 1.0, 0.02) << c;
    double r1 = 0.0;
    for (std::size_t k = 0; k + 1 < g.size(); ++k) r1 += g[k][c] * g[k + 1][c];
    r1 /= static_cast<double>(g.size() - 1) * s2;
    // u: exp(-h / T); v, w: (1 - h / (2T)) exp(-h / T).
    const double expect =
        c == 0 ? std::exp(-h / T) : (1.0 - h / (2.0 * T)) * std::exp(-h / T);
    EXPECT_NEAR(r1, expect, 0.01) << c;
  }
}

TEST(Dryden, SameSeedSameSeriesOtherSeedOther) {
  const DrydenFilter f(test_scales(), 0.01);
  const auto a = f.series(1000, 5), b = f.series(1000, 5), c = f.series(1000, 6);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(WindParams, LowAltitudeScalesFollowMilF8785C) {
  WindParams w;
  w.mean_m_s = {5.0, 0.0, 0.0};
  w.w20_m_s = 7.7;       // 15 knots: "light"
  w.altitude_m = 30.48;  // 100 ft
  w.drag_kg_s = {0.3, 0.3, 0.1};
  w.validate();
  const DrydenScales s = w.scales();
  const double k = 0.177 + 0.000823 * 100.0;
  EXPECT_NEAR(s.sigma_m_s.z(), 0.77, 1e-12);
  EXPECT_NEAR(s.sigma_m_s.x(), 0.77 / std::pow(k, 0.4), 1e-12);
  EXPECT_NEAR(s.length_m.z(), 30.48, 1e-12);
  EXPECT_NEAR(s.length_m.x(), 100.0 / std::pow(k, 1.2) * 0.3048, 1e-9);
  EXPECT_DOUBLE_EQ(s.airspeed_m_s, 5.0);
  // Gusts in NED: u along the mean wind (here north), so the east component is v.
  const auto g = wind_gusts(w, 0.01, 10, 1);
  const auto raw = DrydenFilter(s, 0.01).series(10, 1);
  EXPECT_DOUBLE_EQ(g[3].x(), raw[3].x());
  EXPECT_DOUBLE_EQ(g[3].y(), raw[3].y());
}

TEST(WindParams, BadValuesNameTheKey) {
  const auto message = [](const WindParams& w) {
    try {
      w.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  WindParams w;
  w.drag_kg_s = {-0.1, 0, 0};
  EXPECT_NE(message(w).find("wind.drag_kg_s"), std::string::npos);
  w = WindParams();
  w.w20_m_s = 5.0;
  w.drag_kg_s = {0.3, 0.3, 0.3};
  EXPECT_NE(message(w).find("wind.mean_m_s"), std::string::npos);  // no mean wind
  w.mean_m_s = {3, 0, 0};
  EXPECT_EQ(message(w), "");
  w.drag_kg_s.setZero();
  EXPECT_NE(message(w).find("acts through the rotor drag"), std::string::npos);
  w = WindParams();
  w.altitude_m = 1000;
  EXPECT_NE(message(w).find("wind.altitude_m"), std::string::npos);
  w = WindParams();
  w.sigma_m_s = {1, 1, 1};
  w.mean_m_s = {3, 0, 0};
  w.drag_kg_s = {0.3, 0.3, 0.3};
  EXPECT_NE(message(w).find("wind.length_m"), std::string::npos);
}

}  // namespace
}  // namespace quadmc
