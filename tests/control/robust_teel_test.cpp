// The robust bounded law of dissertation 5.3.2 with the corrected (theorem) sign, on the
// triple integrator: boundedness, disturbance rejection against Teel, the erratum of the
// printed sign, and the sliding band of y3.

#include "quadmc/control/translational/robust_teel.hpp"

#include <gtest/gtest.h>

#include <random>

#include "quadmc/control/nested_saturation.hpp"
#include "quadmc/control/translational/teel.hpp"
#include "quadmc/sim/simulate.hpp"

namespace quadmc {
namespace {

Scenario section53(double amplitude) {
  Scenario sc;
  sc.plant = PlantKind::kIntegrator3;
  sc.sim.duration_s = 60.0;
  const double M[3] = {0.5, 1.4, 4.0}, L[3] = {0.4, 1.2, 3.0}, k[3] = {0.05, 0.03, 0.15};
  for (auto& ax : sc.translational.axis) {
    for (int i = 0; i < 3; ++i) {
      ax.level[i] = {L[i], M[i]};
      ax.k[i] = k[i];
    }
  }
  sc.disturbance.force.amplitude = {amplitude, 0.0, 0.0};
  sc.validate();
  return sc;
}

// Steady max |x_c| over t >= t_from of a traced run.
double steady_max(const Scenario& sc, const std::string& variant, int column,
                  double t_from) {
  Trace tr;
  const SimulationResult r = simulate(sc, parse_variant(sc.plant, variant), &tr);
  EXPECT_EQ(r.status, Status::kOk) << r.message;
  const auto& t = tr.find("t")->data;
  const TraceColumn* c = tr.find(column < 3 ? "x" : "y");
  const int w = c->width, j = column % 3;
  double m = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t_from) m = std::max(m, std::fabs(c->data[i * w + j]));
  return m;
}

TEST(RobustTeel, OutputIsBoundedByM3PlusK3ForEveryState) {
  NestedSaturationParams p;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> big(-1e3, 1e3), small(-2, 2), gain(0.01, 5);
  for (int trial = 0; trial < 20000; ++trial) {
    NestedSaturationAxis g;
    for (int i = 0; i < 3; ++i) {
      const double L = gain(rng), M = L + gain(rng);
      g.level[i] = {L, M};
      g.k[i] = gain(rng);
    }
    p.saturation = trial % 2 ? SaturationKind::kExp : SaturationKind::kHard;
    p.inner_sign = trial % 3 ? InnerSign::kTheorem : InnerSign::kAsPrinted;
    p.switching.kind = static_cast<SwitchingKind>(trial % 3);
    std::uniform_real_distribution<double>& d = trial % 4 ? big : small;
    const double nu =
        nested_saturation<translational::RobustTeel>(d(rng), d(rng), d(rng), g, p).nu;
    EXPECT_LE(std::fabs(nu), g.level[2].M + g.k[2] + 1e-12);
    const double nt =
        nested_saturation<translational::Teel>(d(rng), d(rng), d(rng), g, p).nu;
    EXPECT_LE(std::fabs(nt), g.level[2].M + 1e-12);
  }
}

TEST(RobustTeel, TeelSteadyResponseToSinusoidIsTripleRootGain) {
  // Linear region: x1 = delta / (s+1)^3, |1/(j+1)^3| = 2^{-3/2}.
  const double m = steady_max(section53(0.1), "teel", 0, 40.0);
  EXPECT_NEAR(m, 0.1 / std::pow(2.0, 1.5), 0.01 * 0.1 / std::pow(2.0, 1.5));
}

TEST(RobustTeel, TheoremSignRejectsDisturbanceFiveTimesBetterThanTeel) {
  const Scenario sc = section53(0.1);
  const double teel = steady_max(sc, "teel", 0, 40.0);
  const double robust = steady_max(sc, "rteel", 0, 40.0);
  EXPECT_LT(robust * 5.0, teel) << "teel " << teel << " robust " << robust;
}

TEST(RobustTeel, PrintedSignIsWorseThanTeel_Erratum2) {
  Scenario sc = section53(0.1);
  const double teel = steady_max(sc, "teel", 0, 40.0);
  sc.translational.inner_sign = InnerSign::kAsPrinted;
  const double printed = steady_max(sc, "rteel", 0, 40.0);
  EXPECT_GT(printed, teel) << "teel " << teel << " as_printed " << printed;
}

TEST(RobustTeel, SlidingBandOfY3ShrinksWithSwitchingWidth) {
  // Disturbance bound 0.1 < k3 = 0.15, start inside the linear region (zero state).
  Scenario sc = section53(0.1);
  sc.sim.controller_rate_hz = 10000.0;
  sc.sim.duration_s = 30.0;
  double prev = INFINITY;
  for (double w : {0.05, 0.005, 0.0005}) {
    sc.translational.switching.width = w;
    const double band = steady_max(sc, "rteel", 5, 10.0);  // column 5 = y3
    EXPECT_LT(band, 0.5 * prev) << "width " << w;
    prev = band;
  }
  EXPECT_LT(prev, 1e-3);
}

}  // namespace
}  // namespace quadmc
