// Candidate vector-math libraries for a batched engine: throughput of sin, cos, tanh,
// exp, expm1 and sqrt over 4096 doubles (glibc, SLEEF purec / sse2 / avx / avx2,
// xsimd, Highway), preceded by a bit-identity check between scalar and vector variants.
// The measurement behind docs/design.md, "Batched engine" (built by CMake with the AVX2
// flags when SLEEF and xsimd are installed; run by hand, on an AVX2 machine):
//
//   cmake --build build --target vector_math_bench
//   build/tests/vector_math_bench --benchmark_min_time=0.2   # --skip_identity: no check
//
// -mbmi -mbmi2 -mf16c -maes -mpclmul are needed for Highway 1.0.3 to pick HWY_AVX2 as
// its static target (with only -mavx2 -mfma it falls back to SSSE3; see the
// static_assert below). They do not change floating-point code generation.
// -ffp-contract=off keeps GCC from fusing a*b+c in this file (xsimd's non-FMA avx2
// kernels are written with plain mul/add intrinsics that GCC could otherwise contract).
// SLEEF 3.5.1 (Debian libsleef3) exports Sleef_*d1_u10purecfma / u35purecfma
// (checked with nm -D /usr/lib/x86_64-linux-gnu/libsleef.so.3 | grep purecfma).

#include <benchmark/benchmark.h>
#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>
#include <immintrin.h>
#include <math.h>
#include <sleef.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>
#include <xsimd/xsimd.hpp>

static_assert(
    HWY_STATIC_TARGET == HWY_AVX2,
    "Highway static target is not AVX2: add -mbmi -mbmi2 -mf16c -maes -mpclmul");

namespace {

namespace hn = hwy::HWY_NAMESPACE;

constexpr size_t kN = 4096;     // benchmark array length
constexpr size_t kM = 1000000;  // bit-identity sample size per function (multiple of 4)

enum Fn { kSin, kCos, kTanh, kExp, kExpm1, kSqrt, kNumFn };
constexpr const char* kFnName[kNumFn] = {"sin", "cos", "tanh", "exp", "expm1", "sqrt"};
// Realistic benchmark ranges.
constexpr double kLo[kNumFn] = {-50.0, -50.0, -20.0, -5.0, -5.0, 0.0};
constexpr double kHi[kNumFn] = {50.0, 50.0, 20.0, 1.0, 1.0, 100.0};
// Wider ranges used (in addition) by the bit-identity check.
constexpr double kWideLo[kNumFn] = {-1e4, -1e4, -40.0, -750.0, -750.0, 0.0};
constexpr double kWideHi[kNumFn] = {1e4, 1e4, 40.0, 750.0, 750.0, 1e6};

using Kernel = void (*)(const double* in, double* out, size_t n);

// ---- kernels ------------------------------------------------------------------------

template <auto F>
void Scalar(const double* in, double* out, size_t n) {
  for (size_t i = 0; i < n; ++i) out[i] = F(in[i]);
}

template <auto F>
void Sse2x2(const double* in, double* out, size_t n) {
  for (size_t i = 0; i + 2 <= n; i += 2) _mm_storeu_pd(out + i, F(_mm_loadu_pd(in + i)));
}

template <auto F>
void Avx4(const double* in, double* out, size_t n) {
  for (size_t i = 0; i + 4 <= n; i += 4) {
    _mm256_storeu_pd(out + i, F(_mm256_loadu_pd(in + i)));
  }
}

template <int kFn, class D, class V>
V HwyOp(D d, V v) {
  if constexpr (kFn == kSin) return hn::Sin(d, v);
  if constexpr (kFn == kCos) return hn::Cos(d, v);
  if constexpr (kFn == kTanh) return hn::Tanh(d, v);
  if constexpr (kFn == kExp) return hn::Exp(d, v);
  if constexpr (kFn == kExpm1) return hn::Expm1(d, v);
  if constexpr (kFn == kSqrt) return hn::Sqrt(v);
}

template <int kFn, class D>
void Hwy(const double* in, double* out, size_t n) {
  const D d;
  const size_t lanes = hn::Lanes(d);
  for (size_t i = 0; i + lanes <= n; i += lanes) {
    hn::StoreU(HwyOp<kFn>(d, hn::LoadU(d, in + i)), d, out + i);
  }
}

template <int kFn, class T>
T XsOp(const T& v) {
  if constexpr (kFn == kSin) return xsimd::sin(v);
  if constexpr (kFn == kCos) return xsimd::cos(v);
  if constexpr (kFn == kTanh) return xsimd::tanh(v);
  if constexpr (kFn == kExp) return xsimd::exp(v);
  if constexpr (kFn == kExpm1) return xsimd::expm1(v);
  if constexpr (kFn == kSqrt) return xsimd::sqrt(v);
}

template <int kFn, class Arch>
void Xs(const double* in, double* out, size_t n) {
  using B = xsimd::batch<double, Arch>;
  for (size_t i = 0; i + B::size <= n; i += B::size) {
    XsOp<kFn>(B::load_unaligned(in + i)).store_unaligned(out + i);
  }
}

template <int kFn>
void XsScalar(const double* in, double* out, size_t n) {
  for (size_t i = 0; i < n; ++i) out[i] = XsOp<kFn, double>(in[i]);
}

template <template <int, class> class K, class A>
constexpr std::array<Kernel, kNumFn> AllFns() {
  return {K<kSin, A>::f, K<kCos, A>::f,   K<kTanh, A>::f,
          K<kExp, A>::f, K<kExpm1, A>::f, K<kSqrt, A>::f};
}
template <int kFn, class A>
struct HwyK {
  static constexpr Kernel f = Hwy<kFn, A>;
};
template <int kFn, class A>
struct XsK {
  static constexpr Kernel f = Xs<kFn, A>;
};

using Hwy4 = hn::ScalableTag<double>;
using Hwy1 = hn::CappedTag<double, 1>;

// One row per implementation; nullptr = not provided by the library.
// SLEEF has no u35 exp/expm1; for sqrt the "u10" rows use the u05 (correctly rounded)
// variant and the "u35" rows use u35.
struct Impl {
  const char* name;
  std::array<Kernel, kNumFn> k;
};

using D2D = double (*)(double);
constexpr D2D kLibSin = ::sin, kLibCos = ::cos, kLibTanh = ::tanh, kLibExp = ::exp,
              kLibExpm1 = ::expm1, kLibSqrt = ::sqrt;
const Impl kGlibc = {"glibc",
                     {Scalar<kLibSin>, Scalar<kLibCos>, Scalar<kLibTanh>, Scalar<kLibExp>,
                      Scalar<kLibExpm1>, Scalar<kLibSqrt>}};
const Impl kPurecU10 = {"sleef_purec_u10",
                        {Scalar<Sleef_sind1_u10purec>, Scalar<Sleef_cosd1_u10purec>,
                         Scalar<Sleef_tanhd1_u10purec>, Scalar<Sleef_expd1_u10purec>,
                         Scalar<Sleef_expm1d1_u10purec>, Scalar<Sleef_sqrtd1_u05purec>}};
const Impl kPurecU35 = {
    "sleef_purec_u35",
    {Scalar<Sleef_sind1_u35purec>, Scalar<Sleef_cosd1_u35purec>,
     Scalar<Sleef_tanhd1_u35purec>, nullptr, nullptr, Scalar<Sleef_sqrtd1_u35purec>}};
const Impl kPurecFmaU10 = {
    "sleef_purecfma_u10",
    {Scalar<Sleef_sind1_u10purecfma>, Scalar<Sleef_cosd1_u10purecfma>,
     Scalar<Sleef_tanhd1_u10purecfma>, Scalar<Sleef_expd1_u10purecfma>,
     Scalar<Sleef_expm1d1_u10purecfma>, Scalar<Sleef_sqrtd1_u05purecfma>}};
const Impl kPurecFmaU35 = {
    "sleef_purecfma_u35",
    {Scalar<Sleef_sind1_u35purecfma>, Scalar<Sleef_cosd1_u35purecfma>,
     Scalar<Sleef_tanhd1_u35purecfma>, nullptr, nullptr,
     Scalar<Sleef_sqrtd1_u35purecfma>}};
const Impl kSse2U10 = {"sleef_sse2_u10",
                       {Sse2x2<Sleef_sind2_u10sse2>, Sse2x2<Sleef_cosd2_u10sse2>,
                        Sse2x2<Sleef_tanhd2_u10sse2>, Sse2x2<Sleef_expd2_u10sse2>,
                        Sse2x2<Sleef_expm1d2_u10sse2>, Sse2x2<Sleef_sqrtd2_u05sse2>}};
const Impl kSse2U35 = {
    "sleef_sse2_u35",
    {Sse2x2<Sleef_sind2_u35sse2>, Sse2x2<Sleef_cosd2_u35sse2>,
     Sse2x2<Sleef_tanhd2_u35sse2>, nullptr, nullptr, Sse2x2<Sleef_sqrtd2_u35sse2>}};
const Impl kAvxU10 = {
    "sleef_avx_u10",
    {Avx4<Sleef_sind4_u10avx>, Avx4<Sleef_cosd4_u10avx>, Avx4<Sleef_tanhd4_u10avx>,
     Avx4<Sleef_expd4_u10avx>, Avx4<Sleef_expm1d4_u10avx>, Avx4<Sleef_sqrtd4_u05avx>}};
const Impl kAvxU35 = {
    "sleef_avx_u35",
    {Avx4<Sleef_sind4_u35avx>, Avx4<Sleef_cosd4_u35avx>, Avx4<Sleef_tanhd4_u35avx>,
     nullptr, nullptr, Avx4<Sleef_sqrtd4_u35avx>}};
const Impl kAvx2U10 = {
    "sleef_avx2_u10",
    {Avx4<Sleef_sind4_u10avx2>, Avx4<Sleef_cosd4_u10avx2>, Avx4<Sleef_tanhd4_u10avx2>,
     Avx4<Sleef_expd4_u10avx2>, Avx4<Sleef_expm1d4_u10avx2>, Avx4<Sleef_sqrtd4_u05avx2>}};
const Impl kAvx2U35 = {
    "sleef_avx2_u35",
    {Avx4<Sleef_sind4_u35avx2>, Avx4<Sleef_cosd4_u35avx2>, Avx4<Sleef_tanhd4_u35avx2>,
     nullptr, nullptr, Avx4<Sleef_sqrtd4_u35avx2>}};
const Impl kXsAvx2 = {"xsimd_avx2", AllFns<XsK, xsimd::avx2>()};
const Impl kXsFma = {"xsimd_fma3avx2", AllFns<XsK, xsimd::fma3<xsimd::avx2>>()};
const Impl kXsScalar = {"xsimd_scalar",
                        {XsScalar<kSin>, XsScalar<kCos>, XsScalar<kTanh>, XsScalar<kExp>,
                         XsScalar<kExpm1>, XsScalar<kSqrt>}};
const Impl kHwy4 = {"hwy_avx2_4lane", AllFns<HwyK, Hwy4>()};
const Impl kHwy1 = {"hwy_avx2_1lane", AllFns<HwyK, Hwy1>()};

const Impl* const kBenchImpls[] = {&kGlibc,       &kPurecU10, &kPurecU35, &kPurecFmaU10,
                                   &kPurecFmaU35, &kSse2U10,  &kSse2U35,  &kAvxU10,
                                   &kAvxU35,      &kAvx2U10,  &kAvx2U35,  &kXsAvx2,
                                   &kXsFma,       &kHwy4,     &kHwy1};

// ---- bit-identity check -------------------------------------------------------------

std::vector<double> IdentityInputs(int fn) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> x = {0.0,
                           -0.0,
                           5e-324,
                           -5e-324,
                           2.2250738585072014e-308,
                           1e-300,
                           1e-10,
                           -1e-10,
                           1e-5,
                           0.5,
                           1.0,
                           -1.0,
                           3.141592653589793,
                           1.5707963267948966,
                           19.0,
                           -19.0,
                           20.0,
                           -20.0,
                           1e5,
                           -1e5,
                           1e8,
                           -1e8,
                           1e15,
                           1e22,
                           1e300,
                           std::numeric_limits<double>::max(),
                           -std::numeric_limits<double>::max(),
                           700.0,
                           -700.0,
                           709.78,
                           710.0,
                           -745.0,
                           -746.0,
                           kNaN,
                           -kNaN,
                           kInf,
                           -kInf};
  std::mt19937_64 rng(0x5eed0000u + static_cast<unsigned>(fn));
  std::uniform_real_distribution<double> real(kLo[fn], kHi[fn]);
  std::uniform_real_distribution<double> wide(kWideLo[fn], kWideHi[fn]);
  while (x.size() < kM) {
    const uint64_t r = rng();
    double v;
    switch (r % 10) {
      case 0:
      case 1:
      case 2:
      case 3:
        v = real(rng);
        break;
      case 4:
      case 5:
        v = wide(rng);
        break;
      case 6:
      case 7: {  // any finite magnitude (random sign, exponent, mantissa)
        uint64_t bits = rng();
        if (((bits >> 52) & 0x7ff) == 0x7ff) bits &= ~(uint64_t{1} << 62);
        std::memcpy(&v, &bits, sizeof v);
        break;
      }
      default: {  // raw bit pattern: includes NaN payloads and infinities
        const uint64_t bits = rng();
        std::memcpy(&v, &bits, sizeof v);
      }
    }
    x.push_back(v);
  }
  return x;
}

int64_t OrderedBits(double v) {
  int64_t i;
  std::memcpy(&i, &v, sizeof i);
  return i < 0 ? std::numeric_limits<int64_t>::min() - i : i;
}

struct Diff {
  long mismatches = 0;  // bitwise (memcmp) mismatches
  long nan_only = 0;    // of which both results are NaN (payload/sign differ)
  double max_ulp = 0;   // over mismatches where both are non-NaN
};

Diff Compare(const std::vector<double>& a, const std::vector<double>& b) {
  Diff d;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::memcmp(&a[i], &b[i], sizeof(double)) == 0) continue;
    ++d.mismatches;
    if (std::isnan(a[i]) && std::isnan(b[i])) {
      ++d.nan_only;
    } else if (!std::isnan(a[i]) && !std::isnan(b[i])) {
      const int64_t x = OrderedBits(a[i]), y = OrderedBits(b[i]);
      const uint64_t u = x > y ? static_cast<uint64_t>(x) - static_cast<uint64_t>(y)
                               : static_cast<uint64_t>(y) - static_cast<uint64_t>(x);
      d.max_ulp = std::max(d.max_ulp, static_cast<double>(u));
    } else {
      d.max_ulp = std::numeric_limits<double>::infinity();
    }
  }
  return d;
}

void RunIdentityChecks() {
  struct Pair {
    const char* label;
    const Impl* vec;
    const Impl* ref;
  };
  const Pair pairs[] = {
      {"sse2_u10 vs purec_u10", &kSse2U10, &kPurecU10},
      {"sse2_u35 vs purec_u35", &kSse2U35, &kPurecU35},
      {"avx_u10 vs purec_u10", &kAvxU10, &kPurecU10},
      {"avx_u35 vs purec_u35", &kAvxU35, &kPurecU35},
      {"avx2_u10 vs purecfma_u10", &kAvx2U10, &kPurecFmaU10},
      {"avx2_u35 vs purecfma_u35", &kAvx2U35, &kPurecFmaU35},
      {"avx2_u10 vs purec_u10 (nofma)", &kAvx2U10, &kPurecU10},
      {"hwy 4-lane vs hwy 1-lane", &kHwy4, &kHwy1},
      {"xsimd avx2 vs xsimd::f(double)", &kXsAvx2, &kXsScalar},
      {"xsimd avx2 vs fma3<avx2>", &kXsAvx2, &kXsFma},
  };
  std::printf("Bit-identity check: %zu inputs/function (%s)\n", kM,
              "edge values + realistic + wide + random finite + raw bits");
  std::printf(
      "cell = mismatches [max ulp] {of which both NaN}; 'packed' = inputs"
      " packed into vectors as they come, 'bcast' = every lane holds the same"
      " input\n");
  std::printf("Highway static target %s, %zu lanes; sqrt 'u10' rows use SLEEF u05\n",
              hwy::TargetName(HWY_STATIC_TARGET), hn::Lanes(Hwy4()));
  std::printf("%-38s", "pair");
  for (int f = 0; f < kNumFn; ++f) std::printf(" %15s", kFnName[f]);
  std::printf("\n");
  std::vector<std::vector<double>> in(kNumFn);
  for (int f = 0; f < kNumFn; ++f) in[f] = IdentityInputs(f);
  // Broadcast copy: each input repeated 4 times, so every vector holds one value.
  std::vector<std::vector<double>> bc(kNumFn);
  for (int f = 0; f < kNumFn; ++f) {
    bc[f].reserve(4 * kM);
    for (double x : in[f]) bc[f].insert(bc[f].end(), 4, x);
  }
  std::vector<double> a(kM), b(kM), a4(4 * kM), b4(4 * kM);
  const auto cell = [](const Diff& d) {
    std::string c = std::to_string(d.mismatches);
    if (d.mismatches > d.nan_only) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "[%.3g]", d.max_ulp);
      c += buf;
    }
    if (d.nan_only > 0) c += "{" + std::to_string(d.nan_only) + "}";
    return c;
  };
  for (const Pair& p : pairs) {
    for (int mode = 0; mode < 2; ++mode) {
      std::printf("%-38s",
                  (std::string(p.label) + (mode ? " bcast" : " packed")).c_str());
      for (int f = 0; f < kNumFn; ++f) {
        if (p.vec->k[f] == nullptr || p.ref->k[f] == nullptr) {
          std::printf(" %15s", "n/a");
          continue;
        }
        if (mode == 0) {
          p.vec->k[f](in[f].data(), a.data(), kM);
          p.ref->k[f](in[f].data(), b.data(), kM);
        } else {
          p.vec->k[f](bc[f].data(), a4.data(), 4 * kM);
          p.ref->k[f](bc[f].data(), b4.data(), 4 * kM);
          for (size_t i = 0; i < kM; ++i) {
            a[i] = a4[4 * i];
            b[i] = b4[4 * i];
          }
        }
        std::printf(" %15s", cell(Compare(a, b)).c_str());
      }
      std::printf("\n");
    }
  }
  std::fflush(stdout);
}

// ---- benchmarks ---------------------------------------------------------------------

alignas(64) double g_in[kNumFn][kN];
alignas(64) double g_out[kN];

void FillBenchInputs() {
  std::mt19937_64 rng(12345);
  for (int f = 0; f < kNumFn; ++f) {
    std::uniform_real_distribution<double> dist(kLo[f], kHi[f]);
    for (size_t i = 0; i < kN; ++i) g_in[f][i] = dist(rng);
  }
}

void RunKernel(benchmark::State& state, Kernel k, int fn) {
  const double* in = g_in[fn];
  for (auto _ : state) {
    k(in, g_out, kN);
    benchmark::DoNotOptimize(g_out);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kN));
  state.counters["per_elem"] = benchmark::Counter(
      static_cast<double>(kN),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void RegisterAll() {
  for (int f = 0; f < kNumFn; ++f) {
    for (const Impl* impl : kBenchImpls) {
      if (impl->k[f] == nullptr) continue;
      const std::string name = std::string(kFnName[f]) + "/" + impl->name;
      benchmark::RegisterBenchmark(name.c_str(), RunKernel, impl->k[f], f);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool skip_identity = false;
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--skip_identity") == 0) {
      skip_identity = true;
    } else {
      argv[out++] = argv[i];
    }
  }
  argc = out;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  FillBenchInputs();
  if (!skip_identity) RunIdentityChecks();
  RegisterAll();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
