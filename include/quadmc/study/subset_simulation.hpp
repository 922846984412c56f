#pragma once
/// @file
/// Subset simulation (Au & Beck 2001, "Estimation of small failure probabilities in high
/// dimensions by subset simulation", Probabilistic Engineering Mechanics 16) for the
/// probability P = P(s(U) >= b) of a rare event, U standard normal in d dimensions and
/// s a severity (issue 39; docs/design.md, "Rare events").
///
/// Levels: N independent points, then, while the (1 - p0) quantile b_j of the level's
/// severities is below b, the points above b_j seed Markov chains (component-wise modified
/// Metropolis with a uniform proposal of half-width `proposal_spread`, conditioned on
/// s > b_j) that give the next level's N points. P = prod_j P(F_j | F_{j-1}). The
/// coefficient of variation follows Au & Beck (2001, eq. 23-29): per level
/// delta_j^2 = (1 - P_j) / (N P_j) (1 + gamma_j), gamma_j from the indicator
/// autocorrelation along the chains (0 on the independent first level), delta^2 = sum of
/// the delta_j^2 (levels taken uncorrelated, as there: a lower bound). The levels'
/// estimates are positively correlated through the chains' seeds, so that delta
/// understates the estimator's spread (by 30-40 % on the benchmarks of
/// tests/study/subset_simulation_test.cpp, measured over 50 seeds); the fully correlated
/// bound delta_max = sum of the delta_j (Au & Beck 2001, eq. 30) overstates it. `cov` is
/// delta (the figure OpenTURNS and the literature report), `cov_max` the bound, and the
/// 95 % interval is lognormal on the bound, P exp(-+1.96 sqrt(ln(1 + delta_max^2))), so
/// that it covers.
///
/// Evaluation is batched: `evaluate(points, n, severities)` receives n points of d
/// coordinates each (row-major) and fills n severities, so a caller can evaluate them in
/// parallel (every chain advances one step per batch). Every random number is
/// counter-based (counter_normal.hpp): the result is a pure function of (d, b, params, the
/// severities), independent of how the batch is evaluated. Templated on the evaluator;
/// the loop allocates only per level.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadmc/math/counter_normal.hpp"

namespace quadmc {

/// Constant parameters of subset simulation.
struct SubsetParams {
  std::uint64_t samples_per_level{1000};  ///< N, points per level (N p0 an integer >= 1)
  double level_probability{0.1};          ///< p0, conditional probability per level
  int max_levels{30};                     ///< stop (unconverged) after this many levels
  double proposal_spread{1.0};            ///< half-width of the uniform proposal [1]
  std::uint64_t seed{1};                  ///< master seed of every draw
  /// Throws std::invalid_argument naming the field and the value.
  void validate() const;
};

/// One level: its threshold b_j (the final one: b itself), the conditional probability
/// estimated on it, the chains' indicator correlation factor gamma_j, and how many
/// severities it evaluated.
struct SubsetLevel {
  double threshold{0.0};
  double conditional_probability{0.0};
  double gamma{0.0};
  std::uint64_t evaluations{0};
  double acceptance{1.0};  ///< share of chain steps that moved (1 on the first level)
};

/// The estimate.
struct SubsetResult {
  double probability{0.0};  ///< P-hat
  double cov{0.0};          ///< coefficient of variation delta of P-hat (levels uncorrelated)
  double cov_max{0.0};      ///< its fully correlated bound, sum of the levels' delta_j
  double ci_lo{0.0}, ci_hi{0.0};  ///< lognormal 95 % interval on cov_max
  std::uint64_t evaluations{0};   ///< severities evaluated in all
  bool converged{false};  ///< false: max_levels reached, or the severities stopped separating
  std::string note;       ///< why not converged ("" when converged)
  std::vector<SubsetLevel> levels;
};

namespace subset_detail {

/// Au & Beck's gamma_j from the indicator sequences of the chains (chain c: its steps in
/// order), P the level's conditional probability estimate.
double chain_gamma(const std::vector<std::vector<std::uint8_t>>& chains, double p);

/// Fills delta, the interval and the product of the levels' probabilities.
void finish(SubsetResult& r);

}  // namespace subset_detail

/// Estimates P(s(U) >= b). `evaluate(const double* points, std::size_t n, double* s)`
/// fills s[0..n) for the n points (row-major, `dim` coordinates each); NaN counts as
/// -infinity (the event did not happen), +infinity as the most severe value. Throws std::invalid_argument
/// on bad parameters.
template <class Evaluate>
SubsetResult subset_simulation(int dim, double b, const SubsetParams& prm, Evaluate&& evaluate) {
  prm.validate();
  if (dim < 1) throw std::invalid_argument("subset simulation: dimension must be >= 1");
  const std::uint64_t N = prm.samples_per_level;
  const std::size_t d = static_cast<std::size_t>(dim);
  auto clean = [](double s) { return std::isnan(s) ? -INFINITY : s; };
  SubsetResult r;
  std::vector<double> u(N * d), y(N);
  // Level 0: independent standard normal points.
  const std::uint64_t s0 = splitmix_mix(prm.seed ^ 0x5eed0000ULL);
  for (std::uint64_t k = 0; k < N * d; ++k) u[k] = counter_normal(s0, k);
  evaluate(u.data(), static_cast<std::size_t>(N), y.data());
  for (double& v : y) v = clean(v);
  r.evaluations = N;
  std::uint64_t level_evals = N;
  double level_gamma = 0.0, level_accept = 1.0;
  std::vector<std::vector<std::uint8_t>> chains;  // indicators of the last level's chains
  std::vector<std::uint64_t> order(N);
  std::vector<double> cand(d), seeds_u, seeds_y, next_u(N * d), next_y(N);
  for (int j = 0;; ++j) {
    // The (1 - p0) quantile of this level's severities: between the Nc-th and the
    // (Nc+1)-th largest.
    const std::uint64_t Nc = static_cast<std::uint64_t>(std::llround(prm.level_probability * N));
    for (std::uint64_t k = 0; k < N; ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::uint64_t a, std::uint64_t c) {
      return y[a] > y[c] || (y[a] == y[c] && a < c);
    });
    // F_j = {s >= b_j}: exactly the Nc largest, or more when a value repeated by a chain
    // that did not move straddles the quantile.
    double bj = 0.5 * (y[order[Nc - 1]] + y[order[Nc]]);
    const double ymin = y[order[N - 1]];
    bool tied = false;  // every point at one value below b: the last level is crude
    if (bj < b && !(bj > ymin)) {
      // More than N (1 - p0) points tie at the lowest value (an atom of the severity: a
      // metric at exactly 0, runs that never reach the event's side): the level is the
      // smallest value above the tie, so that fewer than N p0 points seed it, or the
      // threshold itself when nothing lies above (+infinity: the last level).
      double above = INFINITY;
      for (std::uint64_t k = 0; k < N; ++k)
        if (y[k] > ymin && y[k] < above) above = y[k];
      bj = above;
      tied = above == INFINITY;
    }
    const bool last = !(bj < b) || j + 1 >= prm.max_levels;
    const double th = last ? b : bj;
    std::uint64_t hits = 0;
    for (std::uint64_t k = 0; k < N; ++k) hits += y[k] >= th;
    SubsetLevel lv;
    lv.threshold = th;
    lv.conditional_probability = static_cast<double>(hits) / static_cast<double>(N);
    lv.evaluations = level_evals;
    lv.acceptance = level_accept;
    // gamma of this level's estimate from its chains (none on level 0)
    if (!chains.empty()) {
      std::vector<std::vector<std::uint8_t>> ind = chains;
      std::uint64_t at = 0;
      for (auto& c : ind)
        for (auto& v : c) {
          v = y[at] >= th;
          ++at;
        }
      level_gamma = subset_detail::chain_gamma(ind, lv.conditional_probability);
    }
    lv.gamma = level_gamma;
    r.levels.push_back(lv);
    if (last) {
      r.converged = !(bj < b) && !tied;
      if (tied)
        r.note = "the severities do not separate the samples at level " + std::to_string(j) +
                 ": all " + std::to_string(N) + " at one value below the threshold (" +
                 std::to_string(hits) + " at or above it)";
      else if (!r.converged)
        r.note = "stopped at max_levels = " + std::to_string(prm.max_levels) +
                 " before reaching the threshold";
      break;
    }
    if (hits == N || (j > 0 && !(th > r.levels[j - 1].threshold))) {
      // The severities tie at the quantile: no rarer level can be made.
      r.note = "the severities do not separate the samples at level " + std::to_string(j) +
               " (" + std::to_string(hits) + " of " + std::to_string(N) + " at or above " +
               std::to_string(bj) + ")";
      r.levels.back().conditional_probability = 0.0;
      break;
    }
    // Seeds: the points above b_j, in order of their index (deterministic).
    seeds_u.clear();
    seeds_y.clear();
    for (std::uint64_t k = 0; k < N; ++k)
      if (y[k] >= th) {
        seeds_u.insert(seeds_u.end(), u.begin() + k * d, u.begin() + (k + 1) * d);
        seeds_y.push_back(y[k]);
      }
    const std::uint64_t ns = seeds_y.size();
    // Chain c has N / ns steps (the first N % ns one more), its seed being step 0.
    std::vector<std::uint64_t> len(ns, N / ns), start(ns, 0);
    for (std::uint64_t c = 0; c < N % ns; ++c) ++len[c];
    for (std::uint64_t c = 1; c < ns; ++c) start[c] = start[c - 1] + len[c - 1];
    chains.assign(ns, {});
    for (std::uint64_t c = 0; c < ns; ++c) {
      chains[c].assign(len[c], 0);
      std::copy(seeds_u.begin() + c * d, seeds_u.begin() + (c + 1) * d,
                next_u.begin() + start[c] * d);
      next_y[start[c]] = seeds_y[c];
    }
    // Every chain one step per batch: the candidates of the chains still running.
    const std::uint64_t level_seed = splitmix_mix(prm.seed ^ splitmix_mix(j + 1));
    std::vector<double> batch, batch_y;
    std::vector<std::uint64_t> who;
    std::uint64_t moves = 0, steps = 0;
    level_evals = 0;
    for (std::uint64_t t = 1; t < len[0]; ++t) {
      batch.clear();
      who.clear();
      for (std::uint64_t c = 0; c < ns; ++c) {
        if (t >= len[c]) continue;
        const double* cur = &next_u[(start[c] + t - 1) * d];
        for (std::size_t i = 0; i < d; ++i) {
          const std::uint64_t key = ((c * len[0] + t) * d + i) * 2;
          const double xi =
              cur[i] + prm.proposal_spread * (2.0 * counter_unit(counter_word(level_seed, key)) - 1.0);
          const double ratio = std::exp(0.5 * (cur[i] * cur[i] - xi * xi));
          cand[i] = counter_unit(counter_word(level_seed, key + 1)) < ratio ? xi : cur[i];
        }
        batch.insert(batch.end(), cand.begin(), cand.end());
        who.push_back(c);
      }
      batch_y.assign(who.size(), 0.0);
      evaluate(batch.data(), who.size(), batch_y.data());
      level_evals += who.size();
      for (std::size_t w = 0; w < who.size(); ++w) {
        const std::uint64_t c = who[w], at = start[c] + t;
        const double s = clean(batch_y[w]);
        const bool in = s >= th;
        const double* src = in ? &batch[w * d] : &next_u[(at - 1) * d];
        std::copy(src, src + d, next_u.begin() + at * d);
        next_y[at] = in ? s : next_y[at - 1];
        moves += in;
        ++steps;
      }
    }
    level_accept = steps > 0 ? static_cast<double>(moves) / static_cast<double>(steps) : 1.0;
    r.evaluations += level_evals;
    u.swap(next_u);
    y.swap(next_y);
  }
  subset_detail::finish(r);
  return r;
}

}  // namespace quadmc
