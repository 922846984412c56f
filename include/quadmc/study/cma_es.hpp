#pragma once
/// @file
/// CMA-ES (Hansen, "The CMA Evolution Strategy: A Tutorial", 2016; default parameters of
/// its table 1) maximising f over the unit box [0,1]^d: the worst-case search of
/// `quadmc worst` (issue 39; docs/design.md, "Worst cases").
///
/// The box is handled by the cosine transformation u = (1 - cos(pi y)) / 2 of an
/// unconstrained y (periodic, smooth, onto [0,1]; y = 1/2 is the centre), so the strategy
/// itself runs unconstrained and an optimum on a face or a corner is reached without a
/// repair step. The search starts at the centre with step size `sigma0` in y (y in [0,1]
/// covers the box once). Each generation samples lambda points from N(m, sigma^2 C) and
/// hands them to the evaluator as one batch, so a caller can evaluate them in parallel;
/// every draw is counter-based (counter_normal.hpp), so the search is a pure function of
/// (d, params, the values), independent of how a batch is evaluated.
///
/// It stops at the evaluation budget (the last generation is cut to what is left), as
/// soon as a generation holds a value >= `target` (a found failure), or when the step
/// size has collapsed (sigma max(diag C)^1/2 < 1e-12: converged).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "quadmc/math/counter_normal.hpp"

namespace quadmc {

/// Constant parameters of a CMA-ES search.
struct CmaParams {
  int population{0};             ///< lambda; 0: 4 + floor(3 ln d)
  double sigma0{0.3};            ///< initial step size in y [1] (y in [0,1] spans the box)
  std::uint64_t budget{200};     ///< most evaluations
  double target{INFINITY};       ///< stop after a generation reaching f >= target
  std::uint64_t seed{1};         ///< master seed of every draw
  /// Throws std::invalid_argument naming the field and the value.
  void validate() const {
    if (population != 0 && population < 2)
      throw std::invalid_argument("CMA-ES population " + std::to_string(population) +
                                  " must be >= 2 (or 0 for the default)");
    if (!(sigma0 > 0.0) || !std::isfinite(sigma0))
      throw std::invalid_argument("CMA-ES sigma0 must be a finite number > 0");
    if (budget < 1) throw std::invalid_argument("CMA-ES budget must be >= 1");
  }
};

/// The search's outcome and history.
struct CmaResult {
  std::vector<double> best_point;  ///< u in [0,1]^d of the best value
  double best_value{-INFINITY};
  std::uint64_t best_evaluation{0};  ///< 1-based index of the evaluation that found it
  std::uint64_t evaluations{0};
  int generations{0};
  bool reached_target{false};
  std::string stop;  ///< "target", "budget" or "converged"
  std::vector<double> values;       ///< every evaluation's value, in order
  std::vector<double> best_so_far;  ///< running maximum of values
  std::vector<double> points;       ///< every evaluation's u, row-major (evaluations x d)
};

namespace cma_detail {
inline double to_box(double y) { return 0.5 * (1.0 - std::cos(std::numbers::pi * y)); }
}  // namespace cma_detail

/// Maximises f over [0,1]^d. `evaluate(const double* u, std::size_t n, double* f)` fills
/// f[0..n) for the n points (row-major, d coordinates each); NaN counts as -infinity.
/// Throws std::invalid_argument on bad parameters or d < 1.
template <class Evaluate>
CmaResult cma_maximize(int d, const CmaParams& prm, Evaluate&& evaluate) {
  prm.validate();
  if (d < 1) throw std::invalid_argument("CMA-ES: dimension must be >= 1");
  using Vec = Eigen::VectorXd;
  using Mat = Eigen::MatrixXd;
  const int n = d;
  const double nd = static_cast<double>(n);
  const int lambda = prm.population > 0 ? prm.population
                                        : 4 + static_cast<int>(std::floor(3.0 * std::log(nd)));
  const int mu = lambda / 2;
  Vec w(mu);
  for (int i = 0; i < mu; ++i) w[i] = std::log((lambda + 1.0) / 2.0) - std::log(i + 1.0);
  w /= w.sum();
  const double mueff = 1.0 / w.squaredNorm();
  const double cs = (mueff + 2.0) / (nd + mueff + 5.0);
  const double ds = 1.0 + 2.0 * std::max(0.0, std::sqrt((mueff - 1.0) / (nd + 1.0)) - 1.0) + cs;
  const double cc = (4.0 + mueff / nd) / (nd + 4.0 + 2.0 * mueff / nd);
  const double c1 = 2.0 / ((nd + 1.3) * (nd + 1.3) + mueff);
  const double cmu =
      std::min(1.0 - c1, 2.0 * (mueff - 2.0 + 1.0 / mueff) / ((nd + 2.0) * (nd + 2.0) + mueff));
  const double chi = std::sqrt(nd) * (1.0 - 1.0 / (4.0 * nd) + 1.0 / (21.0 * nd * nd));

  Vec m = Vec::Constant(n, 0.5), ps = Vec::Zero(n), pc = Vec::Zero(n);
  Mat C = Mat::Identity(n, n), B = Mat::Identity(n, n);
  Vec D = Vec::Ones(n);
  double sigma = prm.sigma0;
  CmaResult r;
  r.best_point.assign(static_cast<std::size_t>(n), 0.5);
  const std::uint64_t gen_seed = splitmix_mix(prm.seed ^ 0xc3a5e5ULL);
  std::vector<double> u, f;
  std::vector<Vec> y(static_cast<std::size_t>(lambda), Vec(n));
  std::vector<int> order(static_cast<std::size_t>(lambda));
  for (int g = 0;; ++g) {
    const std::uint64_t left = prm.budget - r.evaluations;
    const int count = static_cast<int>(std::min<std::uint64_t>(lambda, left));
    u.assign(static_cast<std::size_t>(count) * n, 0.0);
    f.assign(static_cast<std::size_t>(count), 0.0);
    for (int k = 0; k < count; ++k) {
      Vec z(n);
      for (int i = 0; i < n; ++i)
        z[i] = counter_normal(gen_seed, (static_cast<std::uint64_t>(g) * lambda + k) * n + i);
      y[k] = m + sigma * (B * D.cwiseProduct(z));
      for (int i = 0; i < n; ++i) u[static_cast<std::size_t>(k) * n + i] = cma_detail::to_box(y[k][i]);
    }
    evaluate(u.data(), static_cast<std::size_t>(count), f.data());
    ++r.generations;
    for (int k = 0; k < count; ++k) {
      const double v = std::isnan(f[k]) ? -INFINITY : f[k];
      f[k] = v;
      ++r.evaluations;
      r.values.push_back(v);
      r.points.insert(r.points.end(), u.begin() + static_cast<std::ptrdiff_t>(k) * n,
                      u.begin() + static_cast<std::ptrdiff_t>(k + 1) * n);
      if (v > r.best_value || r.best_evaluation == 0) {
        r.best_value = v;
        r.best_evaluation = r.evaluations;
        r.best_point.assign(u.begin() + static_cast<std::ptrdiff_t>(k) * n,
                            u.begin() + static_cast<std::ptrdiff_t>(k + 1) * n);
      }
      r.best_so_far.push_back(r.best_value);
    }
    if (r.best_value >= prm.target) {
      r.reached_target = true;
      r.stop = "target";
      break;
    }
    if (r.evaluations >= prm.budget || count < lambda) {
      r.stop = "budget";
      break;
    }
    // Rank (best first; ties by index, so the order is a pure function of the values).
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return f[a] > f[b]; });
    const Vec old = m;
    m.setZero();
    for (int i = 0; i < mu; ++i) m += w[i] * y[order[i]];
    const Vec step = (m - old) / sigma;
    const Vec cinv_step = B * (B.transpose() * step).cwiseQuotient(D);  // C^-1/2 step
    ps = (1.0 - cs) * ps + std::sqrt(cs * (2.0 - cs) * mueff) * cinv_step;
    const double ps_norm = ps.norm();
    const bool hs = ps_norm / std::sqrt(1.0 - std::pow(1.0 - cs, 2.0 * (g + 1))) <
                    (1.4 + 2.0 / (nd + 1.0)) * chi;
    pc = (1.0 - cc) * pc + (hs ? std::sqrt(cc * (2.0 - cc) * mueff) : 0.0) * step;
    Mat rank_mu = Mat::Zero(n, n);
    for (int i = 0; i < mu; ++i) {
      const Vec dy = (y[order[i]] - old) / sigma;
      rank_mu += w[i] * dy * dy.transpose();
    }
    C = (1.0 - c1 - cmu) * C + c1 * (pc * pc.transpose() + (hs ? 0.0 : cc * (2.0 - cc)) * C) +
        cmu * rank_mu;
    sigma *= std::exp((cs / ds) * (ps_norm / chi - 1.0));
    C = 0.5 * (C + C.transpose());
    Eigen::SelfAdjointEigenSolver<Mat> es(C);
    B = es.eigenvectors();
    D = es.eigenvalues().cwiseMax(1e-300).cwiseSqrt();
    if (sigma * std::sqrt(C.diagonal().maxCoeff()) < 1e-12) {
      r.stop = "converged";
      break;
    }
  }
  return r;
}

}  // namespace quadmc
