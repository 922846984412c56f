#include "quadmc/workflow/worst_session.hpp"

#include <omp.h>

#include <cmath>
#include <cstdio>

#include "io/h5.hpp"
#include "quadmc/sim/plant_info.hpp"
#include "quadmc/study/parameters.hpp"
#include "quadmc/sim/status.hpp"
#include "quadmc/study/runner.hpp"
#include "quadmc/study/study_summary.hpp"
#include "quadmc/workflow/case_evaluator.hpp"
#include "quadmc/workflow/errors.hpp"
#include "quadmc/workflow/text_table.hpp"

namespace quadmc {

namespace {

// Phi(-3): the box of an unbounded (normal, lognormal) dimension is its central 99.73 %.
constexpr double kUnboundedTail = 0.0013498980316300946;

bool unbounded(const Distribution& d) {
  return d.kind == DistKind::kNormal || d.kind == DistKind::kLogNormal;
}

}  // namespace

WorstSession::WorstSession(const WorstRequest& rq)
    : request_(rq), output_(rq.out, rq.force, rq.resume, rq.config, rq.command_line) {
  if (rq.metric.empty())
    throw ConfigError("--metric M is required ('failure' or a metric such as pos_rms)");
  const long budget = rq.budget.value_or(200);
  if (budget < 2 || budget > 100'000'000)
    throw ConfigError("--budget " + std::to_string(budget) + " must be in [2, 100000000]");
  if (rq.population && (*rq.population < 2 || *rq.population > budget))
    throw ConfigError("--population " + std::to_string(*rq.population) +
                      " must be in [2, --budget " + std::to_string(budget) + "]");
  if (rq.threads < 0 || rq.threads > 1024)
    throw ConfigError("--threads " + std::to_string(rq.threads) + " must be in [1, 1024]");
  threads_ = rq.threads > 0 ? rq.threads : omp_get_num_procs();
  plan_ = load_search_plan(rq.config, rq.sets, "quadmc worst");
  const PlantKind plant = plan_.config.scenario.plant;
  if (rq.metric == "failure") {
    (void)parse_rare_event("failure", plant);  // refuses a plant without a failure score
    failure_ = true;
    objective_ = "the failure score max(pos_max / fail.position_m, 1 - r33_min), to the "
                 "first failure (score >= 1)";
  } else {
    std::string unknown;
    if (!find_summary_column(plant, rq.metric, column_, &unknown))
      throw ConfigError("--metric " + unknown.replace(unknown.find(" is not a metric"), 16,
                                                      " is neither 'failure' nor a metric"));
    higher_better_ = metric_info(column_.metric).direction == MetricDirection::kHigher;
    objective_ = std::string(higher_better_ ? "-" : "") + column_.name + " (" +
                 (higher_better_ ? "higher" : "lower") +
                 " is better; a failed run is the worst value)";
  }
  params_.budget = static_cast<std::uint64_t>(budget);
  params_.population = rq.population ? static_cast<int>(*rq.population) : 0;
  params_.seed = rq.seed.value_or(plan_.seed);
  if (failure_) params_.target = 1.0;
  for (std::size_t j = 0; j < plan_.drawn_dims(); ++j) {
    const bool u = unbounded(plan_.params[j].dist);
    lo_.push_back(u ? kUnboundedTail : 0.0);
    hi_.push_back(u ? 1.0 - kUnboundedTail : 1.0);
  }
  warnings_ = plan_.warnings;
  if (plan_.sampler_kind != SamplerKind::kRandom)
    warnings_.push_back(std::string("study.sampler = ") + sampler_name(plan_.sampler_kind) +
                        " is not used: the search chooses its own points");
}

void WorstSession::check_output() { output_.check(plan_, "worst"); }

double WorstSession::objective_of(const Scenario& sc, const SimulationResult& r) const {
  if (failure_) return failure_score(sc, r);
  RareEvent e;
  e.failure = false;
  e.column = column_;
  e.op = higher_better_ ? "<" : ">";
  return rare_severity(e, sc, r);
}

std::string WorstSession::fingerprint() const {
  return "quadmc worst\nmetric = " + (failure_ ? std::string("failure") : column_.name) +
         "\nbudget = " + std::to_string(params_.budget) +
         "\npopulation = " + std::to_string(params_.population) +
         "\nsigma0 = " + format_real(params_.sigma0) +
         "\nseed = " + std::to_string(params_.seed) + "\n" + plan_.config.resolved_ini();
}

std::vector<WorstResult> WorstSession::run() {
  const std::size_t d = plan_.drawn_dims();
  std::vector<WorstResult> results;
  std::map<std::string, std::vector<double>> journal;
  on_root(dist_, [&] { journal = output_.begin(fingerprint()); });
  if (dist_)
    for (const Variant& v : plan_.variants) dist_->broadcast(journal[v.name]);
  for (std::size_t v = 0; v < plan_.variants.size(); ++v) {
    WorstResult res;
    res.variant = plan_.variants[v].name;
    JournalReplay replay(output_, res.variant, std::move(journal[res.variant]));
    std::vector<double> u;
    std::vector<std::uint64_t> seeds;
    auto to_unit = [&](const double* b, std::size_t n) {
      u.resize(n * d);
      for (std::size_t k = 0; k < n; ++k)
        for (std::size_t j = 0; j < d; ++j)
          u[k * d + j] = lo_[j] + (hi_[j] - lo_[j]) * b[k * d + j];
    };
    res.search = cma_maximize(
        static_cast<int>(d), params_, [&](const double* b, std::size_t n, double* f) {
          if (!replay.replay(n, f)) {
            if (request_.stop_after && simulations_ >= request_.stop_after) stop_ = true;
            to_unit(b, n);
            seeds.assign(n, 0);  // the nominal run's realisation (see the header)
            const CaseScore score = [this](const Scenario& sc, const SimulationResult& r) {
              return objective_of(sc, r);
            };
            if (!evaluate_distributed(dist_, plan_, v, u.data(), seeds.data(), n, threads_,
                                      stop_, score, f))
              throw Interrupted(interrupted_message(simulations_, output_.path()));
            on_root(dist_, [&] { replay.record(f, n); });
          }
          simulations_ += n;
          if (on_progress_) {
            double best = -INFINITY;
            for (std::size_t k = 0; k < n; ++k) best = std::fmax(best, f[k]);
            on_progress_(res.variant, simulations_, best);
          }
        });
    to_unit(res.search.best_point.data(), 1);
    res.best_unit = u;
    res.settings = point_settings(plan_, u.data());
    // The worst case once more, as `quadmc simulate` runs it: its status and metric.
    Scenario sc = scenario_at(plan_, u.data());
    const SimulationResult r = simulate_sampled(sc, plan_.variants[v], nullptr);
    res.status = status_name(r.status);
    res.metric_value =
        failure_ ? failure_score(sc, r)
                 : (r.status == Status::kOk ? r.metrics[static_cast<std::size_t>(column_.slot)]
                                            : NAN);
    std::string cmd = "quadmc simulate " + shell_quoted(request_.config) + " --variant " +
                      shell_quoted(res.variant);
    for (const std::string& s : request_.sets) cmd += " --set " + shell_quoted(s);
    for (const std::string& s : res.settings) cmd += " --set " + shell_quoted(s);
    res.replay = cmd + " --out " + shell_quoted(plan_.config.study.name + "_worst_" +
                                                res.variant + ".h5");
    results.push_back(std::move(res));
  }
  return results;
}

WorstSummary WorstSession::summary(const std::vector<WorstResult>& results) const {
  WorstSummary w;
  w.study_name = plan_.config.study.name;
  w.objective = objective_;
  w.metric = failure_ ? std::string("failure") : column_.name;
  w.budget = params_.budget;
  w.seed = params_.seed;
  for (const WorstResult& r : results)
    w.rows.push_back({r.variant, r.status, r.search.stop, r.replay, r.metric_value,
                      r.search.best_evaluation, r.search.evaluations, r.settings});
  return w;
}

std::string worst_report(const WorstSummary& s) {
  std::string out = "worst case of " + s.objective + " by CMA-ES over the [sample] box (" +
                    std::to_string(s.budget) + " simulations at most per variant, seed " +
                    std::to_string(s.seed) + ")\n";
  const bool failure = s.metric == "failure";
  std::vector<std::vector<std::string>> rows{
      {"variant", failure ? "failure score" : s.metric, "status", "found at", "sims", "stop"}};
  for (const auto& r : s.rows)
    rows.push_back({r.variant,
                    !failure && r.status != "ok" ? std::string("(failed)")
                                                 : format_g4(r.metric_value),
                    r.status, std::to_string(r.found_at), std::to_string(r.evaluations),
                    r.stop});
  out += text_table(rows, {false, true, false, true, true, false});
  for (const auto& r : s.rows) {
    out += r.variant + ":";
    for (const std::string& x : r.settings) out += " " + x;
    out += "\n  replay: " + r.replay + "\n";
  }
  return out;
}

bool is_worst_file(const std::string& path) {
  return is_search_file(path, "objective", "worst");
}

WorstSummary read_worst_file(const std::string& path) {
  h5::File f = h5::File::open(path, false);
  const H5::Group root = f.root();
  if (!h5::has_attr(root, "objective") || !h5::exists(root, "worst"))
    throw h5::Error("'" + path + "' is not a file of quadmc worst");
  WorstSummary w;
  w.study_name = h5::get_attr_string(root, "study_name");
  w.objective = h5::get_attr_string(root, "objective");
  w.metric = h5::get_attr_string(root, "metric");
  w.budget = h5::get_attr_uint64(root, "budget");
  w.seed = h5::get_attr_uint64(root, "seed");
  for (const std::string& v : split_list(h5::get_attr_string(root, "variants"))) {
    const H5::Group g = root.openGroup("worst/" + v);
    WorstSummary::Row r;
    r.variant = v;
    r.status = h5::get_attr_string(g, "status");
    r.stop = h5::get_attr_string(g, "stop");
    r.replay = h5::get_attr_string(g, "replay");
    r.metric_value = h5::get_attr_double(g, "metric_value");
    r.found_at = h5::get_attr_uint64(g, "found_at");
    r.evaluations = h5::get_attr_uint64(g, "evaluations");
    r.settings = h5::get_attr_strings(g, "settings");
    w.rows.push_back(std::move(r));
  }
  return w;
}

void WorstSession::write(const std::vector<WorstResult>& results) {
  output_.write(plan_, params_.seed, simulations_, [&](H5::Group& root) {
    h5::set_attr(root, "objective", objective_);
    h5::set_attr(root, "metric", failure_ ? std::string("failure") : column_.name);
    h5::set_attr(root, "budget", params_.budget);
    h5::set_attr(root, "population", static_cast<std::uint64_t>(params_.population));
    h5::set_attr(root, "sigma0", params_.sigma0);
    const std::size_t d = plan_.drawn_dims();
    for (const WorstResult& r : results) {
      const CmaResult& s = r.search;
      H5::Group g = h5::ensure_group(root, "worst/" + r.variant);
      h5::set_attr(g, "objective_value", s.best_value);
      h5::set_attr(g, "metric_value", r.metric_value);
      h5::set_attr(g, "status", r.status);
      h5::set_attr(g, "found_at", s.best_evaluation);
      h5::set_attr(g, "evaluations", s.evaluations);
      h5::set_attr(g, "stop", s.stop);
      h5::set_attr(g, "replay", r.replay);
      h5::set_attr(g, "settings", r.settings);
      h5::write_doubles(g, "objective", s.values);
      h5::write_doubles(g, "best_so_far", s.best_so_far);
      // Every evaluated point in parameter values (E x d).
      std::vector<double> values(s.points.size()), unit(d);
      for (std::size_t k = 0; k < s.evaluations; ++k) {
        for (std::size_t j = 0; j < d; ++j)
          unit[j] = lo_[j] + (hi_[j] - lo_[j]) * s.points[k * d + j];
        const Scenario sc = scenario_at(plan_, unit.data());
        for (std::size_t j = 0; j < d; ++j)
          values[k * d + j] = get_param(sc, plan_.params[j].ref, plan_.params[j].element);
      }
      h5::write_doubles(g, "points", values.data(), s.evaluations, d);
    }
  });
}

}  // namespace quadmc
