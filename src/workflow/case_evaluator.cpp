#include "quadmc/workflow/case_evaluator.hpp"

#include <cmath>
#include <exception>

#include "quadmc/study/config_file.hpp"
#include "quadmc/study/parameters.hpp"
#include "quadmc/sim/status.hpp"
#include "quadmc/study/runner.hpp"

namespace quadmc {

StudyPlan load_search_plan(const std::string& config, const std::vector<std::string>& sets,
                           const std::string& command) {
  StudyPlan plan;
  try {
    plan = make_plan(load_config(config, sets));
  } catch (const ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  if (plan.sweep.active())
    throw ConfigError(command + " searches at one scenario: remove the [sweep] section from '" +
                      config + "'");
  if (plan.design)
    throw ConfigError(command + " draws from the [sample] distributions: remove the design "
                      "file from '" + config + "'");
  if (plan.drawn_dims() == 0)
    throw ConfigError("'" + config + "' samples nothing: " + command +
                      " needs a [sample] section with at least one distribution");
  return plan;
}

Scenario scenario_at(const StudyPlan& plan, const double* u) {
  const Scenario& base = plan.config.scenario;
  Scenario sc = base;
  for (std::size_t j = 0; j < plan.drawn_dims(); ++j) {
    const SampledParam& sp = plan.params[j];
    set_param_value(sc, sp.ref, sp.element,
                    sp.dist.sample(u[j], get_param(base, sp.ref, sp.element)));
  }
  sc.noise_seed = 0;
  return sc;
}

std::vector<std::string> point_settings(const StudyPlan& plan, const double* u) {
  const Scenario sc = scenario_at(plan, u);
  std::vector<std::string> out;
  for (std::size_t j = 0; j < plan.drawn_dims(); ++j) {
    const SampledParam& sp = plan.params[j];
    out.push_back(sp.name + "=" + format_real(get_param(sc, sp.ref, sp.element)));
  }
  return out;
}

bool evaluate_cases(const StudyPlan& plan, std::size_t v, const double* u,
                    const std::uint64_t* seeds, std::size_t n, int threads,
                    const std::atomic<bool>& stop, const CaseScore& score, double* out) {
  const std::size_t d = plan.drawn_dims();
  const Variant& variant = plan.variants[v];
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (std::size_t k = 0; k < n; ++k) {
    if (stop.load(std::memory_order_relaxed)) {
      out[k] = NAN;
      continue;
    }
    try {
      Scenario sc = scenario_at(plan, u + k * d);
      sc.noise_seed = seeds[k];
      const SimulationResult r = simulate_sampled(sc, variant, nullptr);
      out[k] = score(sc, r);
    } catch (...) {
      // An error inside the case is a run with status error, scored as any other (a
      // failure: the worst value of a metric, +infinity of the failure score).
      SimulationResult r;
      r.status = Status::kError;
      r.metrics.fill(NAN);
      out[k] = score(plan.config.scenario, r);
    }
  }
  return !stop.load();
}

void on_root(CaseDistributor* dist, const std::function<void()>& f) {
  std::exception_ptr e;
  if (!dist || dist->root()) {
    try {
      f();
    } catch (...) {
      e = std::current_exception();
    }
  }
  if (dist && !dist->agree(!e)) {
    if (e) std::rethrow_exception(e);
    throw ConfigError("");
  }
  if (e) std::rethrow_exception(e);
}

bool evaluate_distributed(CaseDistributor* dist, const StudyPlan& plan, std::size_t v,
                          const double* u, const std::uint64_t* seeds, std::size_t n,
                          int threads, const std::atomic<bool>& stop, const CaseScore& score,
                          double* out) {
  if (!dist) return evaluate_cases(plan, v, u, seeds, n, threads, stop, score, out);
  const auto [lo, hi] = dist->share(n);
  const std::size_t d = plan.drawn_dims();
  const bool ok = evaluate_cases(plan, v, u + lo * d, seeds + lo, hi - lo, threads, stop,
                                 score, out + lo);
  return !dist->gather(out, n, !ok);
}

}  // namespace quadmc
