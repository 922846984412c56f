#include "quadmc/study/runner.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <exception>

#include "quadmc/sim/batched.hpp"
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

namespace {
// The result of a sample that was not simulated (status error or invalid).
SimulationResult not_simulated(Status st, std::string message) {
  SimulationResult r;
  r.status = st;
  r.message = std::move(message);
  r.metrics.fill(NAN);
  return r;
}

// Fills and validates the scenario of sample i at point p; false (with r set) when the
// sample cannot be simulated: the results run_sample gives for it.
bool prepare_sample(const SampleGenerator& gen, std::uint64_t i, std::uint64_t p,
                    Scenario& sc, SimulationResult& r) {
  try {
    gen.fill_scenario(i, p, sc);
  } catch (const std::exception& e) {
    r = not_simulated(Status::kError, e.what());
    return false;
  } catch (...) {
    r = not_simulated(Status::kError, "unknown exception");
    return false;
  }
  try {
    sc.validate();
    return true;
  } catch (const std::invalid_argument& e) {  // a physically impossible case
    r = not_simulated(Status::kInvalid,
                      std::string("sampled scenario invalid: ") + e.what());
  } catch (const std::exception& e) {
    r = not_simulated(Status::kError, e.what());
  } catch (...) {
    r = not_simulated(Status::kError, "unknown exception");
  }
  return false;
}
}  // namespace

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
  // Work units: single items, or with the batched engine up to W items of one (variant,
  // point), consecutive samples (docs/design.md, "Batched engine"), chunk by chunk in
  // sample order with the variants of a chunk next to each other (as the scalar engine's
  // items: an interrupted study has run the first samples). Results are placed by row,
  // so neither the grouping nor the scheduling changes them.
  const bool batched = engine() == Engine::kBatched;
  const std::size_t W = batched ? static_cast<std::size_t>(batch_width()) : 1;
  std::vector<std::pair<std::size_t, std::size_t>> units;  // [begin, end) of `order`
  std::vector<std::size_t> order;
  order.reserve(items.size());
  if (W == 1) {
    for (std::size_t k = 0; k < items.size(); ++k) {
      order.push_back(k);
      units.push_back({k, k + 1});
    }
  } else {
    std::vector<std::vector<std::size_t>> bucket(P * V);  // (point, variant), sample order
    for (std::size_t k = 0; k < items.size(); ++k)
      bucket[items[k].p * V + items[k].v].push_back(k);
    for (std::uint64_t p = 0; p < P; ++p) {
      std::size_t longest = 0;
      for (std::size_t v = 0; v < V; ++v)
        longest = std::max(longest, bucket[p * V + v].size());
      for (std::size_t j = 0; j < longest; j += W)
        for (std::size_t v = 0; v < V; ++v) {
          const std::vector<std::size_t>& b = bucket[p * V + v];
          const std::size_t open = order.size();
          for (std::size_t m = j; m < std::min(j + W, b.size()); ++m)
            order.push_back(b[m]);
          if (order.size() > open) units.push_back({open, order.size()});
        }
    }
  }
  std::atomic<std::uint64_t> done{0}, steps{0};
  std::atomic<long long> sim_us{0};
  const auto store = [&](const Item& it, SimulationResult& r) {
    VariantResults& vr = out.rows.variants[it.v];
    std::copy(r.metrics.begin(), r.metrics.end(),
              vr.metrics.begin() + it.row * kMetricSlots);
    vr.messages[it.row] = std::move(r.message);
    vr.status[it.row] = static_cast<std::uint8_t>(r.status);
    steps.fetch_add(r.steps, std::memory_order_relaxed);
    sim_us.fetch_add(static_cast<long long>(std::llround(r.simulated_s * 1e6)),
                     std::memory_order_relaxed);
    const std::uint64_t d = done.fetch_add(1, std::memory_order_relaxed) + 1;
    if (on_item) on_item(d);
  };
  const long n_units = static_cast<long>(units.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long u = 0; u < n_units; ++u) {
    if (cancelled && cancelled()) continue;
    const auto [b, e] = units[static_cast<std::size_t>(u)];
    if (e - b == 1) {
      const std::size_t k = order[b];
      const Item it = items[k];
      // run_sample never throws; the guard keeps the parallel region exception free.
      SimulationResult r;
      try {
        r = run_sample(gen, it.i, it.p, plan.variants[it.v], item_trace[k]);
      } catch (...) {
        r.status = Status::kError;
        r.message = "unexpected exception";
        r.metrics.fill(NAN);
      }
      store(it, r);
      continue;
    }
    thread_local std::array<Scenario, kMaxBatchWidth> scs;
    std::array<SimulationResult, kMaxBatchWidth> rs;
    std::array<const Scenario*, kMaxBatchWidth> lane{};
    std::array<Trace*, kMaxBatchWidth> lane_trace{};
    std::array<std::size_t, kMaxBatchWidth> lane_of{};
    int n = 0;
    const Variant& var = plan.variants[items[order[b]].v];
    for (std::size_t j = b; j < e; ++j) {
      const Item& it = items[order[j]];
      Scenario& sc = scs[j - b];
      Trace* tr = item_trace[order[j]];
      if (!prepare_sample(gen, it.i, it.p, sc, rs[j - b])) continue;  // invalid, error
      if (batchable(sc, var) && (n == 0 || same_batch(sc, *lane[0], var))) {
        lane[static_cast<std::size_t>(n)] = &sc;
        lane_trace[static_cast<std::size_t>(n)] = tr;
        lane_of[static_cast<std::size_t>(n)] = j - b;
        ++n;
      } else {
        rs[j - b] = simulate(sc, var, tr);
      }
    }
    if (n > 0) {
      std::array<SimulationResult, kMaxBatchWidth> br;
      simulate_batch(lane.data(), n, var, br.data(), lane_trace.data());
      for (int l = 0; l < n; ++l)
        rs[lane_of[static_cast<std::size_t>(l)]] =
            std::move(br[static_cast<std::size_t>(l)]);
    }
    for (std::size_t j = b; j < e; ++j) store(items[order[j]], rs[j - b]);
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
    auto on_item = [&](std::uint64_t d) {  // any thread
      if (opt.stop_after > 0 && done_before + d >= opt.stop_after) stop.store(true);
      if (!opt.progress || omp_get_thread_num() != 0) return;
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
