#include "quadmc/study/runner.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>

#include "quadmc/sim/simulate.hpp"

namespace quadmc {

void StudyResults::reset(std::size_t n_variants, std::uint64_t rows) {
  variants.assign(n_variants, VariantResults{});
  for (auto& v : variants) {
    v.status.assign(rows, static_cast<std::uint8_t>(Status::kNotRun));
    v.metrics.assign(rows * kMetricSlots, NAN);
    v.messages.assign(rows, std::string());
  }
}

SimulationResult simulate_sampled(const Scenario& sc, const Variant& v, Trace* trace) {
  try {
    sc.validate();
  } catch (const std::invalid_argument& e) {
    SimulationResult r;
    r.status = Status::kInvalid;  // a physically impossible case, not a failure
    r.message = std::string("sampled scenario invalid: ") + e.what();
    r.metrics.fill(NAN);
    return r;
  }
  return simulate(sc, v, trace);
}

SimulationResult run_sample(const SampleGenerator& gen, std::uint64_t i, std::uint64_t p,
                            const Variant& v, Trace* trace) {
  SimulationResult r;
  try {
    thread_local Scenario sc;  // reused: no allocation per sample
    gen.fill_scenario(i, p, sc);
    return simulate_sampled(sc, v, trace);
  } catch (const std::exception& e) {
    r.status = Status::kError;
    r.message = e.what();
  } catch (...) {
    r.status = Status::kError;
    r.message = "unknown exception";
  }
  r.metrics.fill(NAN);
  return r;
}

std::uint64_t run_block(const StudyPlan& plan, const SampleGenerator& gen,
                        std::uint64_t i0, std::uint64_t i1,
                        const std::vector<std::vector<std::uint8_t>>& todo, int threads,
                        const std::function<bool()>& cancelled,
                        const std::function<void(std::uint64_t)>& on_item,
                        BlockResults& out) {
  const std::uint64_t N = plan.n_samples, P = plan.n_points(), B = i1 - i0;
  const std::size_t V = plan.variants.size();
  const std::uint64_t n_traces = static_cast<std::uint64_t>(plan.config.study.traces);
  out.i0 = i0;
  out.i1 = i1;
  out.rows.reset(V, P * B);
  out.traces.clear();
  struct Item {
    std::uint64_t i, p, row;
    std::size_t v;
  };
  std::vector<Item> items;
  for (std::uint64_t p = 0; p < P; ++p)
    for (std::uint64_t i = i0; i < i1; ++i)
      for (std::size_t v = 0; v < V; ++v)
        if (todo[v][out.row(p, i)]) items.push_back({i, p, out.row(p, i), v});
  for (const Item& it : items) {
    if (it.i < n_traces) {
      auto& vec = out.traces[it.p * N + it.i];
      if (vec.empty()) vec.resize(V);
      vec[it.v].stride = plan.config.scenario.sim.trace_stride;
    }
  }
  // Trace slot of each item, resolved before the parallel region (no map access inside).
  std::vector<Trace*> item_trace(items.size(), nullptr);
  for (std::size_t k = 0; k < items.size(); ++k)
    if (items[k].i < n_traces)
      item_trace[k] = &out.traces.find(items[k].p * N + items[k].i)->second[items[k].v];
  std::atomic<std::uint64_t> done{0}, steps{0};
  std::atomic<long long> sim_us{0};
  const long n_items = static_cast<long>(items.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long k = 0; k < n_items; ++k) {
    if (cancelled && cancelled()) continue;
    const Item it = items[static_cast<std::size_t>(k)];
    // run_sample never throws; the guard keeps the parallel region exception free.
    SimulationResult r;
    try {
      r = run_sample(gen, it.i, it.p, plan.variants[it.v],
                     item_trace[static_cast<std::size_t>(k)]);
    } catch (...) {
      r.status = Status::kError;
      r.message = "unexpected exception";
      r.metrics.fill(NAN);
    }
    VariantResults& vr = out.rows.variants[it.v];
    std::copy(r.metrics.begin(), r.metrics.end(),
              vr.metrics.begin() + it.row * kMetricSlots);
    vr.messages[it.row] = std::move(r.message);
    vr.status[it.row] = static_cast<std::uint8_t>(r.status);
    steps.fetch_add(r.steps, std::memory_order_relaxed);
    sim_us.fetch_add(static_cast<long long>(std::llround(r.simulated_s * 1e6)),
                     std::memory_order_relaxed);
    const std::uint64_t d = done.fetch_add(1, std::memory_order_relaxed) + 1;
    if (on_item && omp_get_thread_num() == 0) on_item(d);
  }
  out.rows.sim_steps = steps.load();
  out.rows.simulations = done.load();
  out.rows.simulated_s = static_cast<double>(sim_us.load()) * 1e-6;
  // Drop traces of items that did not run (cancelled).
  for (auto& [row, vec] : out.traces)
    for (std::size_t v = 0; v < V; ++v)
      if (out.rows.variants[v].status[out.row(row / N, row % N)] ==
          static_cast<std::uint8_t>(Status::kNotRun))
        vec[v] = Trace{};
  return done.load();
}

void store_block(const BlockResults& block, std::uint64_t n_samples,
                 StudyResults& results) {
  const std::uint64_t N = n_samples, nb = block.i1 - block.i0;
  const std::uint64_t P = nb == 0 || block.rows.variants.empty()
                              ? 0
                              : block.rows.variants.front().status.size() / nb;
  const std::uint8_t not_run = static_cast<std::uint8_t>(Status::kNotRun);
  for (std::size_t v = 0; v < block.rows.variants.size(); ++v) {
    const VariantResults& src = block.rows.variants[v];
    VariantResults& dst = results.variants[v];
    for (std::uint64_t p = 0; p < P; ++p)
      for (std::uint64_t i = block.i0; i < block.i1; ++i) {
        const std::uint64_t r = block.row(p, i);
        if (src.status[r] == not_run) continue;
        dst.status[p * N + i] = src.status[r];
        dst.messages[p * N + i] = src.messages[r];
        std::copy(src.metrics.begin() + r * kMetricSlots,
                  src.metrics.begin() + (r + 1) * kMetricSlots,
                  dst.metrics.begin() + (p * N + i) * kMetricSlots);
      }
  }
  results.sim_steps += block.rows.sim_steps;
  results.simulations += block.rows.simulations;
  results.simulated_s += block.rows.simulated_s;
}

WorkCount count_work(const StudyPlan& plan, const SampleGenerator& gen,
                     const StudyResults& results) {
  WorkCount w;
  const std::uint64_t N = plan.n_samples, P = plan.n_points();
  const int fail_slot = metric_offset(Metric::kFailTime);
  Scenario sc;
  for (std::uint64_t p = 0; p < P; ++p) {
    for (std::uint64_t i = 0; i < N; ++i) {
      bool any = false;
      for (const auto& vr : results.variants)
        any = any || vr.status[p * N + i] != static_cast<std::uint8_t>(Status::kNotRun);
      if (!any) continue;
      gen.fill_scenario(i, p, sc);
      const double dt = sc.dt();
      for (const auto& vr : results.variants) {
        const std::uint8_t s = vr.status[p * N + i];
        if (s == static_cast<std::uint8_t>(Status::kNotRun)) continue;
        ++w.simulations;
        std::uint64_t steps = 0;
        if (s == static_cast<std::uint8_t>(Status::kOk)) {
          steps = static_cast<std::uint64_t>(sc.steps());
        } else if (s != static_cast<std::uint8_t>(Status::kError) &&
                   s != static_cast<std::uint8_t>(Status::kInvalid)) {
          // A failure at t = k dt stops before step k: k steps were simulated.
          const double ft = vr.metrics[(p * N + i) * kMetricSlots + fail_slot];
          if (std::isfinite(ft) && ft > 0.0)
            steps = static_cast<std::uint64_t>(std::llround(ft / dt));
        }
        w.sim_steps += steps;
        w.simulated_s += static_cast<double>(steps) * dt;
      }
    }
  }
  return w;
}

bool run_study(const StudyPlan& plan, const SampleGenerator& gen, StudyResults& results,
               const RunnerOptions& opt) {
  const std::uint64_t N = plan.n_samples;
  const std::uint64_t P = plan.n_points();
  const std::size_t V = plan.variants.size();
  std::uint64_t total = 0, done = 0;
  std::atomic<bool> stop{false};
  auto cancelled = [&] {
    return stop.load(std::memory_order_relaxed) ||
           (opt.cancel && opt.cancel->load(std::memory_order_relaxed));
  };
  const std::uint64_t first = opt.sample_begin;
  const std::uint64_t last = opt.sample_end == 0 ? N : std::min(N, opt.sample_end);
  const std::uint8_t not_run = static_cast<std::uint8_t>(Status::kNotRun);
  for (const auto& vr : results.variants)
    for (std::uint64_t p = 0; p < P; ++p)
      for (std::uint64_t i = first; i < last; ++i)
        total += vr.status[p * N + i] == not_run;
  auto last_report = std::chrono::steady_clock::now();
  const std::uint64_t B = std::max<std::uint64_t>(1, opt.block_samples);
  BlockResults block;
  for (std::uint64_t i0 = first; i0 < last; i0 += B) {
    const std::uint64_t i1 = std::min(last, i0 + B), nb = i1 - i0;
    std::vector<std::vector<std::uint8_t>> todo(V, std::vector<std::uint8_t>(P * nb, 0));
    bool any = false;
    for (std::size_t v = 0; v < V; ++v)
      for (std::uint64_t p = 0; p < P; ++p)
        for (std::uint64_t i = i0; i < i1; ++i)
          if (results.variants[v].status[p * N + i] == not_run) {
            todo[v][p * nb + (i - i0)] = 1;
            any = true;
          }
    if (!any) continue;
    const std::uint64_t done_before = done;
    auto on_item = [&](std::uint64_t d) {
      if (opt.stop_after > 0 && done_before + d >= opt.stop_after) stop.store(true);
      if (!opt.progress) return;
      const auto now = std::chrono::steady_clock::now();
      if (now - last_report > std::chrono::milliseconds(200)) {
        last_report = now;
        opt.progress(done_before + d, total);
      }
    };
    done += run_block(plan, gen, i0, i1, todo, opt.threads, cancelled, on_item, block);
    store_block(block, N, results);
    if (opt.progress) opt.progress(done, total);
    if (opt.on_block) opt.on_block(i0, i1, block.traces);
    if (cancelled()) break;
  }
  // Complete when every item of the range ran (a cancel after the last block is
  // harmless).
  for (const auto& vr : results.variants)
    for (std::uint64_t p = 0; p < P; ++p)
      for (std::uint64_t i = first; i < last; ++i)
        if (vr.status[p * N + i] == not_run) return false;
  return true;
}

}  // namespace quadmc
