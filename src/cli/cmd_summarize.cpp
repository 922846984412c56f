// quadmc summarize: the per-variant table of a study file, paired against the reference.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "cli_args.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "io/damage_probe.hpp"
#include "quadmc/io/study_reader.hpp"
#include "quadmc/sim/plant_info.hpp"
#include "quadmc/study/study_summary.hpp"
#include "quadmc/workflow/rare_session.hpp"
#include "quadmc/workflow/worst_session.hpp"
#include "quadmc/workflow/criteria_report.hpp"
#include "quadmc/workflow/output_file.hpp"

namespace quadmc::cli {

namespace {

std::string fmt(double v, const char* f = "%.4g") {
  if (std::isnan(v)) return "-";
  char b[48];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

const Summary* find_summary(const StudyFileSummary::Variant& v, std::uint64_t p,
                            const std::string& m) {
  const auto it = v.summary.find({p, m});
  return it == v.summary.end() ? nullptr : &it->second;
}

const PairedComparison* find_cmp(const StudyFileSummary::Variant& v, std::uint64_t p,
                                 const std::string& m) {
  const auto it = v.comparison.find({p, m});
  return it == v.comparison.end() ? nullptr : &it->second;
}

const WorstRankComparison* find_all(const StudyFileSummary::Variant& v, std::uint64_t p,
                                    const std::string& m) {
  const auto it = v.comparison_all.find({p, m});
  return it == v.comparison_all.end() ? nullptr : &it->second;
}

// "x [lo, hi]" of an estimate with its interval.
std::string with_ci(double x, double lo, double hi, const char* f = "%.4g") {
  return fmt(x, f) + " [" + fmt(lo, f) + ", " + fmt(hi, f) + "]";
}

std::string rate_ci(const FailureStats& f) {
  return fmt(f.failure_rate, "%.3f") + " [" + fmt(f.ci.lo, "%.3f") + ", " +
         fmt(f.ci.hi, "%.3f") + "]";
}

// Metric columns of the study's plant matching the --metric names.
std::vector<std::string> resolve_columns(const StudyFileSummary& s,
                                         const std::vector<std::string>& metrics) {
  std::vector<std::string> cols;
  for (const auto& c : resolve_metric_columns(parse_plant(s.plant), metrics))
    cols.push_back(c.name);
  return cols;
}

// Width of the point-label column.
int label_width(const StudyFileSummary& s) {
  int lw = 0;
  for (std::uint64_t p = 0; p < s.n_points; ++p)
    lw = std::max<int>(lw, static_cast<int>(s.point_label(p).size()));
  return lw;
}

// One CSV row per (variant, point, metric).
void print_csv(const StudyFileSummary& s, const std::vector<std::string>& cols) {
  const std::uint64_t P = s.n_points;
  std::printf(
      "variant,point,%smetric,n_ok,failure_rate,failure_ci_lo,failure_ci_hi,median,p95,"
      "mean,diff_median,diff_ci_lo,diff_ci_hi,win_rate,wilcoxon_p,n_all,hl_shift,hl_ci_"
      "lo,"
      "hl_ci_hi,win_rate_all,worst_rank_p,failure_diff,failure_diff_ci_lo,"
      "failure_diff_ci_hi,mcnemar_p\n",
      [&] {
        static std::string h;
        h.clear();
        for (const auto& n : s.sweep_names) h += n + ",";
        return h.c_str();
      }());
  for (std::size_t k = 0; k < s.variants.size(); ++k) {
    const auto& v = s.v[k];
    for (std::uint64_t p = 0; p < P; ++p) {
      std::string pv;
      for (std::size_t a = 0; a < s.sweep_names.size(); ++a) {
        char b[32];
        std::snprintf(b, sizeof b, "%.17g,", s.sweep_points[p][a]);
        pv += b;
      }
      for (const auto& c : cols) {
        const Summary* r = find_summary(v, p, c);
        const PairedComparison* pc = find_cmp(v, p, c);
        const PairedComparison z{};
        const PairedComparison& q = pc ? *pc : z;
        const WorstRankComparison* wa = find_all(v, p, c);
        const WorstRankComparison wz{};
        const WorstRankComparison& w = wa ? *wa : wz;
        const PairedRateDifference fz{};
        const PairedRateDifference& fd =
            p < v.failure_comparison.size() ? v.failure_comparison[p] : fz;
        std::printf(
            "%s,%llu,%s%s,%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%."
            "17g,%.17g,%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
            s.variants[k].c_str(), static_cast<unsigned long long>(p), pv.c_str(),
            c.c_str(), r ? r->n : 0, v.failures[p].failure_rate, v.failures[p].ci.lo,
            v.failures[p].ci.hi, r ? r->p50 : NAN, r ? r->p95 : NAN, r ? r->mean : NAN,
            q.median_diff, q.ci_lo, q.ci_hi, q.win_rate, q.wilcoxon_p, w.n, w.shift,
            w.ci_lo, w.ci_hi, w.win_rate, w.wilcoxon_p, fd.diff, fd.ci_lo, fd.ci_hi,
            fd.mcnemar_p);
      }
    }
  }
}

void print_header(const StudyFileSummary& s) {
  const std::uint64_t P = s.n_points;
  const bool sweep = !s.sweep_names.empty();
  std::printf(
      "study %s: %llu samples (%s sampler, seed %llu)%s, plant %s, reference %s\n",
      s.name.c_str(), static_cast<unsigned long long>(s.n_samples), s.sampler.c_str(),
      static_cast<unsigned long long>(s.seed),
      sweep ? (" x " + std::to_string(P) + " sweep points").c_str() : "", s.plant.c_str(),
      s.reference.c_str());
  std::printf("%llu simulations, %.3g closed-loop steps, wall %.1f s, CPU %.1f s\n\n",
              static_cast<unsigned long long>(s.simulations),
              static_cast<double>(s.sim_steps), s.wall_time_s, s.cpu_time_s);
}

// Compact points x variants matrices of the failure rate and of each metric's median.
void print_sweep_matrices(const StudyFileSummary& s,
                          const std::vector<std::string>& cols) {
  const std::uint64_t P = s.n_points;
  const int lw = label_width(s);
  // Compact matrices: points x variants.
  auto matrix = [&](const std::string& title, auto cell) {
    std::printf("%s (rows: sweep points, columns: variants)\n", title.c_str());
    std::printf("%-*s", std::max(lw, 5), "point");
    for (const auto& n : s.variants) std::printf(" %22s", n.c_str());
    std::printf("\n");
    for (std::uint64_t p = 0; p < P; ++p) {
      std::printf("%-*s", std::max(lw, 5), s.point_label(p).c_str());
      for (std::size_t k = 0; k < s.variants.size(); ++k)
        std::printf(" %22s", cell(s.v[k], p).c_str());
      std::printf("\n");
    }
    std::printf("\n");
  };
  matrix("failure rate [95% CI]",
         [&](const auto& v, std::uint64_t p) { return rate_ci(v.failures[p]); });
  for (const auto& c : cols) {
    matrix("median " + c + " over successful samples",
           [&](const auto& v, std::uint64_t p) {
             const Summary* r = find_summary(v, p, c);
             return r ? fmt(r->p50) : std::string("-");
           });
  }
}

// The p values of every table, Holm-adjusted per table or over the whole study.
struct HolmFamilies {
  std::map<std::string, std::vector<double>> raw, adjusted;  // by table, (k * P + p)
  bool study_wide{false};
  void add(const std::string& table, std::vector<double> p) { raw[table] = std::move(p); }
  void adjust() {
    if (!study_wide) {
      for (const auto& [t, p] : raw) adjusted[t] = holm_adjust(p);
      return;
    }
    std::vector<double> all;
    for (const auto& [t, p] : raw) all.insert(all.end(), p.begin(), p.end());
    const std::vector<double> adj = holm_adjust(all);
    std::size_t at = 0;
    for (const auto& [t, p] : raw) {
      adjusted[t].assign(adj.begin() + static_cast<std::ptrdiff_t>(at),
                         adj.begin() + static_cast<std::ptrdiff_t>(at + p.size()));
      at += p.size();
    }
  }
  // The number of tests in the family of `table` (NaN p values, n/a rows, not counted).
  std::size_t family_size(const std::string& table) const {
    std::size_t m = 0;
    for (const auto& [t, p] : raw)
      if (study_wide || t == table)
        m += static_cast<std::size_t>(
            std::count_if(p.begin(), p.end(), [](double x) { return !std::isnan(x); }));
    return m;
  }
  std::string family_note(const std::string& table) const {
    return study_wide ? "Holm over all " + std::to_string(family_size(table)) +
                            " tests of the study (--holm study)"
                      : "Holm over the " + std::to_string(family_size(table)) +
                            " tests of this table";
  }
};

HolmFamilies holm_families(const StudyFileSummary& s, const std::vector<std::string>& cols,
                           bool study_wide) {
  HolmFamilies h;
  h.study_wide = study_wide;
  const auto collect = [&](auto p_of) {
    std::vector<double> raw;
    for (std::size_t k = 0; k < s.variants.size(); ++k)
      for (std::uint64_t p = 0; p < s.n_points; ++p) raw.push_back(p_of(s.v[k], p));
    return raw;
  };
  h.add("failure", collect([](const auto& v, std::uint64_t p) {
    return p < v.failure_comparison.size() ? v.failure_comparison[p].mcnemar_p : NAN;
  }));
  for (const auto& c : cols) {
    h.add("headline:" + c, collect([&](const auto& v, std::uint64_t p) {
      const WorstRankComparison* w = find_all(v, p, c);
      return w && w->n > 0 ? w->wilcoxon_p : NAN;
    }));
    h.add("survivors:" + c, collect([&](const auto& v, std::uint64_t p) {
      const PairedComparison* pc = find_cmp(v, p, c);
      return pc && pc->n > 0 ? pc->wilcoxon_p : NAN;
    }));
  }
  h.adjust();
  return h;
}

// The per-variant status table and the invalid cases.
void print_status_table(const StudyFileSummary& s) {
  const std::uint64_t P = s.n_points;
  const bool sweep = !s.sweep_names.empty();
  const int lw = label_width(s);
  // The invalid column only when there are invalid cases (the usual table unchanged).
  const bool invalid = !s.invalid.empty();
  // Likewise the oscillating column (fail.oscillation on and some run oscillating).
  constexpr std::size_t kOsc = status_index(Status::kOscillating);
  bool oscillating = false;
  for (const auto& v : s.v)
    for (const FailureStats& f : v.failures) oscillating = oscillating || f.counts[kOsc] > 0;
  std::printf("%-14s %-*s %6s %6s %8s %10s %8s %9s %6s%s%s  %-22s\n", "variant", lw,
              sweep ? "point" : "", "runs", "ok", "diverged", "overturned", "singular",
              "nonfinite", "error", oscillating ? " oscillating" : "",
              invalid ? " invalid" : "",
              invalid ? "failure rate of valid cases" : "failure rate [95% CI]");
  for (std::size_t k = 0; k < s.variants.size(); ++k) {
    for (std::uint64_t p = 0; p < P; ++p) {
      const FailureStats& f = s.v[k].failures[p];
      std::printf("%-14s %-*s %6llu %6llu %8llu %10llu %8llu %9llu %6llu",
                  s.variants[k].c_str(), lw, s.point_label(p).c_str(),
                  static_cast<unsigned long long>(f.n_run),
                  static_cast<unsigned long long>(f.counts[0]),
                  static_cast<unsigned long long>(f.counts[1]),
                  static_cast<unsigned long long>(f.counts[2]),
                  static_cast<unsigned long long>(f.counts[3]),
                  static_cast<unsigned long long>(f.counts[4]),
                  static_cast<unsigned long long>(f.counts[5]));
      if (oscillating)
        std::printf(" %11llu", static_cast<unsigned long long>(f.counts[kOsc]));
      if (invalid) std::printf(" %7llu", static_cast<unsigned long long>(f.n_invalid()));
      std::printf("  %s\n", rate_ci(f).c_str());
    }
  }
  if (!invalid) return;
  std::printf(
      "\n%zu invalid sampled cases (status invalid: a physically impossible case, not "
      "simulated; excluded from failure rates and comparisons):\n",
      s.invalid.size());
  for (std::size_t k = 0; k < s.invalid.size() && k < 10; ++k) {
    const auto& c = s.invalid[k];
    std::printf("  sample %llu%s: %s\n", static_cast<unsigned long long>(c.sample),
                sweep ? (" at " + s.point_label(c.point)).c_str() : "",
                c.message.c_str());
  }
  if (s.invalid.size() > 10)
    std::printf("  ... (%zu more: /variants/<v>/failures in the file)\n",
                s.invalid.size() - 10);
}

// The paired failure-rate difference (absent from files before it existed).
void print_failure_comparison(const StudyFileSummary& s, const HolmFamilies& h) {
  bool any_fc = false;
  for (const auto& v : s.v) any_fc = any_fc || !v.failure_comparison.empty();
  if (!any_fc) return;
  const std::uint64_t P = s.n_points;
  const int lw = label_width(s);
  const auto& holm = h.adjusted.at("failure");
  std::printf(
      "\nfailure-rate difference (variant - %s, paired on the samples valid for both; "
      "Newcombe 95%% CI, exact McNemar p; %s)\n",
      s.reference.c_str(), h.family_note("failure").c_str());
  std::printf("%-14s %-*s %6s %12s %12s   %-28s %9s %8s\n", "variant", lw,
              s.sweep_names.empty() ? "" : "point", "pairs", "only variant", "only ref.",
              "difference [95% CI]", "McNemar p", "Holm p");
  for (std::size_t k = 0; k < s.variants.size(); ++k) {
    for (std::uint64_t p = 0; p < P; ++p) {
      const auto& fcv = s.v[k].failure_comparison;
      if (p >= fcv.size()) {
        std::printf("%-14s %-*s %6s %12s %12s   %s\n", s.variants[k].c_str(), lw,
                    s.point_label(p).c_str(), "", "", "",
                    s.variants[k] == s.reference ? "(reference)" : "-");
        continue;
      }
      const PairedRateDifference& d = fcv[p];
      std::printf("%-14s %-*s %6zu %12zu %12zu   %-28s %9s %8s\n", s.variants[k].c_str(),
                  lw, s.point_label(p).c_str(), d.n, d.variant_only, d.reference_only,
                  with_ci(d.diff, d.ci_lo, d.ci_hi, "%.3f").c_str(),
                  fmt(d.mcnemar_p, "%.2g").c_str(), fmt(holm[k * P + p], "%.2g").c_str());
    }
  }
}

// The title of a metric column's tables: name, unit and direction, "pos_rms [m] (lower is
// better)"; a unit that depends on the law (gain_*) reads "[per law]".
std::string metric_title(const StudyFileSummary& s, const std::string& column) {
  const PlantKind plant = parse_plant(s.plant);
  const MetricColumn col = resolve_metric_columns(plant, {column}).front();
  return column + " [" + metric_unit(plant, col.metric) + "] (" +
         (column_direction(column) == MetricDirection::kHigher ? "higher" : "lower") +
         " is better)";
}

// Headline table of one metric: summary over the successful samples and the comparison
// over all valid pairs with a failed run ranked worst.
void print_headline(const StudyFileSummary& s, const std::string& c, const HolmFamilies& h,
                    double min_effect) {
  const std::uint64_t P = s.n_points;
  const int lw = label_width(s);
  const auto negligible = [&](double x) {
    return min_effect > 0 && std::fabs(x) < min_effect ? " negligible" : "";
  };
  std::printf(
      "\n%s: median, p95, mean over successful samples; headline comparison over "
      "all valid pairs, a failed run ranked worse than any success (Hodges-Lehmann "
      "shift of variant - %s; %s)\n",
      metric_title(s, c).c_str(), s.reference.c_str(),
      h.family_note("headline:" + c).c_str());
  const auto& holm = h.adjusted.at("headline:" + c);
  std::printf("%-14s %-*s %6s %11s %11s %11s   %6s %-32s %6s %9s %8s\n", "variant", lw,
              s.sweep_names.empty() ? "" : "point", "n_ok", "median", "p95", "mean",
              "pairs", "shift [95% CI]", "win", "Wilcoxon p", "Holm p");
  for (std::size_t k = 0; k < s.variants.size(); ++k) {
    for (std::uint64_t p = 0; p < P; ++p) {
      const auto& v = s.v[k];
      const Summary* r = find_summary(v, p, c);
      std::string n = "", diff = s.variants[k] == s.reference ? "(reference)" : "-";
      std::string win, pv, hv;
      const WorstRankComparison* w = find_all(v, p, c);
      if (w && w->n == 0) {
        diff = "n/a";  // a side without the metric (or no valid pair): no test
      } else if (w) {
        n = std::to_string(w->n);
        diff = with_ci(w->shift, w->ci_lo, w->ci_hi);
        win = fmt(w->win_rate, "%.2f");
        pv = fmt(w->wilcoxon_p, "%.2g");
        hv = fmt(holm[k * P + p], "%.2g") + negligible(w->shift);
      }
      std::printf("%-14s %-*s %6zu %11s %11s %11s   %6s %-32s %6s %9s %8s\n",
                  s.variants[k].c_str(), lw, s.point_label(p).c_str(), r ? r->n : 0,
                  r ? fmt(r->p50).c_str() : "-", r ? fmt(r->p95).c_str() : "-",
                  r ? fmt(r->mean).c_str() : "-", n.c_str(), diff.c_str(), win.c_str(),
                  pv.c_str(), hv.c_str());
    }
  }
}

// Survivors-only table of one metric: the pairs where both ended ok.
void print_survivors(const StudyFileSummary& s, const std::string& c, const HolmFamilies& h,
                     double min_effect) {
  const std::uint64_t P = s.n_points;
  const int lw = label_width(s);
  const auto negligible = [&](double x) {
    return min_effect > 0 && std::fabs(x) < min_effect ? " negligible" : "";
  };
  std::printf("%s, survivors only: pairs where both ended ok (median of variant - %s; %s)\n",
              c.c_str(), s.reference.c_str(), h.family_note("survivors:" + c).c_str());
  const auto& holm = h.adjusted.at("survivors:" + c);
  std::printf("%-14s %-*s %6s %-32s %6s %9s %8s\n", "variant", lw,
              s.sweep_names.empty() ? "" : "point", "pairs", "median difference [95% CI]",
              "win", "Wilcoxon p", "Holm p");
  for (std::size_t k = 0; k < s.variants.size(); ++k) {
    for (std::uint64_t p = 0; p < P; ++p) {
      const PairedComparison* pc = find_cmp(s.v[k], p, c);
      std::string n, diff = s.variants[k] == s.reference ? "(reference)" : "-";
      std::string win, pv, hv;
      if (pc && pc->n == 0) diff = "n/a";
      if (pc && pc->n > 0) {
        n = std::to_string(pc->n);
        diff = with_ci(pc->median_diff, pc->ci_lo, pc->ci_hi);
        win = fmt(pc->win_rate, "%.2f");
        pv = fmt(pc->wilcoxon_p, "%.2g");
        hv = fmt(holm[k * P + p], "%.2g") + negligible(pc->median_diff);
      }
      std::printf("%-14s %-*s %6s %-32s %6s %9s %8s\n", s.variants[k].c_str(), lw,
                  s.point_label(p).c_str(), n.c_str(), diff.c_str(), win.c_str(),
                  pv.c_str(), hv.c_str());
    }
  }
}

// The per-variant status table and, per metric, the summary and paired comparison.
void print_tables(const StudyFileSummary& s, const std::vector<std::string>& cols,
                  double min_effect, bool holm_study) {
  const HolmFamilies h = holm_families(s, cols, holm_study);
  print_status_table(s);
  print_failure_comparison(s, h);
  for (const auto& c : cols) {
    print_headline(s, c, h, min_effect);
    print_survivors(s, c, h, min_effect);
  }
  if (s.variants.empty()) return;
  std::printf(
      "\nRule: the headline ranks a failed run (any status but ok) worse than every "
      "successful one, in the metric's direction, so a law is not credited for failing "
      "on the hardest cases; survivors only drops those pairs. settle_time_s: an ok run "
      "that never settled counts as the run's duration (after every settled run, before "
      "every failure). win: the fraction of pairs where the variant is better, ties "
      "(both failed included) counting 1/2. n/a: the variant or the reference does not "
      "have the metric; no test. Holm p: Wilcoxon (McNemar) p adjusted %s (family-wise "
      "error rate)%s\n",
      holm_study ? "over every test of the study" : "over the tests of each table",
      min_effect > 0 ? ("; 'negligible': |shift or median difference| < --min-effect " +
                        fmt(min_effect))
                           .c_str()
                     : "");
}

// The file a resume of `file` writes: FILE for its temporary FILE.partial (issue 38.16).
std::string resume_target(const std::string& file) {
  const std::string suffix = ".partial";
  const bool temporary = file.size() > suffix.size() &&
                         file.compare(file.size() - suffix.size(), suffix.size(), suffix) == 0;
  return temporary ? file.substr(0, file.size() - suffix.size()) : file;
}

}  // namespace

int cmd_summarize(int argc, char** argv) {
  po::options_description desc(
      "usage: quadmc summarize FILE.h5 [--metric M]... [--csv] [--require 'V: EXPR']...\n"
      "                        [--junit FILE] [--holm table|study]\n"
      "\nPer-variant table of a `quadmc run` file: samples ok, failure rate with its "
      "Wilson\n95% interval, median and p95 of the chosen metrics, and the paired "
      "difference to the\nreference variant (median with bootstrap 95% CI, win rate, "
      "Wilcoxon p), then the study's criteria ([criteria] and --require; exit 5 when "
      "one fails).\n\noptions");
  std::string file;
  std::vector<std::string> metrics, requirements;
  std::string junit;
  bool csv = false;
  double min_effect = 0.0;
  std::string holm = "table";
  desc.add_options()("help,h", "show this help")(
      "min-effect", po::value(&min_effect),
      "practical threshold: a median difference smaller in magnitude is marked "
      "negligible")(
      "metric,m", po::value(&metrics)->composing(),
      "metric to show (repeatable; default pos_rms and pos_tail_max; gain_final etc. "
      "expand to their _x/_y/_z columns)")("csv", po::bool_switch(&csv),
                                           "comma-separated output for spreadsheets")(
      "require", po::value(&requirements)->composing(),
      "criterion 'VARIANT: EXPR' added to the study's [criteria]")(
      "junit", po::value(&junit), "write the criteria as JUnit XML to FILE")(
      "holm", po::value(&holm),
      "family of Holm's adjustment: 'table' (default; the tests of one table: one metric "
      "under one rule, or the failure rates) or 'study' (every test printed)");
  po::options_description hidden;
  hidden.add_options()("file", po::value(&file));
  po::variables_map vm;
  if (!parse_args(argc, argv, desc, hidden, {{"file", 1}}, "summarize", vm))
    return kExitOk;
  if (file.empty()) throw CliError{kExitInvalid, "FILE.h5 is required"};
  check_output_apart("--junit", junit,
                     {{"the study file", file}, {"the study's temporary", partial_path(file)}});
  if (holm != "table" && holm != "study")
    throw CliError{kExitInvalid, "--holm '" + holm + "' must be 'table' or 'study'"};
  if (!(min_effect >= 0.0) || !std::isfinite(min_effect))
    throw CliError{kExitInvalid,
                   "--min-effect " + fmt(min_effect) + " must be a number >= 0"};
  if (!file_exists(file)) {
    if (!file_exists(partial_path(file)))
      throw CliError{kExitInvalid, "'" + file + "' does not exist"};
    check_not_being_written(partial_path(file));  // "in use by pid N" while running
    throw CliError{kExitInvalid, "'" + file + "' does not exist yet: '" +
                                     partial_path(file) +
                                     "' holds an interrupted study; finish it with "
                                     "quadmc run STUDY.ini --resume --out " +
                                     file};
  }
  check_not_being_written(file);
  StudyFileSummary s;
  try {
    probe_readable(file);  // a damaged file: exit 2, not a crash (issue 38.9)
    const bool rare = is_rare_file(file), worst = !rare && is_worst_file(file);
    if (rare || worst) {  // a file of quadmc rare or worst: its table
      if (csv || !metrics.empty() || !requirements.empty())
        throw CliError{kExitInvalid, "'" + file + "' is a file of quadmc " +
                                         (rare ? "rare" : "worst") +
                                         ": --csv, --metric and --require apply to study "
                                         "files"};
      if (rare) {
        const RareSummary r = read_rare_file(file);
        std::printf("rare-event estimate of study %s\n%s", r.study_name.c_str(),
                    rare_report(r).c_str());
      } else {
        const WorstSummary w = read_worst_file(file);
        std::printf("worst-case search of study %s\n%s", w.study_name.c_str(),
                    worst_report(w).c_str());
      }
      return kExitOk;
    }
    s = read_study_summary(file);
  } catch (const std::exception& e) {
    throw CliError{kExitInvalid, e.what()};
  }
  if (!s.complete) {
    throw CliError{kExitInvalid, "'" + file +
                                     "' is an incomplete study (interrupted or still "
                                     "running); finish it with quadmc run STUDY.ini "
                                     "--resume --out " +
                                     resume_target(file)};
  }
  const std::vector<std::string> cols = resolve_columns(s, metrics);
  if (csv) {
    print_csv(s, cols);
  } else {
    print_header(s);
    if (!s.sweep_names.empty() && !metrics.empty()) {
      print_sweep_matrices(s, cols);
    } else {
      print_tables(s, cols, min_effect, holm == "study");
    }
  }
  const FileCriteria fc = evaluate_file_criteria(file, requirements);
  if (!fc.evaluated) {
    if (!fc.plan.config.criteria.empty() || !junit.empty())
      std::fprintf(
          stderr,
          "quadmc summarize: '%s' is one shard: its criteria are evaluated on the "
          "merged file (quadmc merge)\n",
          file.c_str());
    return kExitOk;
  }
  if (!fc.results.empty() && !csv) std::printf("\n");
  if (!csv) {
    report_criteria(fc.results, fc.plan, junit, true, "summarize");
  } else if (!junit.empty()) {  // the CSV stays one table; the criteria go to the file
    write_junit(junit, fc.plan.config.study.name, fc.results);
  }
  return count_failed(fc.results) > 0 ? kExitCriteria : kExitOk;
}

}  // namespace quadmc::cli
