// The vector math's instruction-set paths and their run-time choice (docs/design.md,
// "Batched engine"): this unit re-includes itself once per Highway target
// (hwy/foreach_target.h; the targets are those of CMakeLists.txt, HWY_DISABLED_TARGETS),
// each time defining that target's one-lane math table and lane-identity helper from
// math-inl.hpp; the part below HWY_ONCE picks the path at run time.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/simd.cpp"
#include <hwy/foreach_target.h>
// (foreach_target.h first)
#include <hwy/highway.h>

#include "simd/math-inl.hpp"

HWY_BEFORE_NAMESPACE();
namespace quadmc::simd::HWY_NAMESPACE {
/// This target's one-lane math (the scalar engine's qm functions on this path).
const MathTable& target_math_table() { return kMathTable; }
/// This target's batch form of f (the lane-identity tests).
void target_apply_lanes(Function f, const double* x, const double* x2, double* out,
                        std::size_t n) {
  apply_function(f, x, x2, out, n);
}
}  // namespace quadmc::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <cpuid.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace quadmc::simd {

namespace {

// Each path's entry points, in Path order (nullptr: the path is not built: a build of
// the static target only, e.g. the sanitizer build).
using TableFn = const MathTable& (*)();
using ApplyFn = void (*)(Function, const double*, const double*, double*, std::size_t);
constexpr TableFn kTables[3] = {&HWY_STATIC_DISPATCH(target_math_table),
                                HWY_CHOOSE_AVX2(target_math_table),
                                HWY_CHOOSE_AVX3(target_math_table)};
constexpr ApplyFn kApply[3] = {&HWY_STATIC_DISPATCH(target_apply_lanes),
                               HWY_CHOOSE_AVX2(target_apply_lanes),
                               HWY_CHOOSE_AVX3(target_apply_lanes)};

// What the CPU and the OS support, read once with CPUID and XGETBV (docs/design.md,
// "Batched engine"): a path needs every extension Highway's target of the same name is
// compiled for (its per-target `#pragma GCC target`, hwy/ops/set_macros-inl.h)
// (SSE3, SSSE3, SSE4.1/4.2, POPCNT, CLMUL, AES, AVX, AVX2, FMA, F16C, BMI1/2, LZCNT; for
// AVX-512 also F, VL, DQ, BW), and the OS must save the registers (XCR0: XMM and YMM
// state; for AVX-512 also the opmask and ZMM state). Highway's own check
// (hwy::SupportedTargets) lives in libhwy, whose load-time timer calibration cost
// every process 3-5 ms; the tests compare the two on the machine they run on.
struct CpuPaths {
  bool avx2 = false;
  bool avx512 = false;
};

CpuPaths detect_cpu() {
  CpuPaths p;
  auto bit = [](unsigned reg, int i) { return ((reg >> i) & 1u) != 0; };
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!__get_cpuid(1, &a, &b, &c, &d)) return p;
  const unsigned ecx1 = c;
  const bool sse4 = bit(ecx1, 0) && bit(ecx1, 1) && bit(ecx1, 9) && bit(ecx1, 19) &&
                    bit(ecx1, 20) && bit(ecx1, 23) && bit(ecx1, 25);  // .. POPCNT, AES
  const bool avx = bit(ecx1, 27) && bit(ecx1, 28);                    // OSXSAVE, AVX
  if (!sse4 || !avx || !bit(ecx1, 12) || !bit(ecx1, 29)) return p;    // FMA, F16C
  unsigned xcr0 = 0, xcr0_hi = 0;
  __asm__("xgetbv" : "=a"(xcr0), "=d"(xcr0_hi) : "c"(0));
  if ((xcr0 & 0x6u) != 0x6u) return p;  // XMM and YMM state
  if (__get_cpuid_max(0, nullptr) < 7) return p;
  __cpuid_count(7, 0, a, b, c, d);
  const unsigned ebx7 = b;
  if (!__get_cpuid(0x80000001u, &a, &b, &c, &d) || !bit(c, 5)) return p;  // LZCNT
  p.avx2 = bit(ebx7, 3) && bit(ebx7, 5) && bit(ebx7, 8);  // BMI1, AVX2, BMI2
  p.avx512 = p.avx2 && (xcr0 & 0xE6u) == 0xE6u &&         // opmask, ZMM state
             bit(ebx7, 16) && bit(ebx7, 17) && bit(ebx7, 30) &&
             bit(ebx7, 31);  // F DQ BW VL
  return p;
}

Path resolve_path() {
  Path best = Path::kBaseline;
  if (supported(Path::kAvx512))
    best = Path::kAvx512;
  else if (supported(Path::kAvx2))
    best = Path::kAvx2;
  const char* env = std::getenv("QUADMC_SIMD");
  if (env && *env) {
    Path want = best;
    if (std::strcmp(env, "baseline") == 0)
      want = Path::kBaseline;
    else if (std::strcmp(env, "avx2") == 0)
      want = Path::kAvx2;
    else if (std::strcmp(env, "avx512") == 0)
      want = Path::kAvx512;
    else
      std::fprintf(stderr,
                   "quadmc: QUADMC_SIMD=%s is not avx512, avx2 or baseline; using %s\n",
                   env, path_name(best));
    if (static_cast<int>(want) < static_cast<int>(best)) best = want;
  }
  return best;
}

Path g_path;
std::once_flag g_once;
void resolve() {
  std::call_once(g_once, [] {
    g_path = resolve_path();
    detail::active_math.store(&math_table(g_path), std::memory_order_relaxed);
  });
}

// The initial table: resolves the path on the first call of any function.
double r_sin(double x) { return resolve(), math().sin(x); }
double r_cos(double x) { return resolve(), math().cos(x); }
double r_tanh(double x) { return resolve(), math().tanh(x); }
double r_exp(double x) { return resolve(), math().exp(x); }
double r_expm1(double x) { return resolve(), math().expm1(x); }
double r_atan2(double y, double x) { return resolve(), math().atan2(y, x); }
double r_acos(double x) { return resolve(), math().acos(x); }
double r_asin(double x) { return resolve(), math().asin(x); }
double r_log(double x) { return resolve(), math().log(x); }
constexpr MathTable kResolver{&r_sin,   &r_cos,   &r_tanh, &r_exp,
                              &r_expm1, &r_atan2, &r_acos, &r_asin,
                              &r_log};

}  // namespace

namespace detail {
std::atomic<const MathTable*> active_math{&kResolver};
}  // namespace detail

Path path() {
  resolve();
  return g_path;
}

const char* path_name(Path p) {
  switch (p) {
    case Path::kAvx512:
      return "avx512";
    case Path::kAvx2:
      return "avx2";
    case Path::kBaseline:
    default:
      return "baseline";
  }
}

int lanes(Path p) { return p == Path::kAvx512 ? 8 : p == Path::kAvx2 ? 4 : 2; }

bool built(Path p) { return kTables[static_cast<int>(p)] != nullptr; }

bool supported(Path p) { return built(p) && cpu_supports(p); }

bool cpu_supports(Path p) {
  static const CpuPaths cpu = detect_cpu();
  switch (p) {
    case Path::kAvx512:
      return cpu.avx512;
    case Path::kAvx2:
      return cpu.avx2;
    case Path::kBaseline:
    default:
      return true;
  }
}

const char* describe() {
  switch (path()) {
    case Path::kAvx512:
      return "avx512 (8 lanes, FMA)";
    case Path::kAvx2:
      return "avx2 (4 lanes, FMA)";
    case Path::kBaseline:
    default:
      return "baseline (x86-64 SSE2, 2 lanes, no FMA)";
  }
}

const MathTable& math_table(Path p) { return kTables[static_cast<int>(p)](); }

void apply_lanes(Path p, Function f, const double* x, const double* x2, double* out,
                 std::size_t n) {
  kApply[static_cast<int>(p)](f, x, x2, out, n);
}

}  // namespace quadmc::simd
#endif  // HWY_ONCE
