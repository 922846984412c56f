#include "quadmc/study/study_summary.hpp"

#include <omp.h>

#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <stdexcept>

#include "quadmc/sim/simulate.hpp"
#include "quadmc/sim/suggestion.hpp"
#include "quadmc/sim/plant_info.hpp"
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

bool find_summary_column(PlantKind p, const std::string& name, MetricColumn& out,
                         std::string* unknown) {
  std::vector<std::string> names;
  std::string list;
  for (const auto& c : summary_columns(p)) {
    if (c.name == name) {
      out = c;
      return true;
    }
    names.push_back(c.name);
    list += (list.empty() ? "" : ", ") + c.name;
  }
  if (unknown)
    *unknown = "'" + name + "' is not a metric of plant " + plant_name(p) +
               did_you_mean(nearest_all(name, names)) + " (" + list + ")";
  return false;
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

MetricDirection column_direction(const std::string& column) {
  for (int m = 0; m < kMetricCount; ++m) {
    const MetricInfo& info = metric_info(static_cast<Metric>(m));
    const std::string name = info.name;
    if (column == name || (info.width == 3 && column.size() == name.size() + 2 &&
                           column.rfind(name + "_", 0) == 0))
      return info.direction;
  }
  throw std::invalid_argument("column_direction: '" + column + "' is no metric column");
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

namespace {

// Whether a side has the metric at all: false when it has ok runs and every one of them
// has no value (gain_* of a law without an adaptive gain). A side with no ok run cannot
// tell, and keeps the metric.
bool side_has_metric(const std::uint8_t* status, const double* metrics, std::uint64_t n,
                     int slot) {
  bool any_ok = false;
  for (std::uint64_t i = 0; i < n; ++i) {
    if (status[i] != static_cast<std::uint8_t>(Status::kOk)) continue;
    any_ok = true;
    if (!std::isnan(metrics[i * kMetricSlots + slot])) return true;
  }
  return !any_ok;
}

// The value that stands for "never settled" (an ok run whose settle_time_s is NaN): the
// run's duration T, or the largest settle time observed on either side when larger (a
// sampled duration), so it ranks after every settled run and before every failure.
double never_settled_value(const std::uint8_t* st, const double* m, const std::uint8_t* rst,
                           const double* rm, std::uint64_t n, int slot, double duration_s) {
  double v = duration_s;
  for (std::uint64_t i = 0; i < n; ++i) {
    if (st[i] == static_cast<std::uint8_t>(Status::kOk))
      v = std::fmax(v, m[i * kMetricSlots + slot]);
    if (rst[i] == static_cast<std::uint8_t>(Status::kOk))
      v = std::fmax(v, rm[i * kMetricSlots + slot]);
  }
  return v;
}

}  // namespace

RankedPairs worst_rank_pairs(const MetricColumn& c, const std::uint8_t* status,
                             const double* metrics, const std::uint8_t* ref_status,
                             const double* ref_metrics, std::uint64_t n,
                             double duration_s) {
  // A failed run's value: the metric's worst end.
  const double worst = metric_info(c.metric).direction == MetricDirection::kHigher
                           ? -std::numeric_limits<double>::infinity()
                           : std::numeric_limits<double>::infinity();
  const bool settle = c.metric == Metric::kSettleTime;
  const double never = settle ? never_settled_value(status, metrics, ref_status,
                                                    ref_metrics, n, c.slot, duration_s)
                              : NAN;
  // NaN: the pair is not valid (an invalid or not-run side; an ok run without a value,
  // except settle_time_s's "never settled").
  auto ranked = [&](std::uint8_t st, double x) {
    if (st == static_cast<std::uint8_t>(Status::kOk))
      return settle && std::isnan(x) ? never : x;
    return excluded_status(st) ? NAN : worst;
  };
  RankedPairs out;
  out.a.resize(n);
  out.ref.resize(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    out.a[i] = ranked(status[i], metrics[i * kMetricSlots + c.slot]);
    out.ref[i] = ranked(ref_status[i], ref_metrics[i * kMetricSlots + c.slot]);
  }
  return out;
}

std::vector<ComparisonRow> comparison_rows(PlantKind p, const std::uint8_t* status,
                                           const double* metrics,
                                           const std::uint8_t* ref_status,
                                           const double* ref_metrics, std::uint64_t n,
                                           std::uint64_t seed, int threads,
                                           double duration_s) {
  std::vector<ComparisonRow> rows;
  const int n_threads = threads > 0 ? threads : omp_get_max_threads();
  const auto cols = summary_columns(p);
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
      const MetricDirection dir = metric_info(c.metric).direction;
      const std::uint64_t boot_seed = sample_seed(seed, 1000003u + k);
      if (!side_has_metric(status, metrics, n, c.slot) ||
          !side_has_metric(ref_status, ref_metrics, n, c.slot)) {
        out[k] = ComparisonRow{c.name, PairedComparison{}, WorstRankComparison{},
                               boot_seed, false};
        continue;
      }
      const RankedPairs rp = worst_rank_pairs(c, status, metrics, ref_status,
                                              ref_metrics, n, duration_s);
      std::vector<double> a, r;  // survivors: both ok with values
      for (std::uint64_t i = 0; i < n; ++i) {
        if (status[i] != static_cast<std::uint8_t>(Status::kOk) ||
            ref_status[i] != static_cast<std::uint8_t>(Status::kOk))
          continue;
        a.push_back(rp.a[i]);
        r.push_back(rp.ref[i]);
      }
      const PairedComparison pc =
          compare_paired(a, r, boot_seed, kBootstrapResamples, dir);
      const WorstRankComparison all = compare_worst_rank(rp.a, rp.ref, dir);
      // As for summary rows: no statistics from a single pair.
      if (pc.n < 2 && all.n < 2) continue;
      out[k] = ComparisonRow{c.name, pc, all, boot_seed, true};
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
