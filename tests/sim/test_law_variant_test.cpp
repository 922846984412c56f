// The extension point (docs/design.md, "Variant registry"): an attitude law that exists
// only in this test, a PD on the attitude outputs (u = -L1 e - L3 e', no integral, no
// model), joins the registry from here (register_variant: not the product's
// registry.def) as the quadrotor variant rteel+pd_test. Its translation unit is made as
// the generated ones are (this file includes sim/variant.hpp), so it gets the scalar
// engine and the batched engine on every instruction-set path: both run *this* law (its
// first torque is the PD's, by hand) and agree bit for bit, traces included.

#include <gtest/gtest.h>

#include <cstdlib>

#include "quadmc/control/attitude_backstepping.hpp"
#include "quadmc/control/translational/robust_teel.hpp"
#include "sim/controllers/cascade.hpp"
#include "sim/plants/quadrotor.hpp"

namespace quadmc::test_law {

/// u = -L1 (.) e - L3 (.) e'.
struct Pd {
  static constexpr const char* kName = "pd_test";
  static constexpr const char* kGainUnit = "1";
  template <class S>
  static Vec3<S> initial_gain(const AttitudeGainsT<S>&, const Vec3<S>&) {
    return Vec3<S>::Constant(S(NAN));
  }
  template <class S>
  static Vec3<S> command(const BacksteppingTermsT<S>& t, const AttitudeGainsT<S>& g,
                         const Vec3<S>&, const Vec3<S>&) {
    return -g.lambda1.cwiseProduct(t.e) - g.lambda3.cwiseProduct(t.e_dot);
  }
  template <class S>
  static void update(Vec3<S>&, const BacksteppingTermsT<S>&, const AttitudeGainsT<S>&,
                     double) {}
};

}  // namespace quadmc::test_law

#define QUADMC_VARIANT_PLANT ::quadmc::QuadrotorPlant
#define QUADMC_VARIANT_CONTROLLER \
  ::quadmc::Cascade<::quadmc::translational::RobustTeel, ::quadmc::test_law::Pd>
#define QUADMC_VARIANT_ENTRY quadmc_test_variant_rteel_pd
#include "sim/variant.hpp"

#include "quadmc/math/simd.hpp"
#include "support/engine_lanes.hpp"

namespace quadmc {
namespace {

// Registered once, before the tests run (they may run in any order).
const Variant& pd_variant() {
  static const Variant v = [] {
    register_variant(quadmc_test_variant_rteel_pd());
    return parse_variant(PlantKind::kQuadrotor, "rteel+pd_test");
  }();
  return v;
}

TEST(TestLawVariant, IsRegisteredFromTheTestAfterTheProductsVariants) {
  const Variant& v = pd_variant();
  const std::vector<std::string> names = variant_names(PlantKind::kQuadrotor);
  EXPECT_EQ(names.back(), "rteel+pd_test");
  EXPECT_EQ(v.index, names.size() - 1);
  EXPECT_TRUE(batched_variant(v));
  EXPECT_THROW(register_variant(quadmc_test_variant_rteel_pd()), std::invalid_argument);
}

TEST(TestLawVariant, RunsThePdLawItselfByHand) {
  // At t = 0 on the hover reference, tilted and spinning: the first torque is
  // J0 (.) (-L1 e - L3 e') of the backstepping terms there (the filter starts at rest on
  // b3d, chi = 0), not another law's.
  Scenario sc;
  sc.sim.duration_s = 0.5;
  sc.initial.euler_rad = {0.2, -0.1, 0.3};
  sc.initial.omega_mode = OmegaInit::kValue;
  sc.initial.omega_rad_s = {0.5, -0.4, 0.3};
  sc.validate();
  Trace tr;
  const SimulationResult r = simulate(sc, pd_variant(), &tr);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  const auto& torque = tr.find("torque")->data;
  const Eigen::Vector3d first(torque[0], torque[1], torque[2]);
  // The backstepping terms at t = 0, by the same kernels.
  const auto x = QuadrotorPlant::body_initial_state(sc);
  const Eigen::Matrix3d R =
      Eigen::Map<const Eigen::Quaterniond>(x.data() + 6).toRotationMatrix();
  const Eigen::Vector3d w = x.segment<3>(10);
  const ReferencePoint ref = evaluate_trajectory(sc.trajectory, 0.0);
  const Eigen::Vector3d chi = Eigen::Vector3d::Zero(), e_p = x.segment<3>(0) - ref.p,
                        e_v = x.segment<3>(3) - ref.v;
  const TranslationalCommand<double> tc = translational_command<translational::RobustTeel>(
      sc.translational, sc.nominal.mass_kg, chi, e_p, e_v, ref.a);
  AttitudeReference aref;
  aref.eta << tc.b3d.head<2>(), ref.yaw;  // the filter at rest on b3d
  aref.eta_dot << 0.0, 0.0, ref.yaw_rate;
  aref.eta_ddot << 0.0, 0.0, ref.yaw_acc;
  const BacksteppingTerms bt =
      backstepping_terms(R, w, Eigen::Vector3d::Zero(), aref, sc.attitude);
  const Eigen::Vector3d u =
      -sc.attitude.lambda1.cwiseProduct(bt.e) - sc.attitude.lambda3.cwiseProduct(bt.e_dot);
  const Eigen::Vector3d expect = sc.nominal.inertia_kgm2.cwiseProduct(u);
  EXPECT_GT(expect.norm(), 1e-3);
  EXPECT_NEAR((first - expect).norm(), 0.0, 1e-15 * expect.norm())
      << first.transpose() << " vs " << expect.transpose();
  // Another law gives another run.
  const SimulationResult bs =
      simulate(sc, parse_variant(PlantKind::kQuadrotor, "rteel+bs"));
  EXPECT_NE(r.metrics[metric_offset(Metric::kPosRms)],
            bs.metrics[metric_offset(Metric::kPosRms)]);
}

TEST(TestLawVariant, BothEnginesGiveTheSameBitsOnEveryFeature) {
  const char* want = std::getenv("QUADMC_SIMD");
  if (want && *want && std::string(want) != simd::path_name(simd::path()))
    GTEST_SKIP() << "path " << want << " not available here";
  const int w = batch_width();
  for (const test::Feature& f : test::quadrotor_features())
    for (int n : {w, 1}) {
      const std::vector<Scenario> s = test::lanes(PlantKind::kQuadrotor, n, &f);
      test::expect_batch_equals_scalar(s, pd_variant(), true, f.name);
    }
}

}  // namespace
}  // namespace quadmc
