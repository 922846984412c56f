#pragma once
/// @file
/// Samplers of the unit hypercube for Monte Carlo studies (contract: docs/design.md,
/// "Study configuration"): `random` (counter-based pseudo-random), `lhs` (Latin
/// hypercube) and `sobol` (Boost's Sobol sequence with a random digital shift). Sample
/// i's point is a pure function of (sampler, master seed, i, dims) — and of N for `lhs` —
/// so it does not depend on the thread count, the shard, or the order in which samples
/// are evaluated.
///
/// Every generator here is integer arithmetic on 64-bit words (splitmix64 mixing), so the
/// points are bit-identical on every platform and compiler; no std:: distribution is
/// used.

#include <cstdint>
#include <string>
#include <vector>

namespace quadmc {

/// Sampling scheme of a study (`study.sampler`).
enum class SamplerKind {
  kRandom,  ///< independent uniform points, counter-based (independent of N)
  kLhs,     ///< Latin hypercube: each of the N strata of every dimension holds one point
  kSobol,   ///< Sobol low-discrepancy sequence (Joe-Kuo directions), digitally shifted
  /// Saltelli's design for Sobol indices (`quadmc sensitivity`; docs/design.md,
  /// "Sensitivity indices"): the blocks A, B, AB_1 .. AB_k of N rows each, built by
  /// SampleGenerator from a 2d-dimensional `sobol` point per row. Not a Sampler kind:
  /// Sampler's constructor refuses it.
  kSaltelli,
};

/// Parses `random`, `lhs`, `sobol` or `saltelli` (surrounding whitespace ignored). Throws
/// ConfigError naming `study.sampler` and the value otherwise. Thread safe.
SamplerKind parse_sampler(const std::string& name);

/// Config spelling of a sampler: "random", "lhs", "sobol" or "saltelli".
const char* sampler_name(SamplerKind kind);

/// Every sampler's config spelling, in enum order (`quadmc list`, messages).
const std::vector<std::string>& sampler_names();

/// Largest number of dimensions the `sobol` sampler supports (that of Boost's default
/// Sobol table, 3667 in Boost 1.74).
int sobol_max_dims();

/// Seed of sample `index` derived from the study's master seed: a pure function, a
/// bijection of `index` for a fixed master seed (distinct indices give distinct seeds)
/// built from splitmix64 mixing. Portable and thread safe.
std::uint64_t sample_seed(std::uint64_t master_seed, std::uint64_t index);

/// Generator of the uniform points u_i in (0,1)^dims, i = 0..n-1, of a study.
///
/// Thread safety: immutable after construction; point() is const and touches no shared
/// mutable state, so any number of threads may call it concurrently on one instance.
class Sampler {
 public:
  /// Builds the sampler for `n` samples of `dims` scalar random dimensions each.
  /// `lhs` draws its dimension permutations here (O(n dims) time and 4 n dims bytes);
  /// `sobol` reads the direction numbers of Boost's engine (O(64 dims) words).
  /// dims == 0 is allowed (point() then writes nothing); n == 0 is allowed (no points).
  /// Throws ConfigError naming `study.sampler` and the count if `sobol` is asked for more
  /// than sobol_max_dims() dimensions, naming `study.samples` if `lhs` is asked for more
  /// than 2^32 - 1 samples; std::invalid_argument if dims < 0.
  Sampler(SamplerKind kind, std::uint64_t master_seed, std::uint64_t n, int dims);

  /// Writes the point of sample i to out[0..dims), each coordinate strictly in (0,1).
  /// Precondition: out has room for dims values. Throws std::out_of_range unless i < n.
  /// Pure function of (kind, master seed, i, dims), and of n for `lhs`; for `random`
  /// coordinate j of sample i depends on (master seed, i, j) only (not on n nor dims).
  /// `sobol`: the Sobol point of index i (sobol_unshifted()) with its 64-bit fixed-point
  /// coordinates XORed with a per-dimension word drawn from the seed (random digital
  /// shift). Index 0, the origin, is kept: shifted it is an ordinary point, and the first
  /// 2^m points then form a shifted digital net, exactly balanced in every dyadic
  /// interval of length 2^-m of each coordinate. Thread safe.
  void point(std::uint64_t i, double* out) const;

  /// Convenience overload of point() returning a vector of dims values.
  std::vector<double> point(std::uint64_t i) const;

  /// Test and diagnostics hook for `sobol`: the unshifted Sobol point of index i as
  /// 64-bit fixed-point words (coordinate = word * 2^-64), written to out[0..dims).
  /// Index 0 is the origin; index i >= 1 is the i-th vector produced by a freshly
  /// constructed boost::random::sobol engine (which skips the origin), i.e. the point
  /// selected by `engine.seed(i - 1)`. point(i) is this XORed with the per-dimension
  /// shift words. Precondition: kind() == SamplerKind::kSobol (else std::logic_error).
  /// Defined for any i < 2^64 - 1 (not limited by n). Thread safe.
  void sobol_unshifted(std::uint64_t i, std::uint64_t* out) const;

  SamplerKind kind() const { return kind_; }           ///< sampling scheme
  std::uint64_t master_seed() const { return seed_; }  ///< study seed
  std::uint64_t n() const { return n_; }               ///< number of samples N
  int dims() const { return dims_; }                   ///< dimensions per sample

 private:
  SamplerKind kind_;
  std::uint64_t seed_;
  std::uint64_t n_;
  int dims_;
  std::vector<std::uint32_t> perm_;       // lhs: perm_[j * n + i] = pi_j(i)
  std::vector<std::uint64_t> direction_;  // sobol: direction_[r * dims + j], r < 64
  std::vector<std::uint64_t> shift_;      // sobol: digital shift word per dimension
};

}  // namespace quadmc
