#include "quadmc/study/subset_simulation.hpp"

#include <cmath>

namespace quadmc {

void SubsetParams::validate() const {
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("subset simulation: " + what);
  };
  if (!(level_probability > 0.0 && level_probability <= 0.5))
    bad("level_probability = " + std::to_string(level_probability) + " must be in (0, 0.5]");
  const double nc = level_probability * static_cast<double>(samples_per_level);
  if (samples_per_level < 2 || nc < 1.0 || std::fabs(nc - std::round(nc)) > 1e-9)
    bad("samples_per_level = " + std::to_string(samples_per_level) +
        " times level_probability must be a whole number >= 1");
  if (max_levels < 1) bad("max_levels = " + std::to_string(max_levels) + " must be >= 1");
  if (!(proposal_spread > 0.0 && std::isfinite(proposal_spread)))
    bad("proposal_spread = " + std::to_string(proposal_spread) + " must be > 0");
}

namespace subset_detail {

double chain_gamma(const std::vector<std::vector<std::uint8_t>>& chains, double p) {
  // Au & Beck (2001), eq. 25-29: R(k) = E[I_t I_{t+k}] - p^2 estimated over the pairs of
  // every chain, rho(k) = R(k) / R(0), gamma = 2 sum_k (1 - k Nc / N) rho(k).
  std::uint64_t n = 0, longest = 0;
  for (const auto& c : chains) {
    n += c.size();
    longest = std::max<std::uint64_t>(longest, c.size());
  }
  const double r0 = p * (1.0 - p);
  if (n == 0 || !(r0 > 0.0)) return 0.0;
  const double nc = static_cast<double>(chains.size());
  double gamma = 0.0;
  for (std::uint64_t k = 1; k < longest; ++k) {
    double sum = 0.0;
    std::uint64_t pairs = 0;
    for (const auto& c : chains)
      for (std::uint64_t t = 0; t + k < c.size(); ++t) {
        sum += c[t] * c[t + k];
        ++pairs;
      }
    if (pairs == 0) break;
    const double rk = sum / static_cast<double>(pairs) - p * p;
    gamma += 2.0 * (1.0 - static_cast<double>(k) * nc / static_cast<double>(n)) * rk / r0;
  }
  return std::max(gamma, 0.0);
}

void finish(SubsetResult& r) {
  double p = 1.0, d2 = 0.0, dsum = 0.0, before_last = 1.0;
  for (std::size_t j = 0; j < r.levels.size(); ++j) {
    const SubsetLevel& lv = r.levels[j];
    const double pj = lv.conditional_probability;
    if (j + 1 < r.levels.size()) before_last *= pj;
    p *= pj;
    if (pj > 0.0) {
      const double dj2 = (1.0 - pj) / (static_cast<double>(r.levels[0].evaluations) * pj) *
                         (1.0 + lv.gamma);
      d2 += dj2;
      dsum += std::sqrt(dj2);
    }
  }
  r.probability = p;
  const double z = 1.959963984540054;
  if (p > 0.0) {
    r.cov = std::sqrt(d2);
    r.cov_max = dsum;
    const double s = std::sqrt(std::log1p(dsum * dsum));
    r.ci_lo = p * std::exp(-z * s);
    r.ci_hi = p * std::exp(z * s);
  } else {
    // No hit on the last level: the one-sided 95 % binomial bound of 0 in N on it.
    const double n = static_cast<double>(r.levels[0].evaluations);
    r.cov = r.cov_max = INFINITY;
    r.ci_lo = 0.0;
    r.ci_hi = before_last * (1.0 - std::pow(0.05, 1.0 / n));
  }
}

}  // namespace subset_detail
}  // namespace quadmc
