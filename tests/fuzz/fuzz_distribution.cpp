// Fuzz harness of the distribution parser: any text is refused with ConfigError or
// gives a distribution whose canonical text parses back to itself, whose draws are
// non-decreasing in u (all families but choice) and, for uniform, truncnormal and
// loguniform, lie in [a, b] (the contract of study/distribution.hpp).

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "quadmc/study/distribution.hpp"
#include "quadmc/study/parameters.hpp"

using namespace quadmc;

namespace {
[[noreturn]] void fail(const std::string& what, const Distribution& d) {
  std::fprintf(stderr, "%s: %s\n", what.c_str(), d.text().c_str());
  std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Distribution d;
  try {
    d = parse_distribution("sample.x", text);
  } catch (const ConfigError&) {
    return 0;
  }
  try {
    if (parse_distribution("sample.x", d.text()).text() != d.text())
      fail("canonical text does not round-trip", d);
  } catch (const ConfigError&) {
    fail("canonical text refused", d);
  }
  const double us[] = {0.0, 1e-300, 1e-12, 0.01, 0.25, 0.5, 0.75, 0.99, 1.0 - 1e-12, 1.0};
  const bool bounded = !d.is_scale() && (d.kind == DistKind::kUniform ||
                                         d.kind == DistKind::kTruncNormal ||
                                         d.kind == DistKind::kLogUniform);
  const double a = d.kind == DistKind::kTruncNormal ? d.params[2] : d.params[0];
  const double b = d.kind == DistKind::kTruncNormal ? d.params[3] : d.params[1];
  double prev = -INFINITY;
  for (double u : us) {
    const double x = d.sample(u, 1.5);
    if (bounded && !(x >= a && x <= b)) fail("draw outside [a, b]", d);
    if (d.kind != DistKind::kChoice && !std::isnan(x)) {
      if (x < prev) fail("draws decrease with u", d);
      prev = x;
    }
  }
  return 0;
}
