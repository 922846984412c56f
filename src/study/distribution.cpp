#include "quadmc/study/distribution.hpp"

#include <algorithm>
#include <boost/math/distributions/lognormal.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "quadmc/study/parameters.hpp"

namespace quadmc {

namespace {

// Compute in double (no promotion to long double): faster, and the same precision on
// every platform instead of depending on the width of long double.
using Policy =
    boost::math::policies::policy<boost::math::policies::promote_double<false>>;
using Normal = boost::math::normal_distribution<double, Policy>;
using LogNormal = boost::math::lognormal_distribution<double, Policy>;

constexpr double kUMin = 1e-16;
constexpr double kUMax = 1.0 - 1e-16;
constexpr const char* kScalePrefix = "scale_";

struct FamilyInfo {
  DistKind kind;
  const char* name;
  int arity;  // -1: one or more (choice)
  const char* signature;
};

constexpr FamilyInfo kFamilies[] = {
    {DistKind::kFixed, "fixed", 1, "(x)"},
    {DistKind::kUniform, "uniform", 2, "(a, b)"},
    {DistKind::kNormal, "normal", 2, "(mu, sigma)"},
    {DistKind::kTruncNormal, "truncnormal", 4, "(mu, sigma, a, b)"},
    {DistKind::kLogNormal, "lognormal", 2, "(mu, sigma)"},
    {DistKind::kLogUniform, "loguniform", 2, "(a, b)"},
    {DistKind::kChoice, "choice", -1, "(v1, v2, ...)"},
};

const FamilyInfo& family(DistKind kind) {
  for (const auto& f : kFamilies) {
    if (f.kind == kind) return f;
  }
  return kFamilies[0];
}

[[noreturn]] void fail(const std::string& key, const std::string& text,
                       const std::string& what) {
  throw ConfigError("config key '" + key + "': '" + text + "': " + what);
}

// Whole-string finite number, or false.
bool to_number(const std::string& s, double& out) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return false;
  out = v;
  return true;
}

std::string ordinal(std::size_t i) {
  static const char* const kNames[] = {"first", "second", "third", "fourth"};
  return i < 4 ? kNames[i] : "parameter " + std::to_string(i + 1);
}

// Mills ratio R(x) = Q(x) / phi(x) for x >= 30 by its asymptotic series; the first
// omitted term, 945 / x^10, is below 2e-12 relative.
double mills_far(double x) {
  const double t = 1.0 / (x * x);
  return (1.0 - t * (1.0 - t * (3.0 - t * (15.0 - t * 105.0)))) / x;
}

// log Q(x) for x >= 30, where Q(x) itself may underflow.
double log_upper_tail_far(double x) {
  constexpr double kHalfLog2Pi = 0.91893853320467274178;
  return -0.5 * x * x - kHalfLog2Pi + std::log(mills_far(x));
}

// Standard normal restricted to [lo, hi] with 0 <= lo < hi: inverse CDF at u, computed
// with upper-tail probabilities Q(x) = 1 - Phi(x), which keep full relative precision
// far in the tail (Phi(lo) would round to 1).
double upper_tail_truncated(double lo, double hi, double u) {
  if (lo < 30.0) {
    const Normal n01;
    const double qlo = boost::math::cdf(boost::math::complement(n01, lo));
    const double qhi = boost::math::cdf(boost::math::complement(n01, hi));
    const double q = qlo - u * (qlo - qhi);  // Q(lo) > 4e-198: no underflow
    if (!(q > 0.0)) return hi;
    return std::clamp(boost::math::quantile(boost::math::complement(n01, q)), lo, hi);
  }
  // lo >= 30: Q(lo) < 5e-198 and underflows beyond lo ~ 38, so solve
  // log Q(x) = log Q(lo) + log(1 - u (1 - Q(hi)/Q(lo))) in log space.
  const double llo = log_upper_tail_far(lo);
  const double target = llo + std::log1p(u * std::expm1(log_upper_tail_far(hi) - llo));
  // Start: exact inverse for the density (x/lo) phi(x), within ~1/lo^3 of the answer.
  const double d = 0.5 * (hi - lo) * (hi + lo);
  double x =
      std::clamp(std::sqrt(lo * lo - 2.0 * std::log1p(u * std::expm1(-d))), lo, hi);
  // Newton on log Q(x) - target, whose derivative is -1/R(x); converges in 2-3 steps.
  for (int it = 0; it < 6; ++it) {
    const double step = (log_upper_tail_far(x) - target) * mills_far(x);
    x = std::clamp(x + step, lo, hi);
    if (std::abs(step) <= 1e-15 * x) break;
  }
  return x;
}

// Standard normal restricted to [al, be], al < be: inverse CDF at u in (0,1).
double truncated_standard(double al, double be, double u) {
  if (be - al < 1e-7) {
    // The density is constant to better than 1e-5 relative over so narrow an interval
    // (for |x| < 100), and the CDF difference would be dominated by rounding.
    return std::clamp(al + u * (be - al), al, be);
  }
  if (al >= 0.0) return upper_tail_truncated(al, be, u);
  if (be <= 0.0) return -upper_tail_truncated(-be, -al, 1.0 - u);
  // The interval contains 0: both CDF values are within [Phi(al), Phi(be)] around 1/2 and
  // their difference is at least Phi(min(-al, be)) - 1/2, so no cancellation.
  const Normal n01;
  const double pa = boost::math::cdf(n01, al);
  const double pb = boost::math::cdf(n01, be);
  const double p = pa + u * (pb - pa);
  if (!(p > 0.0)) return al;
  if (!(p < 1.0)) return be;
  return std::clamp(boost::math::quantile(n01, p), al, be);
}

}  // namespace

double Distribution::sample(double u, double nominal) const {
  // NaN maps to the lower clamp (std::clamp would propagate it).
  u = (u >= kUMin) ? std::min(u, kUMax) : kUMin;
  double x = 0.0;
  switch (kind) {
    case DistKind::kFixed:
      x = params[0];
      break;
    case DistKind::kUniform:
      x = std::clamp(params[0] + u * (params[1] - params[0]), params[0], params[1]);
      break;
    case DistKind::kNormal:
      x = params[0] + params[1] * boost::math::quantile(Normal(), u);
      break;
    case DistKind::kTruncNormal: {
      const double mu = params[0], sigma = params[1], a = params[2], b = params[3];
      const double z = truncated_standard((a - mu) / sigma, (b - mu) / sigma, u);
      x = std::clamp(mu + sigma * z, a, b);
      break;
    }
    case DistKind::kLogNormal:
      x = boost::math::quantile(LogNormal(params[0], params[1]), u);
      break;
    case DistKind::kLogUniform: {
      const double la = std::log(params[0]), lb = std::log(params[1]);
      x = std::clamp(std::exp(la + u * (lb - la)), params[0], params[1]);
      break;
    }
    case DistKind::kChoice: {
      if (values.empty()) return 0.0;  // not produced by parse_distribution
      const std::size_t k = values.size();
      const auto idx = static_cast<std::size_t>(u * static_cast<double>(k));
      x = values[std::min(idx, k - 1)];
      break;
    }
  }
  return scale ? nominal * x : x;
}

std::string Distribution::text() const {
  const FamilyInfo& f = family(kind);
  std::string out = scale ? kScalePrefix : "";
  out += f.name;
  out += '(';
  if (kind == DistKind::kChoice) {
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (i) out += ", ";
      out += format_real(values[i]);
    }
  } else {
    for (int i = 0; i < f.arity; ++i) {
      if (i) out += ", ";
      out += format_real(params[static_cast<std::size_t>(i)]);
    }
  }
  out += ')';
  return out;
}

std::vector<std::string> distribution_signatures() {
  std::vector<std::string> out;
  for (const auto& f : kFamilies) out.push_back(std::string(f.name) + f.signature);
  return out;
}

Distribution parse_distribution(const std::string& key, const std::string& text) {
  const std::string t = trim(text);
  if (t.empty()) {
    fail(key, t, "empty distribution, expected e.g. uniform(0, 1) or fixed(2)");
  }

  // Name: identifier characters up to '(' or whitespace.
  std::size_t pos = 0;
  while (pos < t.size() &&
         (std::isalnum(static_cast<unsigned char>(t[pos])) || t[pos] == '_')) {
    ++pos;
  }
  const std::string name = t.substr(0, pos);
  double number = 0.0;
  if (to_number(t, number)) {
    fail(key, t, "a bare number is not a distribution; write fixed(" + t + ")");
  }
  if (name.empty()) {
    fail(key, t, "expected a distribution name such as uniform(a, b)");
  }

  const bool scale = name.rfind(kScalePrefix, 0) == 0;
  const std::string base =
      scale ? name.substr(std::char_traits<char>::length(kScalePrefix)) : name;
  const FamilyInfo* fam = nullptr;
  for (const auto& f : kFamilies) {
    if (base == f.name) fam = &f;
  }
  if (fam == nullptr) {
    std::vector<std::string> known;
    std::string list;
    for (const auto& f : kFamilies) {
      known.emplace_back(f.name);
      known.push_back(std::string(kScalePrefix) + f.name);
      list += std::string(list.empty() ? "" : ", ") + f.name;
    }
    std::string what = "unknown distribution '" + name + "'";
    const std::string best = nearest(name, known);
    if (!best.empty()) what += " (did you mean '" + best + "'?)";
    what += "; known: " + list + ", each also with a scale_ prefix";
    fail(key, t, what);
  }

  while (pos < t.size() && std::isspace(static_cast<unsigned char>(t[pos]))) ++pos;
  if (pos == t.size() || t[pos] != '(') {
    fail(key, t, "expected '(' after '" + name + "', e.g. " + name + fam->signature);
  }
  const std::size_t close = t.find(')', pos + 1);
  if (close == std::string::npos) {
    fail(key, t,
         "missing ')'" + std::string(t.find(',') == std::string::npos
                                         ? " (in an INI file ';' or '#' after a space "
                                           "starts a comment: separate parameters by ',')"
                                         : ""));
  }
  const std::string rest = trim(t.substr(close + 1));
  if (!rest.empty()) fail(key, t, "unexpected text '" + rest + "' after ')'");

  const std::string inner = trim(t.substr(pos + 1, close - pos - 1));
  std::vector<std::string> args;
  if (!inner.empty()) args = split_list(inner);

  if (fam->arity < 0) {
    if (args.empty()) fail(key, t, "choice needs at least one value");
  } else if (static_cast<int>(args.size()) != fam->arity) {
    const bool semicolon = inner.find(';') != std::string::npos;
    fail(key, t,
         name + " takes " + std::to_string(fam->arity) +
             (fam->arity == 1 ? " parameter " : " parameters ") + fam->signature +
             ", got " + std::to_string(args.size()) +
             (semicolon ? " (parameters are separated by ',', not ';'; in an INI file "
                          "';' after a space starts a comment)"
                        : ""));
  }

  std::vector<double> v(args.size());
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i].empty()) fail(key, t, ordinal(i) + " parameter is empty");
    if (!to_number(args[i], v[i])) {
      fail(key, t, ordinal(i) + " parameter '" + args[i] + "' is not a finite number");
    }
  }

  Distribution d;
  d.kind = fam->kind;
  d.scale = scale;
  d.source = t;
  if (fam->kind == DistKind::kChoice) {
    d.values = v;
  } else {
    std::copy(v.begin(), v.end(), d.params.begin());
  }

  const auto& p = d.params;
  switch (d.kind) {
    case DistKind::kFixed:
    case DistKind::kChoice:
      break;
    case DistKind::kUniform:
      if (!(p[0] < p[1])) fail(key, t, "lower bound must be below upper bound");
      break;
    case DistKind::kNormal:
    case DistKind::kLogNormal:
      if (!(p[1] > 0.0)) fail(key, t, "sigma must be > 0");
      break;
    case DistKind::kTruncNormal:
      if (!(p[1] > 0.0)) fail(key, t, "sigma must be > 0");
      if (!(p[2] < p[3])) fail(key, t, "lower bound must be below upper bound");
      break;
    case DistKind::kLogUniform:
      if (!(p[0] > 0.0)) fail(key, t, "lower bound must be > 0");
      if (!(p[0] < p[1])) fail(key, t, "lower bound must be below upper bound");
      break;
  }
  return d;
}

}  // namespace quadmc
