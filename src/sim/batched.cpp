// The batched engine's dispatch (docs/design.md, "Batched engine"): which variants and
// cases it runs (their registry entries decide) and the call of the variant's entry
// point for the active instruction-set path.
#include "quadmc/sim/batched.hpp"

#include <atomic>
#include <exception>
#include <stdexcept>

#include "quadmc/math/simd.hpp"
#include "quadmc/sim/simulate.hpp"
#include "variant_entry.hpp"

namespace quadmc {

const char* engine_name(Engine e) { return e == Engine::kScalar ? "scalar" : "batched"; }

Engine parse_engine(const std::string& name) {
  if (name == "scalar") return Engine::kScalar;
  if (name == "batched") return Engine::kBatched;
  throw std::invalid_argument("--engine = '" + name + "': expected scalar or batched");
}

namespace {
std::atomic<Engine> g_engine{Engine::kBatched};

VariantEntry::BatchFn batch_fn(const Variant& v) {
  return variant_entry(v).batch[static_cast<std::size_t>(simd::path())];
}

void fail_all(SimulationResult* out, int n, const char* what) {
  for (int i = 0; i < n; ++i) {
    out[i] = SimulationResult{};
    out[i].status = Status::kError;
    out[i].message = what;
    out[i].metrics.fill(NAN);
  }
}
}  // namespace

Engine engine() { return g_engine.load(std::memory_order_relaxed); }
void set_engine(Engine e) { g_engine.store(e, std::memory_order_relaxed); }

int batch_width() { return simd::lanes(simd::path()); }

bool batched_variant(const Variant& v) { return batch_fn(v) != nullptr; }

bool batchable(const Scenario& sc, const Variant& v) {
  return v.plant == sc.plant && batched_variant(v);
}

bool same_batch(const Scenario& a, const Scenario& b, const Variant& v) {
  return variant_entry(v).same_batch(a, b);
}

void simulate_batch(const Scenario* const* scs, int n, const Variant& v,
                    SimulationResult* out, Trace* const* traces) {
  try {
    if (n < 1 || n > batch_width())
      throw std::logic_error("simulate_batch: lane count out of range");
    for (int i = 0; i < n; ++i)
      if (!batchable(*scs[i], v))
        throw std::logic_error("simulate_batch: case not batchable");
    try {
      batch_fn(v)(scs, traces, out, n);
    } catch (const NotUniform&) {
      // Lanes that differ in a setting they must share: one by one (the same results),
      // each trace started afresh (the batch may have declared columns).
      for (int i = 0; i < n; ++i) {
        Trace* t = traces ? traces[i] : nullptr;
        if (t) {
          const int stride = t->stride;
          *t = Trace{};
          t->stride = stride;
        }
        out[i] = simulate(*scs[i], v, t);
      }
    }
  } catch (const std::exception& e) {
    fail_all(out, n, e.what());
  } catch (...) {
    fail_all(out, n, "unknown exception");
  }
}

}  // namespace quadmc
