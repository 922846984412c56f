#pragma once
/// @file
/// The instruction-set path of the vector math, chosen once at start (docs/design.md,
/// "Batched engine"): AVX-512 (8 lanes), AVX2 with FMA (4 lanes) or the x86-64 baseline
/// (2 lanes), the best the build has and the CPU and OS support (CPUID and XGETBV), or
/// the one named by the environment variable QUADMC_SIMD = avx512 | avx2 | baseline
/// (capped at that). The paths are Highway's targets AVX3, AVX2 and the static (scalar)
/// target, each unit of vector code compiled once per target (hwy/foreach_target.h). The scalar engine's transcendental functions (math/scalar.hpp) are one
/// lane of the same path, so a sample gives the same bits in either engine.
///
/// Paths with FMA (avx2, avx512) share their results bit for bit; the baseline path
/// rounds the multiply-adds inside the math functions separately, so its last bits differ
/// from theirs (the golden digests are those of an FMA machine).

#include <atomic>
#include <cstddef>

namespace quadmc::simd {

/// An instruction-set path.
enum class Path { kBaseline = 0, kAvx2 = 1, kAvx512 = 2 };

/// Function table of a path's one-lane math (the scalar engine's qm functions).
struct MathTable {
  double (*sin)(double);
  double (*cos)(double);
  double (*tanh)(double);
  double (*exp)(double);
  double (*expm1)(double);
  double (*atan2)(double, double);
  double (*acos)(double);
  double (*asin)(double);
  double (*log)(double);
};

/// The path in use (resolved on first use; thread safe).
Path path();
/// "avx512", "avx2" or "baseline".
const char* path_name(Path p);
/// Lanes of the batch type on path p (8, 4, 2).
int lanes(Path p);
/// True when this build has path p (every path, but the sanitizer and fuzzing builds:
/// the baseline only).
bool built(Path p);
/// True when the CPU and the OS can run path p (whether this build has it or not).
bool cpu_supports(Path p);
/// True when this build has path p and the CPU can run it.
bool supported(Path p);
/// Description of the active path for `quadmc --version`, e.g. "avx2 (4 lanes, FMA)".
const char* describe();

/// The one-lane math of path p (p must be supported).
const MathTable& math_table(Path p);

namespace detail {
/// The active table; starts at a resolver that picks the path on first call.
extern std::atomic<const MathTable*> active_math;
}  // namespace detail

/// The active path's one-lane math.
inline const MathTable& math() {
  return *detail::active_math.load(std::memory_order_relaxed);
}

/// Which function apply_lanes evaluates.
enum class Function { kSin, kCos, kTanh, kExp, kExpm1, kAtan2, kAcos, kAsin, kLog };
/// Evaluates f on path p, W lanes at a time (the batch form; the last n mod W values one
/// lane at a time). atan2 takes y from x and x from x2. For the lane-identity tests.
void apply_lanes(Path p, Function f, const double* x, const double* x2, double* out,
                 std::size_t n);

}  // namespace quadmc::simd
