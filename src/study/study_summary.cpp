#include "quadmc/study/study_summary.hpp"

#include <omp.h>

#include <cmath>
#include <exception>
#include <limits>
#include <optional>

#include "quadmc/sim/simulate.hpp"
#include "quadmc/study/parameters.hpp"
#include "quadmc/study/sampler.hpp"

namespace quadmc {

std::vector<MetricColumn> metric_columns(PlantKind p) {
  std::vector<MetricColumn> cols;
  const char* axes[3] = {"_x", "_y", "_z"};
  for (int m = 0; m < kMetricCount; ++m) {
    const Metric id = static_cast<Metric>(m);
    if (!metric_applies(p, id)) continue;
    const MetricInfo& info = metric_info(id);
    const int off = metric_offset(id);
    if (info.width == 1) {
      cols.push_back({info.name, id, off});
    } else {
      // Per-axis gains: only the plant's defined elements (one on smc2).
      const int w = gain_width(p);
      for (int i = 0; i < w; ++i)
        cols.push_back({std::string(info.name) + axes[i], id, off + i});
    }
  }
  return cols;
}

std::vector<MetricColumn> summary_columns(PlantKind p) {
  std::vector<MetricColumn> cols;
  for (const auto& c : metric_columns(p))
    if (c.metric != Metric::kFailTime) cols.push_back(c);
  return cols;
}

std::vector<MetricColumn> resolve_metric_columns(PlantKind p,
                                                 std::vector<std::string> metrics) {
  if (metrics.empty()) metrics = {"pos_rms", "pos_tail_max"};
  const std::vector<MetricColumn> known = summary_columns(p);
  std::vector<MetricColumn> cols;
  for (const auto& m : metrics) {
    bool found = false;
    for (const auto& c : known) {
      if (c.name == m ||
          (c.name.rfind(m + "_", 0) == 0 && c.name.size() == m.size() + 2)) {
        cols.push_back(c);
        found = true;
      }
    }
    if (!found) {
      std::vector<std::string> names;
      std::string all_names;
      for (const auto& c : known) {
        names.push_back(c.name);
        all_names += (all_names.empty() ? "" : ", ") + c.name;
      }
      throw ConfigError("--metric '" + m + "' is not a metric of plant " + plant_name(p) +
                        did_you_mean(nearest_all(m, names)) + " (known: " + all_names +
                        ")");
    }
  }
  return cols;
}

FailureStats failure_stats(const std::uint8_t* status, std::uint64_t n) {
  FailureStats f;
  for (std::uint64_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < kStatusCount; ++k) {
      if (status[i] == static_cast<std::uint8_t>(kAllStatuses[k])) ++f.counts[k];
    }
  }
  f.n_run = n - f.counts[status_index(Status::kNotRun)];
  if (f.n_valid() > 0) {
    f.failure_rate = static_cast<double>(f.n_failed()) / static_cast<double>(f.n_valid());
    f.ci = wilson_interval(f.n_failed(), f.n_valid());
  }
  return f;
}

std::vector<SummaryRow> summary_rows(PlantKind p, const std::uint8_t* status,
                                     const double* metrics, std::uint64_t n,
                                     std::vector<std::string>* omitted) {
  std::vector<SummaryRow> rows;
  for (const auto& c : summary_columns(p)) {
    std::vector<double> v;
    for (std::uint64_t i = 0; i < n; ++i) {
      if (status[i] != static_cast<std::uint8_t>(Status::kOk)) continue;
      const double x = metrics[i * kMetricSlots + c.slot];
      if (std::isfinite(x)) v.push_back(x);
    }
    if (v.size() < 2) {
      if (omitted) omitted->push_back(c.name);
      continue;
    }
    rows.push_back({c.name, summarize(std::move(v))});
  }
  return rows;
}

std::vector<ComparisonRow> comparison_rows(PlantKind p, const std::uint8_t* status,
                                           const double* metrics,
                                           const std::uint8_t* ref_status,
                                           const double* ref_metrics, std::uint64_t n,
                                           std::uint64_t seed, int threads) {
  std::vector<ComparisonRow> rows;
  const int n_threads = threads > 0 ? threads : omp_get_max_threads();
  const auto cols = summary_columns(p);
  constexpr double kWorst = std::numeric_limits<double>::infinity();
  // A failed run's value in the worst-rank comparison; NaN: the pair is not valid.
  auto ranked = [&](std::uint8_t st, double x) {
    if (st == static_cast<std::uint8_t>(Status::kOk)) return x;
    return excluded_status(st) ? NAN : kWorst;
  };
  // The metrics are independent (each its own bootstrap seed): computed in parallel,
  // kept in column order, so the rows are the same for any thread count.
  std::vector<std::optional<ComparisonRow>> out(cols.size());
  std::vector<std::exception_ptr> error(cols.size());
  const long n_cols = static_cast<long>(cols.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(n_threads)
  for (long kk = 0; kk < n_cols; ++kk) {
    const auto k = static_cast<std::size_t>(kk);
    try {
      const auto& c = cols[k];
      std::vector<double> a, r, a_all, r_all;
      for (std::uint64_t i = 0; i < n; ++i) {
        const double x = metrics[i * kMetricSlots + c.slot];
        const double y = ref_metrics[i * kMetricSlots + c.slot];
        a_all.push_back(ranked(status[i], x));
        r_all.push_back(ranked(ref_status[i], y));
        if (status[i] != static_cast<std::uint8_t>(Status::kOk) ||
            ref_status[i] != static_cast<std::uint8_t>(Status::kOk))
          continue;
        a.push_back(x);
        r.push_back(y);
      }
      const std::uint64_t boot_seed = sample_seed(seed, 1000003u + k);
      const PairedComparison pc = compare_paired(a, r, boot_seed, kBootstrapResamples);
      const WorstRankComparison all = compare_worst_rank(a_all, r_all);
      // As for summary rows: no statistics from a single pair.
      if (pc.n < 2 && all.n < 2) continue;
      out[k] = ComparisonRow{c.name, pc, all, boot_seed};
    } catch (...) {
      error[k] = std::current_exception();
    }
  }
  for (const auto& e : error)
    if (e) std::rethrow_exception(e);
  for (auto& row : out)
    if (row) rows.push_back(std::move(*row));
  return rows;
}

PairedRateDifference failure_comparison(const std::uint8_t* status,
                                        const std::uint8_t* ref_status, std::uint64_t n) {
  std::size_t cell[2][2] = {{0, 0}, {0, 0}};  // [variant failed][reference failed]
  for (std::uint64_t i = 0; i < n; ++i) {
    if (excluded_status(status[i]) || excluded_status(ref_status[i])) continue;
    constexpr auto kOk = static_cast<std::uint8_t>(Status::kOk);
    ++cell[status[i] != kOk][ref_status[i] != kOk];
  }
  return paired_rate_difference(cell[1][1], cell[1][0], cell[0][1], cell[0][0]);
}

}  // namespace quadmc
