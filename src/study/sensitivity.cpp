#include "quadmc/study/sensitivity.hpp"

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

#include "quadmc/study/study_summary.hpp"

namespace quadmc {

void SaltelliDesign::ab_point(int i, std::uint64_t j, double* out) const {
  const std::size_t K = static_cast<std::size_t>(k);
  std::copy(a.begin() + static_cast<std::ptrdiff_t>(j * K),
            a.begin() + static_cast<std::ptrdiff_t>((j + 1) * K), out);
  out[i] = b[j * K + static_cast<std::size_t>(i)];
}

SaltelliDesign saltelli_design(SamplerKind sampler_kind, std::uint64_t seed,
                               std::uint64_t n, int k) {
  if (k < 1 || n < 2)
    throw std::invalid_argument("saltelli_design: needs k >= 1 and n >= 2 (k = " +
                                std::to_string(k) + ", n = " + std::to_string(n) + ")");
  SaltelliDesign d;
  d.n = n;
  d.k = k;
  const std::size_t K = static_cast<std::size_t>(k);
  d.a.resize(n * K);
  d.b.resize(n * K);
  const Sampler s(sampler_kind, seed, n, 2 * k);
  std::vector<double> u(2 * K);
  for (std::uint64_t j = 0; j < n; ++j) {
    s.point(j, u.data());
    std::copy(u.begin(), u.begin() + k, d.a.begin() + static_cast<std::ptrdiff_t>(j * K));
    std::copy(u.begin() + k, u.end(), d.b.begin() + static_cast<std::ptrdiff_t>(j * K));
  }
  return d;
}

namespace {

// S1 and ST of every parameter from the rows `rows` (indices into the value vectors).
void estimate(const std::vector<double>& fa, const std::vector<double>& fb,
              const std::vector<std::vector<double>>& fab,
              const std::vector<std::size_t>& rows, double* s1, double* st) {
  const std::size_t k = fab.size();
  const double n = static_cast<double>(rows.size());
  double mean = 0.0;
  for (std::size_t r : rows) mean += fa[r] + fb[r];
  mean /= 2.0 * n;
  double var = 0.0;
  for (std::size_t r : rows)
    var += (fa[r] - mean) * (fa[r] - mean) + (fb[r] - mean) * (fb[r] - mean);
  // Divisor 2N, not 2N - 1: every point of a randomised Sobol design is uniform and the
  // design's mean is all but exact, so Bessel's correction (right for i.i.d. rows) made
  // V too large by 1/(2N - 1) -- a bias of (1 - S1)/(2N) in S1 and -ST/(2N) in ST, as
  // large as the replicate intervals' half-width at N = 64, R = 10 (the linear model
  // was covered 88 % of the time; SensitivityReplicates.CoverAndMatchTheSpread...).
  var /= 2.0 * n;
  // A constant output has no variance to apportion: the rounding of the mean must not
  // make it "fully explained" (S1 = 1) by every parameter.
  bool constant = true;
  for (std::size_t r : rows)
    constant = constant && fa[r] == fa[rows.front()] && fb[r] == fa[rows.front()];
  if (constant) var = 0.0;
  for (std::size_t i = 0; i < k; ++i) {
    double first = 0.0, total = 0.0;
    for (std::size_t r : rows) {
      const double db = fb[r] - fab[i][r], da = fa[r] - fab[i][r];
      first += db * db;
      total += da * da;
    }
    s1[i] = var > 0.0 ? (var - first / (2.0 * n)) / var : NAN;
    st[i] = var > 0.0 ? total / (2.0 * n) / var : NAN;
  }
}

}  // namespace

std::vector<SobolIndex> jansen_indices(const std::vector<double>& fa,
                                       const std::vector<double>& fb,
                                       const std::vector<std::vector<double>>& fab,
                                       int n_boot, std::uint64_t seed) {
  const std::size_t n = fa.size(), k = fab.size();
  bool same = fb.size() == n;
  for (const auto& f : fab) same = same && f.size() == n;
  if (!same)
    throw std::invalid_argument("jansen_indices: f_A, f_B and f_ABi lengths differ");
  std::vector<std::size_t> rows;
  for (std::size_t r = 0; r < n; ++r) {
    bool finite = !std::isnan(fa[r]) && !std::isnan(fb[r]);
    for (const auto& f : fab) finite = finite && !std::isnan(f[r]);
    if (finite) rows.push_back(r);
  }
  std::vector<SobolIndex> out(k);
  if (rows.size() < 2 || k == 0) return out;
  std::vector<double> s1(k), st(k);
  estimate(fa, fb, fab, rows, s1.data(), st.data());
  for (std::size_t i = 0; i < k; ++i) {
    out[i].s1 = s1[i];
    out[i].st = st[i];
  }
  if (n_boot < 1) return out;
  // Percentile bootstrap over the base points; the resampled row b, slot j is drawn by
  // the counter-based generator (sample_seed), so the intervals are a pure function of
  // (values, n_boot, seed).
  const std::size_t m = rows.size();
  std::vector<std::vector<double>> b1(k), bt(k);
  std::vector<std::size_t> pick(m);
  for (int b = 0; b < n_boot; ++b) {
    for (std::size_t j = 0; j < m; ++j)
      pick[j] = rows[sample_seed(seed, static_cast<std::uint64_t>(b) * m + j) % m];
    estimate(fa, fb, fab, pick, s1.data(), st.data());
    for (std::size_t i = 0; i < k; ++i) {
      if (!std::isnan(s1[i])) b1[i].push_back(s1[i]);
      if (!std::isnan(st[i])) bt[i].push_back(st[i]);
    }
  }
  for (std::size_t i = 0; i < k; ++i) {
    std::sort(b1[i].begin(), b1[i].end());
    std::sort(bt[i].begin(), bt[i].end());
    if (!b1[i].empty())
      out[i].s1_ci = {quantile_sorted(b1[i], 0.025), quantile_sorted(b1[i], 0.975)};
    if (!bt[i].empty())
      out[i].st_ci = {quantile_sorted(bt[i], 0.025), quantile_sorted(bt[i], 0.975)};
  }
  return out;
}

Interval replicate_interval(double centre, const std::vector<double>& estimates) {
  const std::size_t r = estimates.size();
  bool finite = std::isfinite(centre) && r >= 2;
  for (double e : estimates) finite = finite && std::isfinite(e);
  if (!finite) return {};
  double mean = 0.0;
  for (double e : estimates) mean += e;
  mean /= static_cast<double>(r);
  double ss = 0.0;
  for (double e : estimates) ss += (e - mean) * (e - mean);
  // Identical estimates (a parameter that cannot act: ST = 0 in every replicate) must
  // give the point exactly, not the rounding residue of the mean.
  bool same = true;
  for (double e : estimates) same = same && e == estimates.front();
  if (same) return {centre, centre};
  const double sd = std::sqrt(ss / static_cast<double>(r - 1));
  const boost::math::students_t_distribution<double> t(static_cast<double>(r - 1));
  const double half = boost::math::quantile(t, 0.975) * sd / std::sqrt(double(r));
  return {centre - half, centre + half};
}

std::vector<SobolIndex> replicate_indices(
    const std::vector<double>& fa, const std::vector<double>& fb,
    const std::vector<std::vector<double>>& fab, std::size_t replicates,
    std::vector<std::vector<SobolIndex>>* per_replicate) {
  const std::size_t len = fa.size(), k = fab.size();
  if (replicates < 1 || len % replicates != 0)
    throw std::invalid_argument("replicate_indices: " + std::to_string(replicates) +
                                " replicates do not divide " + std::to_string(len) +
                                " rows");
  std::vector<SobolIndex> out = jansen_indices(fa, fb, fab, 0);  // checks the lengths
  const std::size_t n = len / replicates;
  std::vector<std::vector<SobolIndex>> reps;
  auto part = [n](const std::vector<double>& v, std::size_t r) {
    const auto at = v.begin() + static_cast<std::ptrdiff_t>(r * n);
    return std::vector<double>(at, at + static_cast<std::ptrdiff_t>(n));
  };
  for (std::size_t r = 0; r < replicates; ++r) {
    std::vector<std::vector<double>> ab(k);
    for (std::size_t i = 0; i < k; ++i) ab[i] = part(fab[i], r);
    reps.push_back(jansen_indices(part(fa, r), part(fb, r), ab, 0));
  }
  for (std::size_t i = 0; i < k; ++i) {
    std::vector<double> s1, st;
    for (const auto& x : reps) {
      s1.push_back(x[i].s1);
      st.push_back(x[i].st);
    }
    out[i].s1_ci = replicate_interval(out[i].s1, s1);
    out[i].st_ci = replicate_interval(out[i].st, st);
  }
  if (per_replicate) *per_replicate = std::move(reps);
  return out;
}

std::string sensitivity_interval_method(std::uint64_t replicates) {
  return replicates >= 2 ? "replicates" : "bootstrap";
}

std::vector<SensitivityTable> study_sensitivity(const StudyPlan& plan,
                                                const StudyResults& results) {
  if (plan.sampler_kind != SamplerKind::kSaltelli || plan.n_points() != 1)
    throw std::invalid_argument(
        "study_sensitivity: needs a saltelli study without a sweep");
  const std::uint64_t n = plan.saltelli_base(), reps = plan.replicates;
  const std::size_t k = plan.groups().size();
  constexpr auto kOk = static_cast<std::uint8_t>(Status::kOk);
  std::vector<MetricColumn> cols = summary_columns(plan.config.scenario.plant);
  std::vector<SensitivityTable> out;
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {
    const VariantResults& vr = results.variants[v];
    if (vr.status.size() != plan.n_samples)
      throw std::invalid_argument("study_sensitivity: rows of " + plan.variants[v].name);
    for (auto s : vr.status)
      if (s == static_cast<std::uint8_t>(Status::kNotRun))
        throw std::invalid_argument("study_sensitivity: the study is not complete");
    // Value of sample i for column c (-1: the failure indicator).
    auto value = [&](std::uint64_t i, int c) -> double {
      const std::uint8_t s = vr.status[i];
      if (excluded_status(s)) return NAN;
      if (c < 0) return s == kOk ? 0.0 : 1.0;
      if (s != kOk) return NAN;
      const double x =
          vr.metrics[i * kMetricSlots + static_cast<std::size_t>(cols[c].slot)];
      return std::isfinite(x) ? x : NAN;
    };
    for (int c = -1; c < static_cast<int>(cols.size()); ++c) {
      // Row q = r N + j of the value vectors: replicate r, base row j.
      const std::uint64_t rows = reps * n;
      std::vector<double> fa(rows), fb(rows);
      std::vector<std::vector<double>> fab(k, std::vector<double>(rows));
      for (std::uint64_t q = 0; q < rows; ++q) {
        const std::uint64_t i0 = (q / n) * n * (k + 2) + q % n;  // sample of A_j
        fa[q] = value(i0, c);
        fb[q] = value(i0 + n, c);
        for (std::size_t g = 0; g < k; ++g) fab[g][q] = value(i0 + (2 + g) * n, c);
      }
      SensitivityTable t;
      t.variant = plan.variants[v].name;
      t.metric = c < 0 ? "failure" : cols[c].name;
      for (std::uint64_t q = 0; q < rows; ++q) {
        bool all = !std::isnan(fa[q]) && !std::isnan(fb[q]);
        for (std::size_t g = 0; g < k; ++g) all = all && !std::isnan(fab[g][q]);
        t.n_rows += all ? 1 : 0;
      }
      if (reps >= 2) {
        t.index = replicate_indices(fa, fb, fab, reps);
      } else {
        t.bootstrap_seed = sample_seed(
            plan.seed, 3000017u + 1000u * v + static_cast<std::uint64_t>(c + 1));
        t.index = jansen_indices(fa, fb, fab, kSensitivityBootstrap, t.bootstrap_seed);
      }
      out.push_back(std::move(t));
    }
  }
  return out;
}

}  // namespace quadmc
