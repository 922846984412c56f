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

SimulationResult run_sample(const SampleGenerator& gen, std::uint64_t i, std::uint64_t p,
                            const Variant& v, Trace* trace) {
  SimulationResult r;
  try {
    const Scenario sc = gen.scenario(i, p);
    try {
      sc.validate();
    } catch (const std::invalid_argument& e) {
      r.status = Status::kError;
      r.message = std::string("sampled scenario invalid: ") + e.what();
      r.metrics.fill(NAN);
      return r;
    }
    return simulate(sc, v, trace);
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

bool run_study(const StudyPlan& plan, const SampleGenerator& gen, StudyResults& results,
               const RunnerOptions& opt) {
  const std::uint64_t N = plan.n_samples;
  const std::uint64_t P = plan.n_points();
  const std::size_t V = plan.variants.size();
  const std::uint64_t n_traces = static_cast<std::uint64_t>(plan.config.study.traces);
  const int trace_stride = plan.config.scenario.sim.trace_stride;
  std::uint64_t total = 0, done = 0, done_all = 0;
  std::atomic<bool> stop{false};
  auto cancelled = [&] {
    return stop.load(std::memory_order_relaxed) ||
           (opt.cancel && opt.cancel->load(std::memory_order_relaxed));
  };
  const std::uint64_t first = opt.sample_begin;
  const std::uint64_t last = opt.sample_end == 0 ? N : std::min(N, opt.sample_end);
  for (const auto& vr : results.variants)
    for (std::uint64_t p = 0; p < P; ++p)
      for (std::uint64_t i = first; i < last; ++i)
        total +=
            vr.status[p * N + i] == static_cast<std::uint8_t>(Status::kNotRun) ? 1 : 0;
  auto last_report = std::chrono::steady_clock::now();
  const std::uint64_t B = std::max<std::uint64_t>(1, opt.block_samples);
  bool complete = true;

  for (std::uint64_t i0 = first; i0 < last; i0 += B) {
    const std::uint64_t i1 = std::min(last, i0 + B);
    struct Item {
      std::uint64_t i, p, row;
      std::size_t v;
    };
    std::vector<Item> items;
    for (std::uint64_t p = 0; p < P; ++p)
      for (std::uint64_t i = i0; i < i1; ++i)
        for (std::size_t v = 0; v < V; ++v)
          if (results.variants[v].status[p * N + i] ==
              static_cast<std::uint8_t>(Status::kNotRun))
            items.push_back({i, p, p * N + i, v});
    if (items.empty()) continue;
    std::map<std::uint64_t, std::vector<Trace>> traces;  // keyed by row p N + i
    for (const Item& it : items) {
      if (it.i < n_traces) {
        auto& vec = traces[it.row];
        if (vec.empty()) vec.resize(V);
        vec[it.v].stride = trace_stride;
      }
    }
    // Trace slot of each item, resolved before the parallel region (no map access
    // inside).
    std::vector<Trace*> item_trace(items.size(), nullptr);
    for (std::size_t k = 0; k < items.size(); ++k)
      if (items[k].i < n_traces)
        item_trace[k] = &traces.find(items[k].row)->second[items[k].v];
    std::atomic<std::uint64_t> block_done{0}, steps{0}, sims{0};
    std::atomic<long long> sim_us{0};
    const long n_items = static_cast<long>(items.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(opt.threads)
    for (long k = 0; k < n_items; ++k) {
      if (cancelled()) continue;
      const Item it = items[static_cast<std::size_t>(k)];
      Trace* tr = item_trace[static_cast<std::size_t>(k)];
      // run_sample never throws; the guard keeps the parallel region exception free.
      SimulationResult r;
      try {
        r = run_sample(gen, it.i, it.p, plan.variants[it.v], tr);
      } catch (...) {
        r.status = Status::kError;
        r.message = "unexpected exception";
        r.metrics.fill(NAN);
      }
      VariantResults& vr = results.variants[it.v];
      std::copy(r.metrics.begin(), r.metrics.end(),
                vr.metrics.begin() + it.row * kMetricSlots);
      vr.messages[it.row] = std::move(r.message);
      vr.status[it.row] = static_cast<std::uint8_t>(r.status);
      steps.fetch_add(r.steps, std::memory_order_relaxed);
      sims.fetch_add(1, std::memory_order_relaxed);
      sim_us.fetch_add(static_cast<long long>(std::llround(r.simulated_s * 1e6)),
                       std::memory_order_relaxed);
      const std::uint64_t d = block_done.fetch_add(1, std::memory_order_relaxed) + 1;
      if (opt.stop_after > 0 && done_all + d >= opt.stop_after) stop.store(true);
      if (opt.progress && omp_get_thread_num() == 0) {
        const auto now = std::chrono::steady_clock::now();
        if (now - last_report > std::chrono::milliseconds(200)) {
          last_report = now;
          opt.progress(done + d, total);
        }
      }
    }
    done += block_done.load();
    done_all = done;
    results.sim_steps += steps.load();
    results.simulations += sims.load();
    results.simulated_s += static_cast<double>(sim_us.load()) * 1e-6;
    if (opt.progress) opt.progress(done, total);
    // Drop traces of items that did not run (cancelled).
    for (auto& [row, vec] : traces)
      for (std::size_t v = 0; v < V; ++v)
        if (results.variants[v].status[row] == static_cast<std::uint8_t>(Status::kNotRun))
          vec[v] = Trace{};
    if (opt.on_block) opt.on_block(i0, i1, traces);
    if (cancelled()) {
      complete = false;
      break;
    }
  }
  return complete;
}

}  // namespace quadmc
