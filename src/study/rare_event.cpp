#include "quadmc/study/rare_event.hpp"

#include <cmath>
#include <limits>

#include "quadmc/sim/plant_info.hpp"
#include "quadmc/sim/status.hpp"
#include "quadmc/study/margin.hpp"
#include "quadmc/study/parameters.hpp"

namespace quadmc {

namespace {

// The columns of plant p the failure score uses (nullptr when the plant has none).
const MetricColumn* find_column(const std::vector<MetricColumn>& cols, Metric m) {
  for (const auto& c : cols)
    if (c.metric == m) return &c;
  return nullptr;
}

bool failed(Status s) {
  return s != Status::kOk && !excluded_status(static_cast<std::uint8_t>(s));
}

}  // namespace

double RareEvent::threshold() const {
  if (failure) return 1.0;
  // The severity is compared as s >= b: a strict comparison takes the next double, so
  // that an atom at x (a metric exactly 0 in most runs) is outside `METRIC > x`.
  const double b = op[0] == '>' ? value : -value;
  return op.size() == 1 ? std::nextafter(b, INFINITY) : b;
}

std::string RareEvent::severity_name() const {
  if (failure) return "failure score";
  return op[0] == '>' ? column.name : "-" + column.name;
}

RareEvent parse_rare_event(const std::string& text, PlantKind p) {
  RareEvent e;
  const std::string t = trim(text);
  auto fail = [&](const std::string& why) {
    throw ConfigError("--event '" + t + "': " + why +
                      " (examples: 'failure', 'pos_rms > 0.5', 'r33_min < 0.3')");
  };
  if (t == "failure") {
    const auto all = metric_columns(p);
    if (!find_column(all, Metric::kPosMax) && !find_column(all, Metric::kR33Min))
      fail("plant " + plant_name(p) +
           " has no failure score (neither pos_max nor r33_min): use a metric event");
    e.failure = true;
    e.text = "failure";
    return e;
  }
  e.failure = false;
  Comparison cmp;
  std::string why;
  if (!split_comparison(t, cmp, why))
    fail(why == "more than one comparison" ? why : "not 'failure' and " + why);
  e.op = cmp.op;
  const std::string& lhs = cmp.lhs;
  const std::string& rhs = cmp.rhs;
  if (rhs.empty()) fail("no threshold after '" + e.op + "'");
  try {
    e.value = parse_real("--event", rhs);
  } catch (const ConfigError&) {
    fail("'" + rhs + "' is not a finite number");
  }
  if (!std::isfinite(e.value)) fail("'" + rhs + "' is not a finite number");
  std::string unknown;
  if (!find_summary_column(p, lhs, e.column, &unknown)) fail(unknown);
  e.text = lhs + " " + e.op + " " + format_real(e.value);
  return e;
}

double failure_score(const Scenario& sc, const SimulationResult& r) {
  if (excluded_status(static_cast<std::uint8_t>(r.status))) return NAN;
  if (r.status == Status::kNonfinite || r.status == Status::kSingular ||
      r.status == Status::kError)
    return INFINITY;
  const auto cols = metric_columns(sc.plant);
  double s = 0.0;
  if (const MetricColumn* c = find_column(cols, Metric::kPosMax)) {
    const double x = r.metrics[static_cast<std::size_t>(c->slot)];
    if (!std::isnan(x)) s = std::fmax(s, x / sc.fail.position_m);
  }
  if (sc.fail.overturn)
    if (const MetricColumn* c = find_column(cols, Metric::kR33Min)) {
      const double x = r.metrics[static_cast<std::size_t>(c->slot)];
      if (!std::isnan(x)) s = std::fmax(s, 1.0 - x);
    }
  if (failed(r.status)) return std::fmax(s, 1.0);
  return std::fmin(s, std::nextafter(1.0, 0.0));
}

double rare_severity(const RareEvent& e, const Scenario& sc, const SimulationResult& r) {
  if (e.failure) return failure_score(sc, r);
  if (excluded_status(static_cast<std::uint8_t>(r.status))) return NAN;
  const MetricDirection dir = metric_info(e.column.metric).direction;
  const double worst = dir == MetricDirection::kHigher ? -INFINITY : INFINITY;
  // A failed run, or a metric the run leaves undefined (a never-settled settle_time_s),
  // is the worst value, as in the criteria (criterion_statistic).
  const double m = r.metrics[static_cast<std::size_t>(e.column.slot)];
  const double x = r.status == Status::kOk && !std::isnan(m) ? m : worst;
  return e.op[0] == '>' ? x : -x;
}

}  // namespace quadmc
