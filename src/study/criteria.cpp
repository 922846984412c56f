#include "quadmc/study/criteria.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "quadmc/sim/status.hpp"
#include "quadmc/sim/variant.hpp"
#include "quadmc/study/parameters.hpp"
#include "quadmc/study/sampler.hpp"
#include "quadmc/study/statistics.hpp"
#include "quadmc/study/study_plan.hpp"
#include "quadmc/study/study_summary.hpp"

namespace quadmc {

std::vector<std::string> split_criteria(const std::string& text) {
  return split_list(text);
}

namespace {

constexpr std::size_t kNotInStudy = static_cast<std::size_t>(-1);

// Index of a study variant; kNotInStudy for a variant of the plant the study does not run
// (study.variants narrowed by --set: the criterion is skipped with a warning); throws for
// a name that is no variant at all.
std::size_t variant_index(const StudyPlan& plan, const std::string& name,
                          const std::string& where) {
  std::vector<std::string> names;
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {
    if (plan.variants[v].name == name) return v;
    names.push_back(plan.variants[v].name);
  }
  const auto all = variant_names(plan.config.scenario.plant);
  if (std::find(all.begin(), all.end(), name) != all.end()) return kNotInStudy;
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw ConfigError(where + ": '" + name + "' is not a study variant" +
                    did_you_mean(nearest_all(name, names)) + " (study.variants: " + list +
                    ")");
}

// "median_diff(pos_rms, teel+sbs) < 0" -> kind, metric criterion text, other variant.
// With `star`, a paired criterion against the variant itself is returned (the caller
// skips it) instead of refused.
StudyCriterion parse_one(const StudyPlan& plan, std::size_t variant,
                         const std::string& expr, const std::string& where, bool star) {
  StudyCriterion c;
  c.variant = variant;
  const PlantKind plant = plan.config.scenario.plant;
  const std::string t = trim(expr);
  for (const auto& [name, kind] : {std::pair<const char*, StudyCriterion::Kind>{
                                       "median_diff", StudyCriterion::Kind::kMedianDiff},
                                   {"win_rate", StudyCriterion::Kind::kWinRate}}) {
    const std::string head = std::string(name) + "(";
    if (t.rfind(head, 0) != 0) continue;
    const auto close = t.find(')');
    if (close == std::string::npos)
      throw ConfigError(where + " '" + t + "': missing ')'");
    const auto args = split_list(t.substr(head.size(), close - head.size()));
    if (args.size() != 2)
      throw ConfigError(where + " '" + t + "': " + name + " takes (METRIC, VARIANT)");
    c.kind = kind;
    c.other = variant_index(plan, args[1], where + " '" + t + "'");
    if (c.other == kNotInStudy) return c;
    if (c.other == variant && !star)
      throw ConfigError(where + " '" + t + "': a variant compared with itself");
    // The metric and the comparison parse as a margin criterion "median(METRIC) OP x".
    c.margin =
        parse_criterion("median(" + args[0] + ")" + t.substr(close + 1), plant, where);
    if (kind == StudyCriterion::Kind::kWinRate &&
        !(c.margin.threshold >= 0.0 && c.margin.threshold <= 1.0))
      throw ConfigError(where + " '" + t + "': a win rate threshold must be in [0, 1]");
    c.text = std::string(name) + "(" + args[0] + ", " + args[1] + ") " + c.margin.op +
             " " + format_real(c.margin.threshold);
    return c;
  }
  c.margin = parse_criterion(t, plant, where);
  c.text = c.margin.text;
  return c;
}

MetricColumn column_of(PlantKind p, const std::string& metric) {
  for (const auto& col : summary_columns(p))
    if (col.name == metric) return col;
  throw ConfigError("criterion: '" + metric + "' is not a metric column");
}

}  // namespace

std::vector<StudyCriterion> parse_study_criteria(const StudyPlan& plan,
                                                 std::vector<std::string>* skipped) {
  std::vector<StudyCriterion> out;
  for (const CriteriaEntry& e : plan.config.criteria) {
    const std::string where =
        e.origin == "--require"
            ? "--require '" + e.variant + ": " + e.exprs + "'"
            : "config key 'criteria." + e.variant + "' (" + e.origin + ")";
    std::vector<std::size_t> targets;
    if (e.variant == "*") {
      for (std::size_t v = 0; v < plan.variants.size(); ++v) targets.push_back(v);
    } else {
      targets.push_back(variant_index(plan, e.variant, where));
    }
    for (const std::string& expr : split_criteria(e.exprs)) {
      if (expr.empty()) throw ConfigError(where + ": empty criterion");
      for (std::size_t v : targets) {
        if (v == kNotInStudy) {
          if (skipped)
            skipped->push_back(where + ": '" + expr +
                               "' skipped: the study does not run " + e.variant);
          continue;
        }
        // "*" with a paired criterion skips the variant it compares against.
        StudyCriterion c = parse_one(plan, v, expr, where, e.variant == "*");
        if (c.kind != StudyCriterion::Kind::kMargin && c.other == kNotInStudy) {
          if (skipped)
            skipped->push_back(
                where + ": '" + expr +
                "' skipped: the study does not run the variant it compares "
                "against");
          continue;
        }
        if (c.kind != StudyCriterion::Kind::kMargin && c.other == v) continue;
        c.origin = e.origin;
        out.push_back(std::move(c));
      }
    }
  }
  return out;
}

std::vector<CriterionResult> evaluate_criteria(
    const StudyPlan& plan, const std::vector<StudyCriterion>& criteria,
    const StudyResults& results) {
  std::vector<CriterionResult> out;
  const PlantKind plant = plan.config.scenario.plant;
  const std::uint64_t N = plan.n_samples, P = plan.n_points();
  for (std::size_t k = 0; k < criteria.size(); ++k) {
    const StudyCriterion& c = criteria[k];
    const VariantResults& vr = results.variants[c.variant];
    for (std::uint64_t p = 0; p < P; ++p) {
      CriterionResult r;
      r.variant = plan.variants[c.variant].name;
      r.text = c.text;
      r.point = p;
      const std::uint8_t* st = vr.status.data() + p * N;
      if (c.kind == StudyCriterion::Kind::kMargin) {
        const FailureStats f = failure_stats(st, N);
        r.n = f.n_valid();
        r.value = criterion_statistic(c.margin, plant, st,
                                      vr.metrics.data() + p * N * kMetricSlots, N);
        if (c.margin.stat == Criterion::Stat::kFailureRate) {
          r.ci_lo = f.ci.lo;
          r.ci_hi = f.ci.hi;
        }
      } else {
        const VariantResults& other = results.variants[c.other];
        const MetricColumn col = column_of(plant, c.margin.metric);
        const MetricDirection dir = metric_info(col.metric).direction;
        const double duration_s =
            plan.sweep.active()
                ? apply_sweep_point(plan.config.scenario, plan.sweep, p).sim.duration_s
                : plan.config.scenario.sim.duration_s;
        // The headline's coding: a failed run ranks worst in the metric's direction.
        const RankedPairs rp = worst_rank_pairs(
            col, vr.status.data() + p * N, vr.metrics.data() + p * N * kMetricSlots,
            other.status.data() + p * N, other.metrics.data() + p * N * kMetricSlots, N,
            duration_s);
        if (c.kind == StudyCriterion::Kind::kMedianDiff) {
          // Both failed: inf - inf, no information on the difference (dropped).
          const PairedComparison pc =
              compare_paired(rp.a, rp.ref, sample_seed(plan.seed + 7919 * k, 2000003u + p),
                             kBootstrapResamples, dir);
          r.n = pc.n;
          r.value = pc.median_diff;
          r.ci_lo = pc.ci_lo;
          r.ci_hi = pc.ci_hi;
        } else {
          // The headline's win rate: variant better, ties and both-failed pairs 1/2.
          const WorstRankComparison w = compare_worst_rank(rp.a, rp.ref, dir);
          r.n = w.n;
          r.value = w.win_rate;
          // Wilson interval of the win count (a tie counts 1/2, rounded down).
          const Interval wi = wilson_interval(
              static_cast<std::size_t>(std::floor(w.win_rate * double(w.n) + 1e-9)), w.n);
          r.ci_lo = wi.lo;
          r.ci_hi = wi.hi;
        }
      }
      r.pass = c.margin.holds(r.value);
      out.push_back(std::move(r));
    }
  }
  return out;
}

std::size_t count_failed(const std::vector<CriterionResult>& results) {
  return static_cast<std::size_t>(std::count_if(
      results.begin(), results.end(), [](const CriterionResult& r) { return !r.pass; }));
}

}  // namespace quadmc
