// quadmc diff: the same study from two builds (or gain sets), sample by sample; exit 5
// when something got worse (workflow/study_diff.hpp does the work).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "cli_args.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "io/damage_probe.hpp"
#include "io/h5.hpp"
#include "quadmc/workflow/criteria_report.hpp"
#include "quadmc/workflow/output_file.hpp"
#include "quadmc/workflow/study_diff.hpp"
#include "quadmc/workflow/text_table.hpp"

namespace quadmc::cli {

namespace {}  // namespace

int cmd_diff(int argc, char** argv) {
  po::options_description desc(
      "usage: quadmc diff OLD.h5 NEW.h5 [--metric M]... [--alpha A] [--tolerance T]\n"
      "                   [--allow-config-change] [--junit FILE]\n"
      "\nCompares two complete runs of the same study on the same sampled cases: per "
      "variant\nthe failure-rate change NEW - OLD (paired McNemar-Wald 95% interval, "
      "exact McNemar p)\nand per metric the median paired difference NEW - OLD over "
      "samples where both are ok\n(bootstrap 95% CI, Wilcoxon p). A change is flagged "
      "when its interval lies beyond\nthe tolerance on the worse side and p < alpha; any "
      "flag exits 5.\n\noptions");
  DiffRequest rq;
  std::string junit;
  desc.add_options()("help,h", "show this help")(
      "metric,m", po::value(&rq.metrics)->composing(),
      "metric to compare (repeatable; default pos_rms and pos_tail_max)")(
      "alpha", po::value(&rq.alpha)->default_value(0.05, "0.05"),
      "significance level of the tests")(
      "tolerance", po::value(&rq.tolerance)->default_value(0.0, "0"),
      "allowed worsening: a fraction of |median OLD| for metrics, absolute for failure "
      "rates")("allow-config-change", po::bool_switch(&rq.allow_config_change),
               "compare studies whose configs differ (same samples, seed, sampler)")(
      "junit", po::value(&junit), "write one test case per compared quantity to FILE");
  po::options_description hidden;
  std::vector<std::string> files;
  hidden.add_options()("files", po::value(&files)->composing());
  po::variables_map vm;
  if (!parse_args(argc, argv, desc, hidden, {{"files", 2}}, "diff", vm)) return kExitOk;
  if (files.size() != 2) throw CliError{kExitInvalid, "OLD.h5 and NEW.h5 are required"};
  rq.old_path = files[0];
  rq.new_path = files[1];
  check_output_apart("--junit", junit, {{"OLD", rq.old_path}, {"NEW", rq.new_path}});
  for (const auto& f : files)
    if (std::filesystem::exists(f)) probe_readable(f);  // damaged: exit 2 (issue 38.9)
  DiffReport rep;
  try {
    rep = diff_studies(rq);
  } catch (const h5::Error& e) {
    // An unreadable OLD or NEW is bad input, exit 2 as in summarize and export (38.18).
    throw CliError{kExitInvalid, e.what()};
  }
  if (!rep.config_note.empty())
    std::printf("configs differ (old vs new): %s\n", rep.config_note.c_str());
  std::vector<std::vector<std::string>> rows{
      {"", "variant", "quantity", "n", "old", "new", "change NEW-OLD [95% CI]", "p"}};
  std::vector<CriterionResult> as_tests;
  for (const DiffRow& r : rep.rows) {
    const std::string where = r.point ? " @ point " + std::to_string(r.point) : "";
    // A median of no ok sample is "-".
    const auto value = [](double x) { return std::isnan(x) ? std::string("-") : format_g4(x); };
    if (r.n == 0) {  // no pairs (no ok sample on one side): nothing to compare
      rows.push_back({"n/a", r.variant, r.quantity + where, "0", value(r.old_value),
                      value(r.new_value), "n/a", ""});
    } else {
      rows.push_back({r.flagged ? "WORSE" : (r.improved ? "better" : "ok"), r.variant,
                      r.quantity + where, std::to_string(r.n), value(r.old_value),
                      value(r.new_value),
                      format_g4(r.change) + " [" + format_g4(r.ci_lo) + ", " +
                          format_g4(r.ci_hi) + "]",
                      format_g4(r.p)});
    }
    as_tests.push_back({r.variant, r.quantity + " not worse than OLD" + where, 0,
                        r.change, r.ci_lo, r.ci_hi, r.n, !r.flagged});
  }
  std::printf("%s", text_table(rows).c_str());
  std::printf("%zu of %zu compared quantities worse (alpha %s, tolerance %s)\n",
              rep.flagged(), rep.rows.size(), format_g4(rq.alpha).c_str(),
              format_g4(rq.tolerance).c_str());
  if (!junit.empty()) write_junit(junit, rep.study + ".diff", as_tests);
  return rep.flagged() > 0 ? kExitCriteria : kExitOk;
}

}  // namespace quadmc::cli
