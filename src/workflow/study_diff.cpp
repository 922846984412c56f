#include "quadmc/workflow/study_diff.hpp"

#include <algorithm>
#include <cmath>

#include "io/h5.hpp"
#include "quadmc/io/study_reader.hpp"
#include "quadmc/sim/status.hpp"
#include "quadmc/study/config_file.hpp"
#include "quadmc/study/statistics.hpp"
#include "quadmc/study/study_summary.hpp"
#include "quadmc/workflow/output_file.hpp"

namespace quadmc {

namespace {

struct Side {
  std::string config;
  std::string design_sha1;  ///< of the [sample] design file, "" without one
  StudyPlan plan;
  StudyResults results;
};

Side load(const std::string& path) {
  if (!file_exists(path)) {
    throw ConfigError(
        "'" + path + "' does not exist" +
        (file_exists(partial_path(path)) ? " (only its unfinished .partial)" : ""));
  }
  check_not_being_written(path);
  Side s;
  {
    h5::File f = h5::File::open(path, false);
    if (!h5::has_attr(f.root(), "config") || !h5::has_attr(f.root(), "complete"))
      throw ConfigError("'" + path + "' is not a quadmc study file");
    if (h5::get_attr_uint64(f.root(), "complete") != 1)
      throw ConfigError("'" + path + "' is an incomplete study");
    if (h5::has_attr(f.root(), "shard_count") &&
        h5::get_attr_uint64(f.root(), "shard_count") > 1)
      throw ConfigError("'" + path +
                        "' is one shard; diff the merged file (quadmc merge)");
    s.config = h5::get_attr_string(f.root(), "config");
    if (h5::has_attr(f.root(), "design_sha1"))
      s.design_sha1 = h5::get_attr_string(f.root(), "design_sha1");
  }
  try {
    // The rows only: the design file need not exist any more (its hash is compared).
    s.plan = make_plan(build_config(read_ini_text(s.config, path + ":config")),
                       DesignUse::kSkip);
  } catch (const ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw ConfigError("cannot rebuild the study of '" + path + "': " + e.what());
  }
  s.results.reset(s.plan.variants.size(), s.plan.n_points() * s.plan.n_samples);
  read_result_rows(path, s.plan, 0, s.plan.n_samples, s.results);
  return s;
}

// What must agree for the samples to be the same cases.
void check_pairable(const Side& a, const Side& b, const DiffRequest& rq) {
  auto refuse = [&](const std::string& what) {
    throw ConfigError("'" + rq.old_path + "' and '" + rq.new_path +
                      "' are not the same sampled cases: " + what);
  };
  if (a.plan.n_samples != b.plan.n_samples)
    refuse("study.samples " + std::to_string(a.plan.n_samples) + " vs " +
           std::to_string(b.plan.n_samples));
  if (a.plan.seed != b.plan.seed) refuse("different study.seed");
  if (a.plan.sampler_kind != b.plan.sampler_kind) refuse("different study.sampler");
  if (a.design_sha1 != b.design_sha1)
    refuse("different [sample] design contents (design_sha1 " +
           (a.design_sha1.empty() ? std::string("none") : a.design_sha1) + " vs " +
           (b.design_sha1.empty() ? std::string("none") : b.design_sha1) + ")");
  if (a.plan.n_points() != b.plan.n_points()) refuse("a different [sweep]");
  if (a.plan.config.scenario.plant != b.plan.config.scenario.plant)
    refuse("another plant");
}

double median_ok(const VariantResults& v, std::uint64_t p, std::uint64_t N, int slot) {
  std::vector<double> x;
  for (std::uint64_t i = 0; i < N; ++i) {
    const std::uint64_t r = p * N + i;
    const double m = v.metrics[r * kMetricSlots + static_cast<std::size_t>(slot)];
    if (v.status[r] == static_cast<std::uint8_t>(Status::kOk) && !std::isnan(m))
      x.push_back(m);
  }
  if (x.empty()) return NAN;
  std::sort(x.begin(), x.end());
  return quantile_sorted(x, 0.5);
}

}  // namespace

std::size_t DiffReport::flagged() const {
  return static_cast<std::size_t>(std::count_if(
      rows.begin(), rows.end(), [](const DiffRow& r) { return r.flagged; }));
}

DiffReport diff_studies(const DiffRequest& rq) {
  if (!(rq.alpha > 0.0 && rq.alpha < 1.0))
    throw ConfigError("--alpha " + format_real(rq.alpha) + " must be in (0, 1)");
  if (!(rq.tolerance >= 0.0 && std::isfinite(rq.tolerance)))
    throw ConfigError("--tolerance " + format_real(rq.tolerance) + " must be >= 0");
  const Side a = load(rq.old_path), b = load(rq.new_path);
  DiffReport rep;
  rep.study = b.plan.config.study.name;
  // [criteria] does not change results; anything else that differs is named.
  const std::string ca = without_section(a.config, "criteria");
  const std::string cb = without_section(b.config, "criteria");
  if (ca != cb) {
    rep.config_note = first_differing_line(ca, cb);
    if (!rq.allow_config_change) {
      throw ConfigError("'" + rq.new_path + "' was run with another config than '" +
                        rq.old_path + "' (old vs new: " + rep.config_note +
                        "); add --allow-config-change to compare them anyway");
    }
  }
  check_pairable(a, b, rq);
  const std::vector<MetricColumn> cols =
      resolve_metric_columns(b.plan.config.scenario.plant, rq.metrics);
  const std::uint64_t N = b.plan.n_samples, P = b.plan.n_points();
  const auto ok = static_cast<std::uint8_t>(Status::kOk);
  for (std::size_t vb = 0; vb < b.plan.variants.size(); ++vb) {
    const std::string& name = b.plan.variants[vb].name;
    std::size_t va = a.plan.variants.size();
    for (std::size_t k = 0; k < a.plan.variants.size(); ++k)
      if (a.plan.variants[k].name == name) va = k;
    if (va == a.plan.variants.size()) continue;  // a variant only the new study runs
    const VariantResults &ra = a.results.variants[va], &rb = b.results.variants[vb];
    for (std::uint64_t p = 0; p < P; ++p) {
      // Failure rate: paired indicators.
      std::uint64_t n = 0, worse = 0, better = 0, both = 0, fail_a = 0, fail_b = 0;
      for (std::uint64_t i = 0; i < N; ++i) {
        const std::uint64_t r = p * N + i;
        if (excluded_status(ra.status[r]) || excluded_status(rb.status[r])) continue;
        ++n;
        const bool fa = ra.status[r] != ok, fb = rb.status[r] != ok;
        fail_a += fa;
        fail_b += fb;
        worse += !fa && fb;
        better += fa && !fb;
        both += fa && fb;
      }
      DiffRow fr;
      fr.variant = name;
      fr.quantity = "failure_rate";
      fr.point = p;
      fr.n = n;
      fr.old_value = n ? double(fail_a) / double(n) : NAN;
      fr.new_value = n ? double(fail_b) / double(n) : NAN;
      // Newcombe's paired interval and the exact McNemar p of the same 2 x 2 table (as
      // summarize's failure-rate difference): new = variant, old = reference.
      const PairedRateDifference rd =
          paired_rate_difference(both, worse, better, n - both - worse - better);
      fr.change = n ? rd.diff : NAN;
      fr.ci_lo = rd.ci_lo;
      fr.ci_hi = rd.ci_hi;
      fr.p = rd.mcnemar_p;
      // Flagged either way on one basis: the interval beyond the tolerance and p < alpha.
      fr.flagged = n > 0 && fr.ci_lo > rq.tolerance && fr.p < rq.alpha;
      fr.improved = n > 0 && fr.ci_hi < -rq.tolerance && fr.p < rq.alpha;
      rep.rows.push_back(fr);
      for (const MetricColumn& c : cols) {
        std::vector<double> x, y;
        for (std::uint64_t i = 0; i < N; ++i) {
          const std::uint64_t r = p * N + i;
          if (ra.status[r] != ok || rb.status[r] != ok) continue;
          x.push_back(rb.metrics[r * kMetricSlots + static_cast<std::size_t>(c.slot)]);
          y.push_back(ra.metrics[r * kMetricSlots + static_cast<std::size_t>(c.slot)]);
        }
        const PairedComparison pc = compare_paired(
            x, y, sample_seed(b.plan.seed + 7919 * vb, 3000017u + 104729u * p + c.slot),
            kBootstrapResamples);
        DiffRow mr;
        mr.variant = name;
        mr.quantity = c.name;
        mr.point = p;
        mr.n = pc.n;
        mr.old_value = median_ok(ra, p, N, c.slot);
        mr.new_value = median_ok(rb, p, N, c.slot);
        mr.change = pc.median_diff;
        mr.ci_lo = pc.ci_lo;
        mr.ci_hi = pc.ci_hi;
        mr.p = pc.wilcoxon_p;
        const double margin = rq.tolerance * std::fabs(mr.old_value);
        const bool higher_better =
            metric_info(c.metric).direction == MetricDirection::kHigher;
        const bool up = pc.ci_lo > margin, down = pc.ci_hi < -margin;
        const bool sig = pc.n >= 2 && pc.wilcoxon_p < rq.alpha;
        mr.flagged = sig && (higher_better ? down : up);
        mr.improved = sig && (higher_better ? up : down);
        rep.rows.push_back(mr);
      }
    }
  }
  return rep;
}

}  // namespace quadmc
