// The batch type (math/batch.hpp) runs the kernels on W samples at once, each lane with
// its own gains and vehicle, and every lane gives the bits the double kernel gives for
// that sample: saturations, both translational laws, the attitude backstepping terms and
// every third step with its adaptation, the command filter, the rigid-body derivative
// under RK4 and the disturbance stepper.
#include "quadmc/math/batch.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>

#include "quadmc/control/attitude/abs.hpp"
#include "quadmc/control/attitude/asbs1.hpp"
#include "quadmc/control/attitude/asbs2.hpp"
#include "quadmc/control/attitude/bs.hpp"
#include "quadmc/control/attitude/sbs.hpp"
#include "quadmc/control/geometric/lee.hpp"
#include "quadmc/control/translational/robust_teel.hpp"
#include "quadmc/control/translational/teel.hpp"
#include "quadmc/control/translational_law.hpp"
#include "quadmc/math/rotation.hpp"
#include "sim/batch_gather.hpp"
#include "sim/rk4.hpp"

namespace quadmc {
namespace {

constexpr int W = 4;
using B = qm::Batch<W>;

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b) ||
         (std::isnan(a) && std::isnan(b));
}
#define EXPECT_LANE(batch, i, scalar)          \
  EXPECT_TRUE(same_bits((batch)[i], (scalar))) \
      << #batch << " lane " << i << ": " << (batch)[i] << " vs " << (scalar)

template <class Derived, class Other>
void expect_lanes(const Eigen::MatrixBase<Derived>& b, int i,
                  const Eigen::MatrixBase<Other>& s, const char* what) {
  for (Eigen::Index k = 0; k < s.size(); ++k)
    EXPECT_TRUE(same_bits(b.coeff(k)[i], s.coeff(k)))
        << what << "(" << k << ") lane " << i << ": " << b.coeff(k)[i] << " vs "
        << s.coeff(k);
}

struct Random {
  std::mt19937_64 rng{11};
  double operator()(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  Eigen::Vector3d vec(double lo, double hi) {
    return {(*this)(lo, hi), (*this)(lo, hi), (*this)(lo, hi)};
  }
};

template <class T>
lanes::Of<W, T> pointers(const std::array<T, W>& a) {
  lanes::Of<W, T> p;
  for (int i = 0; i < W; ++i) p[i] = &a[i];
  return p;
}

TEST(Batch, SelectLazyEvaluatesOnlyTheSideEveryLaneTakes) {
  int na = 0, nb = 0;
  const B a_val(2.0), b_val(-3.0);
  const auto a = [&] { return ++na, a_val; };
  const auto b = [&] { return ++nb, b_val; };
  EXPECT_EQ(qm::select_lazy(B::Mask(true), a, b)[1], 2.0);
  EXPECT_EQ(na, 1);
  EXPECT_EQ(nb, 0);
  EXPECT_EQ(qm::select_lazy(B::Mask(false), a, b)[W - 1], -3.0);
  EXPECT_EQ(na, 1);
  EXPECT_EQ(nb, 1);
  B x(0.0);
  x.set(0, 1.0);  // lane 0 selects a, the others b: both sides, blended
  const B r = qm::select_lazy(x > 0.5, a, b);
  EXPECT_EQ(na, 2);
  EXPECT_EQ(nb, 2);
  EXPECT_EQ(r[0], 2.0);
  for (int i = 1; i < W; ++i) EXPECT_EQ(r[i], -3.0);
}

TEST(Batch, ArithmeticComparisonsAndSelectsAreLaneWise) {
  B x, y;
  const double xs[W] = {1.5, -0.0, NAN, -3.0}, ys[W] = {2.0, 0.0, 1.0, -INFINITY};
  for (int i = 0; i < W; ++i) {
    x.set(i, xs[i]);
    y.set(i, ys[i]);
  }
  const B s = x * y + 2.0 / x - y;
  const qm::Mask<B> lt = x < y;
  const B m = qm::select(lt, x, y), mx = qm::fmax(x, y), mn = qm::min(x, y);
  const B a = qm::abs(x), c = qm::copysign(y, x), r = qm::sqrt(qm::abs(y));
  for (int i = 0; i < W; ++i) {
    EXPECT_LANE(s, i, xs[i] * ys[i] + 2.0 / xs[i] - ys[i]);
    EXPECT_EQ(lt[i], xs[i] < ys[i]);
    EXPECT_LANE(m, i, xs[i] < ys[i] ? xs[i] : ys[i]);
    EXPECT_LANE(mx, i, qm::fmax(xs[i], ys[i]));
    EXPECT_LANE(mn, i, qm::min(xs[i], ys[i]));
    EXPECT_LANE(a, i, std::fabs(xs[i]));
    EXPECT_LANE(c, i, std::copysign(ys[i], xs[i]));
    EXPECT_LANE(r, i, std::sqrt(std::fabs(ys[i])));
    EXPECT_EQ(qm::isfinite(x)[i], std::isfinite(xs[i]));
  }
  EXPECT_FALSE(qm::all(lt));
  EXPECT_TRUE(qm::any(lt));
  EXPECT_TRUE(qm::all(qm::Mask<B>(true)));
  EXPECT_FALSE(qm::any(!qm::Mask<B>(true)));
}

TEST(Batch, TranscendentalsAndWrapAreTheScalarFunctionsPerLane) {
  B x;
  const double xs[W] = {0.3, -7.5, 40000.0, 3.5};
  for (int i = 0; i < W; ++i) x.set(i, xs[i]);
  const B s = qm::sin(x), c = qm::cos(x), t = qm::tanh(x), e = qm::exp(-qm::abs(x)),
          at = qm::atan2(x, B(-1.0)), wr = wrap_angle(x);
  for (int i = 0; i < W; ++i) {
    EXPECT_LANE(s, i, qm::sin(xs[i]));
    EXPECT_LANE(c, i, qm::cos(xs[i]));
    EXPECT_LANE(t, i, qm::tanh(xs[i]));
    EXPECT_LANE(e, i, qm::exp(-std::fabs(xs[i])));
    EXPECT_LANE(at, i, qm::atan2(xs[i], -1.0));
    EXPECT_LANE(wr, i, wrap_angle(xs[i]));
  }
}

TEST(Batch, SaturationsWithPerLaneLevels) {
  Random rnd;
  for (SaturationKind kind : {SaturationKind::kExp, SaturationKind::kHard}) {
    SaturationLevelT<B> lv;
    B s;
    std::array<SaturationLevel, W> lvs;
    for (int i = 0; i < W; ++i) {
      lvs[i] = {rnd(0.5, 2.0), 0.0};
      lvs[i].M = i == 1 ? lvs[i].L : lvs[i].L + rnd(0.1, 2.0);  // lane 1: tau = 0
      lv.L.set(i, lvs[i].L);
      lv.M.set(i, lvs[i].M);
      s.set(i, rnd(-4.0, 4.0));
    }
    const B out = saturate(s, lv, kind);
    const auto beyond = beyond_linear(s, lv, kind);
    for (int i = 0; i < W; ++i) {
      EXPECT_LANE(out, i, saturate(s[i], lvs[i], kind));
      EXPECT_EQ(beyond[i], beyond_linear(s[i], lvs[i], kind));
    }
  }
}

template <class Law>
void check_translational(InnerSign sign) {
  Random rnd;
  std::array<NestedSaturationParams, W> ps;
  Vec3<B> chi, ep, ev, acc;
  B m0;
  std::array<Eigen::Vector3d, W> chis, eps, evs, accs;
  for (int i = 0; i < W; ++i) {
    NestedSaturationParams& p = ps[i];
    p.inner_sign = sign;
    for (auto& ax : p.axis) {
      for (int l = 0; l < 3; ++l) {
        ax.level[l].L = rnd(0.5, 1.5);
        ax.level[l].M = ax.level[l].L + rnd(0.0, 2.0);
        ax.k[l] = rnd(0.0, 2.0);
      }
    }
    p.switching.width = rnd(0.001, 0.1);
    chis[i] = rnd.vec(-2, 2);
    eps[i] = rnd.vec(-3, 3);
    evs[i] = rnd.vec(-3, 3);
    accs[i] = rnd.vec(-1, 1);
    m0.set(i, rnd(0.8, 1.2));
    for (int k = 0; k < 3; ++k) {
      chi[k].set(i, chis[i][k]);
      ep[k].set(i, eps[i][k]);
      ev[k].set(i, evs[i][k]);
      acc[k].set(i, accs[i][k]);
    }
  }
  const auto pb = lanes::gather_translational<B>(pointers(ps));
  const TranslationalCommand<B> c = translational_command<Law>(pb, m0, chi, ep, ev, acc);
  for (int i = 0; i < W; ++i) {
    const TranslationalCommand<> s =
        translational_command<Law>(ps[i], m0[i], chis[i], eps[i], evs[i], accs[i]);
    expect_lanes(c.nu, i, s.nu, "nu");
    expect_lanes(c.b3d, i, s.b3d, "b3d");
    EXPECT_LANE(c.thrust_n, i, s.thrust_n);
    EXPECT_EQ(c.outer_saturated[i], s.outer_saturated);
    EXPECT_EQ(c.singular[i], s.singular);
  }
}

TEST(Batch, TranslationalLawsWithPerLaneGains) {
  check_translational<translational::Teel>(InnerSign::kTheorem);
  check_translational<translational::RobustTeel>(InnerSign::kTheorem);
  check_translational<translational::RobustTeel>(InnerSign::kAsPrinted);
}

template <class AL>
void check_attitude(SwitchingKind kind, bool compensation) {
  Random rnd;
  std::array<AttitudeGains, W> gs;
  std::array<Eigen::Matrix3d, W> Rs;
  std::array<Eigen::Vector3d, W> ws, chis, an, gains;
  std::array<AttitudeReference, W> refs;
  Mat3<B> R;
  Vec3<B> w, chi, a0, gain;
  AttitudeReferenceT<B> ref;
  for (int i = 0; i < W; ++i) {
    AttitudeGains& g = gs[i];
    g.lambda1 = rnd.vec(1, 10);
    g.lambda2 = rnd.vec(1, 6);
    g.lambda3 = rnd.vec(0, 6);
    g.K = rnd.vec(1, 8);
    g.gamma = rnd(1, 10);
    g.mu = rnd(0.001, 0.1);
    g.epsilon = rnd(0.01, 0.5);
    g.switching = {kind, rnd(0.01, 0.1)};
    g.model_compensation = compensation;
    Rs[i] = euler_to_rotation(rnd.vec(-0.6, 0.6));
    ws[i] = rnd.vec(-2, 2);
    chis[i] = rnd.vec(-0.2, 0.2);
    an[i] = rnd.vec(-0.5, 0.5);
    refs[i].eta = rnd.vec(-0.3, 0.3);
    refs[i].eta_dot = rnd.vec(-1, 1);
    refs[i].eta_ddot = rnd.vec(-3, 3);
    if (i == 2) refs[i].eta.z() = 3.0;  // psi error beyond pi: the wrap's fmod path
    for (int k = 0; k < 9; ++k) R.coeffRef(k).set(i, Rs[i].coeff(k));
    for (int k = 0; k < 3; ++k) {
      w[k].set(i, ws[i][k]);
      chi[k].set(i, chis[i][k]);
      a0[k].set(i, an[i][k]);
      ref.eta[k].set(i, refs[i].eta[k]);
      ref.eta_dot[k].set(i, refs[i].eta_dot[k]);
      ref.eta_ddot[k].set(i, refs[i].eta_ddot[k]);
    }
  }
  const auto gb = lanes::gather_attitude<B>(pointers(gs));
  gain = AL::template initial_gain<B>(gb, a0);
  for (int i = 0; i < W; ++i) gains[i] = AL::template initial_gain<double>(gs[i], an[i]);
  for (int step = 0; step < 3; ++step) {
    const BacksteppingTermsT<B> t = backstepping_terms(R, w, chi, ref, gb);
    const Vec3<B> u = AL::command(t, gb, a0, gain);
    AL::update(gain, t, gb, 1e-3);
    for (int i = 0; i < W; ++i) {
      const BacksteppingTerms ts =
          backstepping_terms(Rs[i], ws[i], chis[i], refs[i], gs[i]);
      const Eigen::Vector3d us = AL::command(ts, gs[i], an[i], gains[i]);
      AL::update(gains[i], ts, gs[i], 1e-3);
      expect_lanes(t.e, i, ts.e, "e");
      expect_lanes(t.u0, i, ts.u0, "u0");
      expect_lanes(u, i, us, AL::kName);
      expect_lanes(gain, i, gains[i], "gain");
      EXPECT_EQ(t.singular[i], ts.singular);
    }
    chi += 1e-3 * t.e;
    for (int i = 0; i < W; ++i) chis[i] = lanes::lane(chi, i);
  }
}

TEST(Batch, AttitudeLawsWithPerLaneGains) {
  for (SwitchingKind k :
       {SwitchingKind::kTanh, SwitchingKind::kSat, SwitchingKind::kSign}) {
    check_attitude<attitude::Bs>(k, false);
    check_attitude<attitude::Abs>(k, false);
    check_attitude<attitude::Sbs>(k, true);
    check_attitude<attitude::Asbs1>(k, false);
    check_attitude<attitude::Asbs2>(k, true);
  }
}

TEST(Batch, LeeLawWithPerLaneGainsAndASingularLane) {
  Random rnd;
  std::array<LeeGains, W> gs;
  std::array<double, W> m0s;
  std::array<Eigen::Matrix3d, W> Rs;
  std::array<Eigen::Vector3d, W> J0s, xs, vs, ws;
  LeeGainsT<B> g;
  B m0;
  Vec3<B> J0, x, v, w;
  Mat3<B> R;
  geometric::LeeReference r{rnd.vec(-1, 1),
                            rnd.vec(-1, 1),
                            rnd.vec(-2, 2),
                            rnd.vec(-3, 3),
                            rnd.vec(-5, 5),
                            0.4,
                            0.3,
                            -0.2};
  for (int i = 0; i < W; ++i) {
    gs[i].kx_per_kg = rnd(8, 20);
    gs[i].kv_per_kg = rnd(3, 8);
    gs[i].kR = rnd(0.3, 1.2);
    gs[i].kW = rnd(0.1, 0.4);
    m0s[i] = rnd(0.4, 1.2);
    J0s[i] = rnd.vec(0.005, 0.02);
    Rs[i] = euler_to_rotation(rnd.vec(-0.6, 0.6));
    xs[i] = r.x + rnd.vec(-0.5, 0.5);
    vs[i] = r.v + rnd.vec(-1, 1);
    ws[i] = rnd.vec(-2, 2);
    if (i == 1) {  // at rest g / kx below a reference with no acceleration: A ~ 0
      r.a.setZero();
      xs[i] = r.x - Eigen::Vector3d(0, 0, kGravity / gs[i].kx_per_kg);
      vs[i] = r.v;
    }
  }
  for (int i = 0; i < W; ++i) {
    g.kx_per_kg.set(i, gs[i].kx_per_kg);
    g.kv_per_kg.set(i, gs[i].kv_per_kg);
    g.kR.set(i, gs[i].kR);
    g.kW.set(i, gs[i].kW);
    m0.set(i, m0s[i]);
    for (int k = 0; k < 9; ++k) R.coeffRef(k).set(i, Rs[i].coeff(k));
    for (int k = 0; k < 3; ++k) {
      J0[k].set(i, J0s[i][k]);
      x[k].set(i, xs[i][k]);
      v[k].set(i, vs[i][k]);
      w[k].set(i, ws[i][k]);
    }
  }
  const geometric::LeeCommandT<B> c = geometric::lee_command<B>(g, m0, J0, x, v, R, w, r);
  int singular = 0;
  for (int i = 0; i < W; ++i) {
    const geometric::LeeCommand cs =
        geometric::lee_command(gs[i], m0s[i], J0s[i], xs[i], vs[i], Rs[i], ws[i], r);
    EXPECT_EQ(c.desired.no_thrust[i], cs.desired.no_thrust) << i;
    EXPECT_EQ(c.desired.parallel[i], cs.desired.parallel) << i;
    EXPECT_LANE(c.thrust_n, i, cs.thrust_n);
    if (geometric::singular_message(cs.desired)) {
      ++singular;
      continue;  // the moment of a singular lane is meaningless
    }
    expect_lanes(c.desired.Rd, i, cs.desired.Rd, "Rd");
    expect_lanes(c.desired.dWd, i, cs.desired.dWd, "dWd");
    expect_lanes(c.error.eR, i, cs.error.eR, "eR");
    EXPECT_LANE(c.error.psi, i, cs.error.psi);
    expect_lanes(c.moment_nm, i, cs.moment_nm, "M");
  }
  EXPECT_EQ(singular, 1);
  EXPECT_TRUE(c.desired.no_thrust[1]);
}

TEST(Batch, CommandFilterWithPerLaneCoefficients) {
  Random rnd;
  std::array<CommandFilter, W> fs;
  std::array<CommandFilter::State, W> ss;
  CommandFilterT<B>::StateT<B> sb;
  Vec2<B> ub;
  std::array<Eigen::Vector2d, W> us;
  for (int i = 0; i < W; ++i) {
    CommandFilterParams p;
    p.wn_rad_s = rnd(5, 50);
    p.zeta = rnd(0.5, 1.2);
    fs[i] = CommandFilter(p, 1e-3);
    us[i] = {rnd(-1, 1), rnd(-1, 1)};
    for (int k = 0; k < 2; ++k) ub[k].set(i, us[i][k]);
  }
  const auto fb = lanes::gather_filter<B>(pointers(fs));
  for (int step = 0; step < 50; ++step) {
    const Vec2<B> acc = fb.acceleration(sb, ub);
    fb.step(sb, ub);
    for (int i = 0; i < W; ++i) {
      const Eigen::Vector2d a = fs[i].acceleration(ss[i], us[i]);
      fs[i].step(ss[i], us[i]);
      expect_lanes(acc, i, a, "acceleration");
      expect_lanes(sb.x, i, ss[i].x, "x");
      expect_lanes(sb.xd, i, ss[i].xd, "xd");
    }
  }
}

TEST(Batch, RigidBodyUnderRk4AndDisturbancesWithPerLaneVehicles) {
  Random rnd;
  std::array<QuadrotorModel, W> ms;
  std::array<DisturbanceStepper, W> fs;
  std::array<QuadrotorVector<double>, W> xs;
  QuadrotorVector<B> xb;
  const double h = 1e-3;
  for (int i = 0; i < W; ++i) {
    VehicleParams v;
    v.mass_kg = rnd(0.6, 1.4);
    v.inertia_kgm2 = rnd.vec(0.005, 0.02);
    ms[i] = QuadrotorModel(v);
    SinusoidalDisturbance d;
    d.amplitude = i == 3 ? Eigen::Vector3d::Zero() : rnd.vec(0, 1.5);  // lane 3: none
    d.frequency_rad_s = rnd.vec(0.5, 60);
    d.phase_rad = rnd.vec(-3, 3);
    d.bias = rnd.vec(-0.2, 0.2);
    fs[i] = DisturbanceStepper(d, h);
    QuadrotorState s;
    s.p() = rnd.vec(-1, 1);
    s.v() = rnd.vec(-1, 1);
    s.q() = euler_to_quaternion(rnd.vec(-0.5, 0.5));
    s.w() = rnd.vec(-1, 1);
    xs[i] = s.x;
    for (int k = 0; k < 13; ++k) xb[k].set(i, xs[i][k]);
  }
  const auto mb = lanes::gather_body<B>(pointers(ms));
  const auto fb = lanes::gather_disturbance<B>(pointers(fs));
  for (int step = 0; step < 200; ++step) {
    const double t = step * h;
    const DisturbanceStagesT<B> d = fb.at(t);
    QuadrotorInputT<B> in;
    in.thrust_n = B(9.0);
    in.torque_nm = Vec3<B>(B(1e-3), B(-2e-3), B(5e-4));
    const auto f = [&](int stage, const QuadrotorVector<B>& x) {
      QuadrotorInputT<B> u = in;
      u.force_dist = stage == 0 ? d.start : stage == 1 ? d.half : d.end;
      return quadrotor_derivative(mb, x, u);
    };
    xb = rk4_step_staged(f, xb, h);
    for (int i = 0; i < W; ++i) {
      const DisturbanceStages ds = fs[i].at(t);
      expect_lanes(d.half, i, ds.half, "disturbance");
      QuadrotorInput u;
      u.thrust_n = 9.0;
      u.torque_nm = {1e-3, -2e-3, 5e-4};
      const auto fd = [&](int stage, const QuadrotorVector<double>& x) {
        QuadrotorInput v = u;
        v.force_dist = stage == 0 ? ds.start : stage == 1 ? ds.half : ds.end;
        return quadrotor_derivative(ms[i], x, v);
      };
      xs[i] = rk4_step_staged(fd, xs[i], h);
      expect_lanes(xb, i, xs[i], "state");
    }
  }
}

}  // namespace
}  // namespace quadmc
