#include "quadmc/workflow/margin_session.hpp"

#include <omp.h>

#include <cstdio>

#include "io/h5.hpp"
#include "io/provenance_attrs.hpp"
#include "quadmc/study/config_file.hpp"
#include "quadmc/study/runner.hpp"
#include "quadmc/study/study_summary.hpp"
#include "quadmc/workflow/errors.hpp"
#include "quadmc/workflow/output_file.hpp"
#include "quadmc/workflow/text_table.hpp"

namespace quadmc {

namespace {

// Sets every element the key addresses (one element, or all three of a list key).
void set_all(Scenario& sc, const ParamRef& ref, double x) {
  if (ref.element >= 0 || ref.def->kind == ParamKind::kReal) {
    set_param_value(sc, ref, std::max(ref.element, 0), x);
  } else {
    for (int e = 0; e < 3; ++e) set_param_value(sc, ref, e, x);
  }
}

// Whether the config (file or --set) gives `key` itself.
bool sets_key(const Config& cfg, const std::string& key) {
  for (const auto& [ref, origin] : cfg.explicit_params)
    if (ref.def->key() == key) return true;
  return false;
}

// The config of a margin search: a margin is a stability margin, so a quadrotor config
// that does not set fail.oscillation gets the sustained-oscillation check on, unless its
// runs are shorter than the check's window (then `note` says why it stays off).
Config margin_config(const MarginRequest& rq, std::vector<std::string> sets,
                     bool& defaulted, std::string& note) {
  Config cfg = load_config(rq.config, sets);
  defaulted = cfg.scenario.plant == PlantKind::kQuadrotor &&
              !sets_key(cfg, "fail.oscillation");
  if (defaulted && !sets_key(cfg, "fail.oscillation_window_s") &&
      cfg.scenario.fail.oscillation_window_s > cfg.scenario.sim.duration_s) {
    defaulted = false;
    note = "the oscillation check stays off: the runs (scenario.duration_s = " +
           format_g4(cfg.scenario.sim.duration_s) +
           ") are shorter than its window fail.oscillation_window_s = " +
           format_g4(cfg.scenario.fail.oscillation_window_s) +
           "; this is a divergence margin (set fail.oscillation = true with a shorter "
           "window for a stability margin)";
  }
  if (!defaulted) return cfg;
  sets.push_back("fail.oscillation=true");  // neither the file nor --set gives it
  try {
    return load_config(rq.config, sets);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string(e.what()) +
                      " (quadmc margin turns fail.oscillation on unless the config sets "
                      "it: set fail.oscillation = false, or a window within the run)");
  }
}

}  // namespace

std::string failure_definition(const Scenario& sc) {
  const FailureLimits& f = sc.fail;
  std::string d;
  if (sc.plant == PlantKind::kAttitude) {
    d = "diverged (|w|_inf > " + format_g4(f.rate_rad_s) + " rad/s)";
  } else if (sc.plant == PlantKind::kQuadrotor) {
    d = "diverged (|e_p| > " + format_g4(f.position_m) + " m or |w|_inf > " +
        format_g4(f.rate_rad_s) + " rad/s)";
  } else {
    d = "diverged (|x| > " + format_g4(f.position_m) + ")";
  }
  if (f.overturn && (sc.plant == PlantKind::kQuadrotor || sc.plant == PlantKind::kAttitude))
    d += " | overturned (R33 <= 0)";
  d += " | singular | nonfinite | error";
  if (f.oscillation)
    d += " | oscillating (RMS |w| > " + format_g4(f.oscillation_rate_rad_s) +
         " rad/s over the last " + format_g4(f.oscillation_window_s) + " s)";
  return d;
}

MarginSession::MarginSession(const MarginRequest& rq) : request_(rq) {
  const std::string& key = rq.parameter;
  if (key.empty()) throw ConfigError("--parameter KEY is required");
  if (rq.range.empty()) throw ConfigError("--range LO,HI is required");
  if (rq.criterion.empty()) throw ConfigError("--criterion EXPR is required");
  std::vector<std::string> sets = rq.sets;
  if (rq.samples) {
    if (*rq.samples < 1)
      throw ConfigError("--samples " + std::to_string(*rq.samples) + " must be >= 1");
    sets.push_back("study.samples=" + std::to_string(*rq.samples));
  }
  if (rq.threads < 0 || rq.threads > 1024)
    throw ConfigError("--threads " + std::to_string(rq.threads) +
                      " must be in [1, 1024]");
  threads_ = rq.threads > 0 ? rq.threads : omp_get_num_procs();
  try {
    std::string note;
    plan_ = make_plan(margin_config(rq, sets, oscillation_defaulted_, note));
    if (!note.empty()) plan_.warnings.push_back(note);
    failure_definition_ = quadmc::failure_definition(plan_.config.scenario);
    if (plan_.sweep.active()) {
      throw ConfigError(
          "margin varies --parameter itself: remove the [sweep] section from '" +
          rq.config + "'");
    }
    const auto r = find_param(key);
    if (!r) {
      throw ConfigError("--parameter '" + key + "' is not a config key" +
                        did_you_mean(suggest_keys(key, all_param_spellings())));
    }
    if (!r->def->numeric()) throw ConfigError("--parameter '" + key + "' is not numeric");
    param_ = *r;
    const auto parts = split_list(rq.range);
    if (parts.size() != 2) throw ConfigError("--range '" + rq.range + "' must be LO,HI");
    lo_ = parse_real("--range", parts[0]);
    hi_ = parse_real("--range", parts[1]);
    if (!(lo_ < hi_))
      throw ConfigError("--range '" + rq.range + "': LO must be below HI");
    if (rq.tol && !(*rq.tol > 0.0))
      throw ConfigError("--tol " + format_g4(*rq.tol) + " must be > 0");
    tol_ = rq.tol ? *rq.tol : (hi_ - lo_) / 64.0;
    const double floor = (hi_ - lo_) * kMarginTolFloor;
    if (tol_ < floor) {
      plan_.warnings.push_back("--tol " + format_g4(tol_) + " is below " +
                               format_g4(kMarginTolFloor) + " of the range; using " +
                               format_g4(floor));
      tol_ = floor;
    }
    criterion_ = parse_criterion(rq.criterion, plan_.config.scenario.plant);
    for (const SampledParam& sp : plan_.params) {
      if (params_overlap(*sp.ref.def,
                         sp.ref.def->kind == ParamKind::kReal ? -1 : sp.element,
                         *param_.def, param_.element) &&
          !sp.dist.is_scale()) {
        if (sp.from_design())
          throw ConfigError("column '" + plan_.design->columns[sp.design_column].key +
                            "' of design file '" + plan_.design->path +
                            "' overrides --parameter " + key + "; remove the column");
        throw ConfigError("'sample." + sp.name + "' overrides --parameter " + key +
                          "; sample it only with a scale_* distribution");
      }
    }
    // Both range ends must give a valid scenario.
    for (double x : {lo_, hi_}) {
      Scenario sc = plan_.config.scenario;
      set_all(sc, param_, x);
      try {
        sc.validate();
      } catch (const std::invalid_argument& e) {
        throw ConfigError("--range end " + format_g4(x) + " for " + key +
                          " is invalid: " + e.what());
      }
    }
  } catch (const ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  out_ = rq.out;
}

void MarginSession::check_output() {
  if (out_.empty()) out_ = default_output_path(plan_.config.study.name + "_margin");
  check_output_apart("--out", out_, {{"the config file", request_.config}});
  if (file_exists(out_) && !request_.force)
    throw OutputError("'" + out_ + "' exists; use --force to overwrite");
  lock_ = std::make_unique<OutputLock>(partial_path(out_));
}

MarginSession::~MarginSession() {
  // An unfinished search leaves no file: it is rerun from the start.
  if (lock_) std::remove(partial_path(out_).c_str());
}

MarginEvaluation MarginSession::evaluate(const StudyPlan& one, double x) {
  StudyPlan ep = one;
  ep.sweep = SweepPlan{};
  ep.sweep.axes.push_back({param_, param_.name(), {x}});
  ep.sweep.points = {{x}};
  const SampleGenerator gen(ep);
  const std::uint64_t N = plan_.n_samples;
  StudyResults r;
  r.reset(1, N);
  RunnerOptions opt;
  opt.threads = threads_;
  opt.cancel = &stop_;
  if (!run_study(ep, gen, r, opt)) throw Interrupted("interrupted");
  simulations_ += r.simulations;
  MarginEvaluation e;
  e.value = x;
  const auto& vr = r.variants[0];
  e.statistic = criterion_statistic(criterion_, plan_.config.scenario.plant,
                                    vr.status.data(), vr.metrics.data(), N);
  e.holds = criterion_.holds(e.statistic);
  const FailureStats f = failure_stats(vr.status.data(), N);
  e.n_run = f.n_run;
  e.n_failed = f.n_failed();
  e.failure_ci = f.ci;
  return e;
}

std::vector<MarginResult> MarginSession::run() {
  std::vector<MarginResult> results;
  for (const Variant& v : plan_.variants) {
    StudyPlan one = plan_;
    one.variants = {v};
    one.reference = 0;
    one.config.study.traces = 0;
    results.push_back(bisect_margin(
        [&](double x) {
          const MarginEvaluation e = evaluate(one, x);
          if (on_evaluation_) on_evaluation_(v.name, e);
          return e;
        },
        lo_, hi_, tol_));
  }
  return results;
}

void MarginSession::write(const std::vector<MarginResult>& results) {
  try {
    const std::string tmp = partial_path(out_);
    {
      h5::File f = h5::File::create(tmp);
      H5::Group root = f.root();
      write_provenance(root,
                       Provenance{request_.command_line, plan_.config.resolved_ini()});
      h5::set_attr(root, "study_name", plan_.config.study.name);
      h5::set_attr(root, "parameter", param_.name());
      h5::set_attr(root, "range_lo", lo_);
      h5::set_attr(root, "range_hi", hi_);
      h5::set_attr(root, "tol", tol_);
      h5::set_attr(root, "max_evaluations",
                   static_cast<std::uint64_t>(kMarginMaxEvaluations));
      h5::set_attr(root, "criterion", criterion_.text);
      h5::set_attr(root, "failure_definition", failure_definition_);
      h5::set_attr(root, "oscillation_check_defaulted",
                   static_cast<std::uint64_t>(oscillation_defaulted_ ? 1 : 0));
      h5::set_attr(root, "n_samples", static_cast<std::uint64_t>(plan_.n_samples));
      h5::set_attr(root, "simulations", simulations_);
      std::string vn;
      for (const auto& v : plan_.variants) vn += (vn.empty() ? "" : ",") + v.name;
      h5::set_attr(root, "variants", vn);
      for (std::size_t v = 0; v < results.size(); ++v) {
        const MarginResult& m = results[v];
        const bool found = m.outcome == MarginResult::Outcome::kFound;
        H5::Group g = h5::ensure_group(root, "margin/" + plan_.variants[v].name);
        h5::set_attr(g, "outcome", std::string(m.outcome_name()));
        h5::set_attr(g, "margin", m.margin);
        h5::set_attr(g, "bracket_lo", found ? m.lo.value : NAN);
        h5::set_attr(g, "bracket_hi", found ? m.hi.value : NAN);
        h5::set_attr(g, "stopped_early", static_cast<std::uint64_t>(m.stopped_early));
        std::vector<double> val, stat, rate, clo, chi;
        std::vector<std::uint8_t> holds;
        std::vector<std::uint64_t> nrun;
        for (const auto& e : m.evaluations) {
          val.push_back(e.value);
          stat.push_back(e.statistic);
          holds.push_back(e.holds ? 1 : 0);
          rate.push_back(e.failure_rate());
          clo.push_back(e.failure_ci.lo);
          chi.push_back(e.failure_ci.hi);
          nrun.push_back(e.n_run);
        }
        h5::write_doubles(g, "value", val);
        h5::write_doubles(g, "statistic", stat);
        h5::write_uint8(g, "holds", holds);
        h5::write_doubles(g, "failure_rate", rate);
        h5::write_doubles(g, "failure_ci_lo", clo);
        h5::write_doubles(g, "failure_ci_hi", chi);
        h5::write_uint64(g, "n_run", nrun);
      }
      f.flush();
    }
    if (std::rename(tmp.c_str(), out_.c_str()) != 0)
      throw OutputError("cannot rename " + tmp);
    lock_.reset();  // committed
  } catch (const OutputError&) {
    throw;
  } catch (...) {
    throw OutputError(h5::current_exception_message());
  }
}

}  // namespace quadmc
