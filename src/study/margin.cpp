#include "quadmc/study/margin.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "quadmc/sim/metric.hpp"
#include "quadmc/sim/plant_info.hpp"
#include "quadmc/sim/status.hpp"
#include "quadmc/sim/suggestion.hpp"
#include "quadmc/study/parameters.hpp"
#include "quadmc/study/study_summary.hpp"

namespace quadmc {

bool Criterion::holds(double v) const {
  if (std::isnan(v)) return false;
  if (op == "<=") return v <= threshold;
  if (op == "<") return v < threshold;
  if (op == ">=") return v >= threshold;
  return v > threshold;
}

bool split_comparison(const std::string& text, Comparison& out, std::string& why) {
  const std::string t = trim(text);
  std::size_t pos = std::string::npos;
  for (const char* o : {"<=", ">=", "<", ">"}) {
    pos = t.find(o);
    if (pos != std::string::npos) {
      out.op = o;
      break;
    }
  }
  if (pos == std::string::npos) {
    why = "no comparison operator (<=, <, >=, >)";
    return false;
  }
  out.lhs = trim(t.substr(0, pos));
  out.rhs = trim(t.substr(pos + out.op.size()));
  if (out.rhs.find_first_of("<>=") != std::string::npos) {
    why = "more than one comparison";
    return false;
  }
  return true;
}

Criterion parse_criterion(const std::string& text, PlantKind p,
                          const std::string& where) {
  Criterion c;
  const std::string t = trim(text);
  auto fail = [&](const std::string& why) {
    throw ConfigError(where + " '" + t + "': " + why +
                      " (examples: 'failure_rate <= 0.05', 'p95(pos_tail_max) <= 0.2')");
  };
  Comparison cmp;
  std::string why;
  if (!split_comparison(t, cmp, why)) fail(why);
  c.op = cmp.op;
  const std::string& lhs = cmp.lhs;
  const std::string& rhs = cmp.rhs;
  try {
    c.threshold = parse_real(where, rhs);
  } catch (const ConfigError&) {
    fail("'" + rhs + "' is not a number");
  }
  if (lhs == "failure_rate") {
    c.stat = Criterion::Stat::kFailureRate;
    if (c.threshold < 0.0 || c.threshold > 1.0)
      fail("a failure rate threshold must be in [0, 1]");
  } else {
    const auto open = lhs.find('(');
    if (open == std::string::npos || lhs.back() != ')') {
      fail("left side must be failure_rate or STAT(metric)");
    }
    const std::string stat = trim(lhs.substr(0, open));
    c.metric = trim(lhs.substr(open + 1, lhs.size() - open - 2));
    if (stat == "median") {
      c.stat = Criterion::Stat::kQuantile;
      c.quantile = 0.5;
    } else if (stat == "mean") {
      c.stat = Criterion::Stat::kMean;
    } else if (stat == "min") {
      c.stat = Criterion::Stat::kMin;
    } else if (stat == "max") {
      c.stat = Criterion::Stat::kMax;
    } else if (stat.size() >= 2 && stat[0] == 'p' &&
               std::all_of(stat.begin() + 1, stat.end(), ::isdigit)) {
      const int q = std::stoi(stat.substr(1));
      if (q < 1 || q > 99) fail("percentile must be p1 ... p99");
      c.stat = Criterion::Stat::kQuantile;
      c.quantile = q / 100.0;
    } else {
      fail("unknown statistic '" + stat + "' (pNN, median, mean, min, max)");
    }
    MetricColumn col;
    std::string unknown;
    if (!find_summary_column(p, c.metric, col, &unknown)) fail(unknown);
  }
  std::ostringstream os;
  os << lhs << " " << c.op << " " << format_real(c.threshold);
  c.text = os.str();
  return c;
}

double criterion_statistic(const Criterion& c, PlantKind p, const std::uint8_t* status,
                           const double* metrics, std::uint64_t n) {
  const FailureStats f = failure_stats(status, n);
  if (c.stat == Criterion::Stat::kFailureRate) return f.failure_rate;
  int slot = -1;
  MetricDirection dir = MetricDirection::kLower;
  for (const auto& col : summary_columns(p)) {
    if (col.name != c.metric) continue;
    slot = col.slot;
    dir = metric_info(col.metric).direction;
  }
  // A failed sample is the worst value in the metric's declared direction.
  const double worst = dir == MetricDirection::kHigher ? -INFINITY : INFINITY;
  std::vector<double> v;
  for (std::uint64_t i = 0; i < n; ++i) {
    if (excluded_status(status[i])) continue;
    const double x = metrics[i * kMetricSlots + slot];
    v.push_back(status[i] == static_cast<std::uint8_t>(Status::kOk) && !std::isnan(x)
                    ? x
                    : worst);
  }
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  switch (c.stat) {
    case Criterion::Stat::kQuantile:
      return quantile_sorted(v, c.quantile);
    case Criterion::Stat::kMin:
      return v.front();
    case Criterion::Stat::kMax:
      return v.back();
    case Criterion::Stat::kMean: {
      double s = 0.0;
      for (double x : v) s += x;
      return s / static_cast<double>(v.size());
    }
    default:
      return NAN;
  }
}

const char* MarginResult::outcome_name() const {
  switch (outcome) {
    case Outcome::kFound:
      return "found";
    case Outcome::kHoldsEverywhere:
      return "holds_everywhere";
    case Outcome::kFailsEverywhere:
      return "fails_everywhere";
  }
  return "?";
}

MarginResult bisect_margin(const std::function<MarginEvaluation(double)>& eval, double lo,
                           double hi, double tol, int max_evaluations) {
  MarginResult r;
  MarginEvaluation a = eval(lo);
  r.evaluations.push_back(a);
  if (!a.holds) {
    r.outcome = MarginResult::Outcome::kFailsEverywhere;
    r.lo = a;
    return r;
  }
  MarginEvaluation b = eval(hi);
  r.evaluations.push_back(b);
  if (b.holds) {
    r.outcome = MarginResult::Outcome::kHoldsEverywhere;
    r.margin = hi;
    r.lo = b;
    return r;
  }
  while (b.value - a.value > tol) {
    const double mid = 0.5 * (a.value + b.value);
    if (static_cast<int>(r.evaluations.size()) >= max_evaluations || !(mid > a.value) ||
        !(mid < b.value)) {
      r.stopped_early = true;
      break;
    }
    const MarginEvaluation m = eval(mid);
    r.evaluations.push_back(m);
    (m.holds ? a : b) = m;
  }
  r.outcome = MarginResult::Outcome::kFound;
  r.margin = a.value;
  r.lo = a;
  r.hi = b;
  return r;
}

}  // namespace quadmc
