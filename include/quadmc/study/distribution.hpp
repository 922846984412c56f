#pragma once
/// @file
/// Distributions of sampled parameters (contract: docs/design.md, "Study configuration"),
/// parsed from the text of a `[sample]` entry, e.g. `vehicle.mass =
/// scale_uniform(0.8, 1.2)`.
///
/// Text forms (whitespace is allowed anywhere between tokens):
///
/// | form | meaning | constraints |
/// |---|---|---|
/// | `fixed(x)` | the constant x | |
/// | `uniform(a,b)` | U(a, b) | a < b |
/// | `normal(mu,sigma)` | N(mu, sigma^2) | sigma > 0 |
/// | `truncnormal(mu,sigma,a,b)` | N(mu, sigma^2) restricted to [a, b] | sigma > 0, a < b
/// | | `lognormal(mu,sigma)` | exp(N(mu, sigma^2)) (parameters of the underlying normal)
/// | sigma > 0 | | `loguniform(a,b)` | exp(U(log a, log b)) | 0 < a < b | |
/// `choice(v1,v2,...)` | one of the values, equal probabilities | at least one value |
///
/// Every form also exists with a `scale_` prefix (`scale_uniform(0.8, 1.2)`): the drawn
/// value then multiplies the parameter's nominal value.
///
/// A draw is the inverse CDF applied to a uniform number u in (0,1), so that any sampler
/// (random, Latin hypercube, Sobol) can drive it.

#include <array>
#include <string>
#include <vector>

namespace quadmc {

/// Family of a distribution (without the `scale_` prefix).
enum class DistKind {
  kFixed,        ///< fixed(x): params {x}
  kUniform,      ///< uniform(a,b): params {a, b}
  kNormal,       ///< normal(mu,sigma): params {mu, sigma}
  kTruncNormal,  ///< truncnormal(mu,sigma,a,b): params {mu, sigma, a, b}
  kLogNormal,    ///< lognormal(mu,sigma): params {mu, sigma} of the underlying normal
  kLogUniform,   ///< loguniform(a,b): params {a, b}
  kChoice,       ///< choice(v1,...): the values are in Distribution::values
};

/// A parsed distribution. Build it with parse_distribution(); a value-initialised
/// Distribution is `fixed(0)`. Immutable after parsing, so concurrent const use from any
/// number of threads is safe.
struct Distribution {
  DistKind kind{DistKind::kFixed};  ///< family
  /// Parameters in the order of the text form (unused entries are 0); in the units of the
  /// parameter (scale forms: dimensionless factors; lognormal: log units).
  std::array<double, 4> params{};
  bool scale{false};           ///< `scale_` form: sample() returns nominal * draw
  std::vector<double> values;  ///< kChoice: the candidate values (at least one)
  std::string source;          ///< the text as given to parse_distribution (trimmed)

  /// Maps u in (0,1) to a value by the inverse CDF of the distribution (choice: value
  /// floor(u k), clamped to the last one). Scale forms return `nominal * draw`; the
  /// other forms ignore `nominal`. u outside [1e-16, 1 - 1e-16] (the contract is u in
  /// (0,1); NaN counts as below) is clamped to that interval. Non-decreasing in u for
  /// every family but choice (which follows the order of its values). uniform,
  /// truncnormal and loguniform draws always lie in [a, b]. The result is in the
  /// parameter's units (those of `nominal` for scale forms). Pure and thread safe.
  double sample(double u, double nominal) const;

  /// Canonical text, e.g. `scale_uniform(0.8, 1.2)`; numbers are printed with the
  /// shortest representation that parses back to the same double, so
  /// `parse_distribution(key, d.text())` reproduces this distribution exactly.
  std::string text() const;

  /// True for the `scale_` forms (the draw multiplies the nominal value).
  bool is_scale() const { return scale; }
};

/// Parses a distribution from `text` (see the table above). `key` is the config key the
/// text belongs to and is used only for messages.
///
/// Throws ConfigError whose message names `key` and the offending text and says what is
/// wrong: an empty text, an unknown name (with the nearest known name suggested when one
/// is close), a missing `(` or `)`, text after `)`, a wrong number of parameters, a
/// parameter that is not a finite number, an empty choice list, or violated constraints
/// (e.g. "uniform(2,1): lower bound must be below upper bound", "normal(0,-1): sigma
/// must be > 0"). Thread safe.
Distribution parse_distribution(const std::string& key, const std::string& text);

/// Every distribution family as written in a config, e.g. "uniform(a, b)", in the order
/// of the table above (`quadmc list`); each also takes the `scale_` prefix.
std::vector<std::string> distribution_signatures();

}  // namespace quadmc
