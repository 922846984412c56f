#include "quadmc/workflow/rare_session.hpp"

#include <omp.h>

#include <cmath>
#include <cstdio>

#include "io/h5.hpp"
#include "quadmc/workflow/case_evaluator.hpp"
#include "quadmc/workflow/errors.hpp"
#include "quadmc/workflow/output_file.hpp"
#include "quadmc/study/parameters.hpp"
#include "quadmc/workflow/margin_session.hpp"
#include "quadmc/workflow/text_table.hpp"

namespace quadmc {

double standard_normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

std::uint64_t rare_point_seed(std::uint64_t seed, const double* z, std::size_t d) {
  std::uint64_t h = splitmix_mix(seed ^ 0x7a3e5eedULL);
  for (std::size_t j = 0; j < d; ++j) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, z + j, sizeof bits);
    h = splitmix_mix(h ^ bits);
  }
  return h;
}

RareSession::RareSession(const RareRequest& rq)
    : request_(rq), output_(rq.out, rq.force, rq.resume, rq.config, rq.command_line) {
  if (rq.event.empty()) throw ConfigError("--event EXPR is required ('failure', 'pos_rms > 0.5')");
  const long n = rq.samples_per_level.value_or(1000);
  if (n < 10 || n > 10'000'000)
    throw ConfigError("--samples-per-level " + std::to_string(n) +
                      " must be in [10, 10000000]");
  if (!(rq.level_probability > 0.0 && rq.level_probability <= 0.5))
    throw ConfigError("--level-probability " + format_g4(rq.level_probability) +
                      " must be in (0, 0.5]");
  const double nc = rq.level_probability * static_cast<double>(n);
  if (std::fabs(nc - std::round(nc)) > 1e-9 || std::round(nc) < 1.0)
    throw ConfigError("--level-probability " + format_g4(rq.level_probability) +
                      " times --samples-per-level " + std::to_string(n) +
                      " must be a whole number of chains >= 1");
  if (rq.threads < 0 || rq.threads > 1024)
    throw ConfigError("--threads " + std::to_string(rq.threads) + " must be in [1, 1024]");
  threads_ = rq.threads > 0 ? rq.threads : omp_get_num_procs();
  params_.samples_per_level = static_cast<std::uint64_t>(n);
  params_.level_probability = rq.level_probability;
  const std::uint64_t per_level =
      static_cast<std::uint64_t>(n) - static_cast<std::uint64_t>(std::llround(nc));
  if (rq.budget) {
    if (*rq.budget < n)
      throw ConfigError("--budget " + std::to_string(*rq.budget) +
                        " is below one level (--samples-per-level " + std::to_string(n) +
                        " simulations per variant)");
    params_.max_levels = static_cast<int>(std::min<std::uint64_t>(
        30, 1 + (static_cast<std::uint64_t>(*rq.budget) - static_cast<std::uint64_t>(n)) /
                    per_level));
  }
  plan_ = load_search_plan(rq.config, rq.sets, "quadmc rare");
  event_ = parse_rare_event(rq.event, plan_.config.scenario.plant);
  params_.seed = plan_.seed;
  try {
    params_.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  warnings_ = plan_.warnings;
  if (plan_.sampler_kind != SamplerKind::kRandom)
    warnings_.push_back(std::string("study.sampler = ") + sampler_name(plan_.sampler_kind) +
                        " is not used: subset simulation draws its own points");
  failure_definition_ = quadmc::failure_definition(plan_.config.scenario);
  if (event_.failure) {
    const FailureLimits& f = plan_.config.scenario.fail;
    warnings_.push_back(
        "the levels climb the failure score of the position" +
        std::string(f.overturn ? " and overturn checks" : " check") +
        "; a failure of the body-rate check (|w|_inf > " + format_g4(f.rate_rad_s) +
        " rad/s)" + (f.oscillation ? " or of the oscillation check" : "") +
        " counts when a level meets it but does not guide the levels, so where such "
        "failures come first P may be underestimated (a metric event on them, e.g. "
        "'r33_min < 0.2', is the alternative)");
  }
}

void RareSession::check_output() { output_.check(plan_, "rare"); }

void RareSession::evaluate(std::size_t v, const double* z, std::size_t n, double* severity) {
  const std::size_t d = plan_.drawn_dims();
  std::vector<double> u(n * d);
  std::vector<std::uint64_t> seeds(n);
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t j = 0; j < d; ++j) u[k * d + j] = standard_normal_cdf(z[k * d + j]);
    seeds[k] = rare_point_seed(plan_.seed, z + k * d, d);
  }
  const RareEvent& e = event_;
  const CaseScore score = [&e](const Scenario& sc, const SimulationResult& r) {
    return rare_severity(e, sc, r);
  };
  if (!evaluate_distributed(dist_, plan_, v, u.data(), seeds.data(), n, threads_, stop_,
                            score, severity))
    throw Interrupted(interrupted_message(simulations_, output_.path()));
  simulations_ += n;
}

std::string RareSession::fingerprint() const {
  return "quadmc rare\nevent = " + event_.text +
         "\nsamples_per_level = " + std::to_string(params_.samples_per_level) +
         "\nlevel_probability = " + format_real(params_.level_probability) +
         "\nmax_levels = " + std::to_string(params_.max_levels) +
         "\nseed = " + std::to_string(params_.seed) + "\n" + plan_.config.resolved_ini();
}

std::vector<RareResult> RareSession::run() {
  std::vector<RareResult> results;
  const int d = static_cast<int>(plan_.drawn_dims());
  std::map<std::string, std::vector<double>> journal;
  on_root(dist_, [&] { journal = output_.begin(fingerprint()); });
  if (dist_)
    for (const Variant& v : plan_.variants) dist_->broadcast(journal[v.name]);
  for (std::size_t v = 0; v < plan_.variants.size(); ++v) {
    std::uint64_t done = 0;
    RareResult r;
    r.variant = plan_.variants[v].name;
    JournalReplay replay(output_, r.variant, std::move(journal[r.variant]));
    r.estimate = subset_simulation(d, event_.threshold(), params_,
                                   [&](const double* z, std::size_t n, double* s) {
                                     if (!replay.replay(n, s)) {
                                       if (request_.stop_after &&
                                           simulations_ >= request_.stop_after)
                                         stop_ = true;
                                       evaluate(v, z, n, s);
                                       on_root(dist_, [&] { replay.record(s, n); });
                                     } else {
                                       simulations_ += n;
                                     }
                                     done += n;
                                     if (on_progress_) on_progress_(r.variant, done);
                                   });
    results.push_back(std::move(r));
  }
  const SubsetResult& ref = results[plan_.reference].estimate;
  for (RareResult& r : results) {
    const SubsetResult& e = r.estimate;
    if (!(ref.probability > 0.0)) continue;
    r.ratio = e.probability / ref.probability;
    const double s = std::sqrt(std::log1p(e.cov_max * e.cov_max) +
                               std::log1p(ref.cov_max * ref.cov_max));
    r.ratio_lo = r.ratio * std::exp(-1.96 * s);
    r.ratio_hi = std::isfinite(s) ? r.ratio * std::exp(1.96 * s) : INFINITY;
    if (!(e.probability > 0.0)) r.ratio_lo = 0.0;  // no hit: at most its upper bound
    if (!(e.probability > 0.0))
      r.ratio_hi = e.ci_hi / ref.probability * std::exp(1.96 * std::sqrt(std::log1p(
                                                         ref.cov_max * ref.cov_max)));
    if (&r == &results[plan_.reference]) r.ratio_lo = r.ratio_hi = 1.0;
  }
  return results;
}

void RareSession::write(const std::vector<RareResult>& results) {
  output_.write(plan_, params_.seed, simulations_, [&](H5::Group& root) {
    h5::set_attr(root, "event", event_.text);
    h5::set_attr(root, "severity", event_.severity_name());
    h5::set_attr(root, "threshold", event_.threshold());
    h5::set_attr(root, "failure_definition", failure_definition_);
    h5::set_attr(root, "samples_per_level", params_.samples_per_level);
    h5::set_attr(root, "level_probability", params_.level_probability);
    h5::set_attr(root, "max_levels", static_cast<std::uint64_t>(params_.max_levels));
    h5::set_attr(root, "reference", plan_.variants[plan_.reference].name);
    for (const RareResult& r : results) {
      const SubsetResult& e = r.estimate;
      H5::Group g = h5::ensure_group(root, "rare/" + r.variant);
      h5::set_attr(g, "probability", e.probability);
      h5::set_attr(g, "cov", e.cov);
      h5::set_attr(g, "cov_max", e.cov_max);
      h5::set_attr(g, "ci_lo", e.ci_lo);
      h5::set_attr(g, "ci_hi", e.ci_hi);
      h5::set_attr(g, "evaluations", e.evaluations);
      h5::set_attr(g, "converged", static_cast<std::uint64_t>(e.converged ? 1 : 0));
      h5::set_attr(g, "note", e.note);
      h5::set_attr(g, "ratio_to_reference", r.ratio);
      h5::set_attr(g, "ratio_ci_lo", r.ratio_lo);
      h5::set_attr(g, "ratio_ci_hi", r.ratio_hi);
      std::vector<double> th, cp, gm, acc;
      std::vector<std::uint64_t> ev;
      for (const SubsetLevel& l : e.levels) {
        th.push_back(l.threshold);
        cp.push_back(l.conditional_probability);
        gm.push_back(l.gamma);
        acc.push_back(l.acceptance);
        ev.push_back(l.evaluations);
      }
      H5::Group lv = h5::ensure_group(g, "levels");
      h5::write_doubles(lv, "threshold", th);
      h5::write_doubles(lv, "conditional_probability", cp);
      h5::write_doubles(lv, "gamma", gm);
      h5::write_doubles(lv, "acceptance", acc);
      h5::write_uint64(lv, "evaluations", ev);
    }
  });
}

RareSummary RareSession::summary(std::vector<RareResult> results) const {
  RareSummary s;
  s.study_name = plan_.config.study.name;
  s.event = event_.text;
  s.failure = event_.failure;
  s.failure_definition = failure_definition_;
  s.reference = plan_.variants[plan_.reference].name;
  s.params = params_;
  s.simulations = simulations_;
  s.results = std::move(results);
  return s;
}

namespace {

std::string interval(double lo, double hi) {
  std::string s = "[";  // appended piecewise: GCC 12 warns (-Wrestrict) on "[" + s
  s += format_g4(lo) + ", " + format_g4(hi) + "]";
  return s;
}

}  // namespace

std::string rare_report(const RareSummary& s) {
  const SubsetParams& p = s.params;
  std::string out = "P(" + s.event + ") by subset simulation (" +
                    std::to_string(p.samples_per_level) +
                    " simulations per level, level probability " +
                    format_g4(p.level_probability) + ", seed " + std::to_string(p.seed) +
                    ")\n";
  if (s.failure) out += "failure = " + s.failure_definition + "\n";
  std::vector<std::vector<std::string>> rows{{"variant", "P", "95% CI", "CoV (bound)",
                                              "levels", "sims",
                                              "ratio to " + s.reference + " [95% CI]"}};
  for (const RareResult& r : s.results) {
    const SubsetResult& e = r.estimate;
    rows.push_back({r.variant, format_g4(e.probability), interval(e.ci_lo, e.ci_hi),
                    format_g4(e.cov) + " (" + format_g4(e.cov_max) + ")",
                    std::to_string(e.levels.size()), std::to_string(e.evaluations),
                    std::isnan(r.ratio) ? std::string("-")
                                        : format_g4(r.ratio) + " " +
                                              interval(r.ratio_lo, r.ratio_hi)});
  }
  out += text_table(rows, {false, true, false, false, true, true, false});
  for (const RareResult& r : s.results)
    if (!r.estimate.converged)
      out += "note: " + r.variant + " did not reach the event's threshold: " +
             r.estimate.note + "\n";
  return out;
}

bool is_rare_file(const std::string& path) { return is_search_file(path, "event", "rare"); }

RareSummary read_rare_file(const std::string& path) {
  h5::File f = h5::File::open(path, false);
  const H5::Group root = f.root();
  if (!h5::has_attr(root, "event") || !h5::exists(root, "rare"))
    throw h5::Error("'" + path + "' is not a file of quadmc rare");
  RareSummary s;
  s.study_name = h5::get_attr_string(root, "study_name");
  s.event = h5::get_attr_string(root, "event");
  s.failure = s.event == "failure";
  s.failure_definition = h5::get_attr_string(root, "failure_definition");
  s.reference = h5::get_attr_string(root, "reference");
  s.params.samples_per_level = h5::get_attr_uint64(root, "samples_per_level");
  s.params.level_probability = h5::get_attr_double(root, "level_probability");
  s.params.max_levels = static_cast<int>(h5::get_attr_uint64(root, "max_levels"));
  s.params.seed = h5::get_attr_uint64(root, "seed");
  s.simulations = h5::get_attr_uint64(root, "simulations");
  for (const std::string& v : split_list(h5::get_attr_string(root, "variants"))) {
    const H5::Group g = root.openGroup("rare/" + v);
    RareResult r;
    r.variant = v;
    SubsetResult& e = r.estimate;
    e.probability = h5::get_attr_double(g, "probability");
    e.cov = h5::get_attr_double(g, "cov");
    e.cov_max = h5::get_attr_double(g, "cov_max");
    e.ci_lo = h5::get_attr_double(g, "ci_lo");
    e.ci_hi = h5::get_attr_double(g, "ci_hi");
    e.evaluations = h5::get_attr_uint64(g, "evaluations");
    e.converged = h5::get_attr_uint64(g, "converged") != 0;
    e.note = h5::get_attr_string(g, "note");
    r.ratio = h5::get_attr_double(g, "ratio_to_reference");
    r.ratio_lo = h5::get_attr_double(g, "ratio_ci_lo");
    r.ratio_hi = h5::get_attr_double(g, "ratio_ci_hi");
    const H5::Group lv = g.openGroup("levels");
    const auto th = h5::read_doubles(lv, "threshold");
    const auto cp = h5::read_doubles(lv, "conditional_probability");
    const auto gm = h5::read_doubles(lv, "gamma");
    const auto ac = h5::read_doubles(lv, "acceptance");
    const auto ev = h5::read_uint64(lv, "evaluations");
    if (cp.size() != th.size() || gm.size() != th.size() || ac.size() != th.size() ||
        ev.size() != th.size())
      throw h5::Error("'" + path + "': the level datasets of " + v + " differ in length");
    for (std::size_t l = 0; l < th.size(); ++l)
      e.levels.push_back({th[l], cp[l], gm[l], ev[l], ac[l]});
    s.results.push_back(std::move(r));
  }
  return s;
}

}  // namespace quadmc
