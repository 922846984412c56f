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
#include "quadmc/control/px4/px4_cascade.hpp"
#include "quadmc/control/translational/robust_teel.hpp"
#include "quadmc/control/translational/teel.hpp"
#include "quadmc/control/translational_law.hpp"
#include "quadmc/math/rotation.hpp"
#include "sim/lanes.hpp"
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

// The batch whose lane i is a[i] (lanes::gather_by, as the closed loop gathers).
template <class T>
auto gathered(const std::array<T, W>& a) {
  return lanes::gather_by<B>([&](int i) -> const T& { return a[static_cast<std::size_t>(i)]; });
}

TEST(Batch, BroadcastKeepsTheBitsOfItsDoubleAndIsAlignedToItsSize) {
  // A kernel's double literal or shared value (the reference, a yaw's -sin(0) = -0) is
  // broadcast to every lane: -0 must stay -0 (0 + x would make it +0, and a lane's
  // trace would then differ from the scalar engine's).
  const B z(-0.0), n(std::nan("")), m(-1.5);
  for (int i = 0; i < W; ++i) {
    EXPECT_TRUE(std::signbit(z[i])) << i;
    EXPECT_TRUE(std::isnan(n[i])) << i;
    EXPECT_EQ(m[i], -1.5) << i;
  }
  // Aligned to its size in any function (AVX-512 code stores it with aligned moves).
  static_assert(alignof(qm::Batch<8>) == 64 && alignof(qm::Batch<4>) == 32 &&
                alignof(qm::Batch<16>) == 128);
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
  const auto pb = gathered(ps);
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
  const auto gb = gathered(gs);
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
    for (int i = 0; i < W; ++i) chis[i] = qm::lane_of(chi, i);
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

TEST(Batch, PidConstrainXyTakesEachBranchPerLane) {
  // v0 + v1 within the limit; |v0| beyond it; v1 ~ v0; v0 ~ 0; the general case; with
  // per-lane limits, in two batches (the branches in different lane orders).
  const std::array<std::array<double, 5>, 5> cases = {{{0.5, 0.2, 0.3, -0.1, 2.0},
                                                       {3.0, 0.0, 0.2, 0.1, 2.0},
                                                       {1.5, 0.0, 1.5002, 0.0, 2.0},
                                                       {0.0, 0.0005, 3.0, 1.0, 2.0},
                                                       {1.0, 0.5, 2.0, 1.0, 2.5}}};
  for (int first : {0, 1}) {
    Vec2<B> v0, v1;
    B max;
    std::array<int, W> which;
    for (int i = 0; i < W; ++i) {
      which[i] = (first + i) % 5;
      const auto& c = cases[which[i]];
      v0[0].set(i, c[0]);
      v0[1].set(i, c[1]);
      v1[0].set(i, c[2]);
      v1[1].set(i, c[3]);
      max.set(i, c[4]);
    }
    const Vec2<B> r = px4::constrain_xy<B>(v0, v1, max);
    for (int i = 0; i < W; ++i) {
      const auto& c = cases[which[i]];
      const Eigen::Vector2d e =
          px4::constrain_xy<double>({c[0], c[1]}, {c[2], c[3]}, c[4]);
      expect_lanes(r, i, e, "constrain_xy");
      EXPECT_LE(e.norm(), c[4] * (1 + 1e-15)) << which[i];
    }
  }
}

TEST(Batch, PidCascadeWithPerLaneGainsAndStates) {
  // Lane 0 near the reference; lane 1 upside down exactly over it (the reduced attitude's
  // opposite-vector case); lane 2 far away (velocity limit, tilt limit, thrust and rate
  // saturation); lane 3 with wound-up integrators.
  Random rnd;
  const Eigen::Vector3d pd = rnd.vec(-1, 1), vd(1.0, -0.5, 0.2), ad(0.0, 0.0, 0.3);
  const double yaw = 0.4, yaw_rate = 0.3, dt = 0.002;
  std::array<PidGains, W> gs;
  std::array<px4::PidConstantsT<double>, W> cs;
  std::array<px4::PidStateT<double>, W> ss;
  std::array<Eigen::Vector3d, W> ps, vs, ws;
  std::array<Eigen::Matrix3d, W> Rs;
  PidGainsT<B> g;
  px4::PidConstantsT<B> c;
  px4::PidStateT<B> s;
  Vec3<B> p, v, w;
  Mat3<B> R;
  const auto set3 = [](Vec3<B>& dst, int i, const Eigen::Vector3d& src) {
    for (int k = 0; k < 3; ++k) dst[k].set(i, src[k]);
  };
  for (int i = 0; i < W; ++i) {
    const double f = 1.0 + 0.07 * i;  // every gain differs per lane
    gs[i].for_each_field(PidGains{}, [f](auto& dst, const auto& def) { dst = def * f; });
    gs[i].thrust_min = 0.1 + 0.01 * i;
    gs[i].thrust_max = 0.9 + 0.02 * i;
    gs[i].thrust_xy_margin = 0.3;
    gs[i].yaw_weight = 0.4 + 0.1 * i;
    const double m0 = rnd(0.5, 1.0), full = 2.5 * m0 * kGravity;
    cs[i].limits = {gs[i].thrust_min * full, gs[i].thrust_max * full,
                    gs[i].thrust_xy_margin * full, m0};
    cs[i].torque_max = rnd.vec(0.2, 0.5);
    cs[i].alpha_v = rnd(0.1, 0.5);
    cs[i].alpha_w = rnd(0.1, 0.5);
    ss[i].v_prev = rnd.vec(-1, 1);
    ss[i].w_prev = rnd.vec(-1, 1);
    ss[i].v_dot = rnd.vec(-1, 1);
    ss[i].w_dot = rnd.vec(-1, 1);
    ss[i].vel_int = rnd.vec(-0.5, 0.5);
    ss[i].rate_int = rnd.vec(-0.2, 0.2);
    ps[i] = pd + rnd.vec(-0.3, 0.3);
    vs[i] = vd + rnd.vec(-0.5, 0.5);
    ws[i] = rnd.vec(-1, 1);
    Rs[i] = euler_to_rotation(rnd.vec(-0.3, 0.3));
  }
  // Lane 1: on the reference, at its velocity, no derivative or integral: a vertical
  // thrust vector, and the body's z axis exactly opposite it.
  ps[1] = pd;
  vs[1] = ss[1].v_prev = vd;
  ss[1].v_dot.setZero();
  ss[1].vel_int.setZero();
  Rs[1] = euler_to_rotation(Eigen::Vector3d(3.141592653589793, 0.0, 0.0));
  // Lane 2: 30 m off, falling, tumbling.
  ps[2] = pd + Eigen::Vector3d(30.0, -20.0, 5.0);
  vs[2] = Eigen::Vector3d(0.0, 0.0, 8.0);
  ws[2] = Eigen::Vector3d(6.0, -5.0, 4.0);
  Rs[2] = euler_to_rotation(Eigen::Vector3d(1.2, -0.9, 2.5));
  // Lane 3: integrators at their limits.
  ss[3].vel_int = Eigen::Vector3d(3.0, -3.0, 20.0);
  ss[3].rate_int = gs[3].rate_int_lim;
  for (int i = 0; i < W; ++i) {
    g.for_each_field(gs[i], [i](auto& dst, const auto& src) {
      if constexpr (std::is_same_v<std::remove_cvref_t<decltype(src)>, double>)
        dst.set(i, src);
      else
        for (int k = 0; k < 3; ++k) dst[k].set(i, src[k]);
    });
    c.limits.min_n.set(i, cs[i].limits.min_n);
    c.limits.max_n.set(i, cs[i].limits.max_n);
    c.limits.xy_margin_n.set(i, cs[i].limits.xy_margin_n);
    c.limits.m0.set(i, cs[i].limits.m0);
    set3(c.torque_max, i, cs[i].torque_max);
    c.alpha_v.set(i, cs[i].alpha_v);
    c.alpha_w.set(i, cs[i].alpha_w);
    set3(s.v_prev, i, ss[i].v_prev);
    set3(s.w_prev, i, ss[i].w_prev);
    set3(s.v_dot, i, ss[i].v_dot);
    set3(s.w_dot, i, ss[i].w_dot);
    set3(s.vel_int, i, ss[i].vel_int);
    set3(s.rate_int, i, ss[i].rate_int);
    set3(p, i, ps[i]);
    set3(v, i, vs[i]);
    set3(w, i, ws[i]);
    for (int k = 0; k < 9; ++k) R.coeffRef(k).set(i, Rs[i].coeff(k));
  }
  const px4::PidStepT<B> o =
      px4::pid_step<B>(g, c, s, dt, p, v, w, R, pd, vd, ad, yaw, yaw_rate);
  px4::PidStateT<B> next = s;
  px4::pid_update<B>(g, dt, v, w, o, next);
  for (int i = 0; i < W; ++i) {
    const px4::PidStepT<double> e = px4::pid_step<double>(
        gs[i], cs[i], ss[i], dt, ps[i], vs[i], ws[i], Rs[i], pd, vd, ad, yaw, yaw_rate);
    px4::PidStateT<double> en = ss[i];
    px4::pid_update<double>(gs[i], dt, vs[i], ws[i], e, en);
    expect_lanes(o.v_sp, i, e.v_sp, "v_sp");
    expect_lanes(o.integral, i, e.integral, "integral");
    expect_lanes(o.v_dot, i, e.v_dot, "v_dot");
    expect_lanes(o.w_dot, i, e.w_dot, "w_dot");
    expect_lanes(o.vel.thrust, i, e.vel.thrust, "thrust");
    expect_lanes(o.vel.acc_sp, i, e.vel.acc_sp, "acc_sp");
    expect_lanes(o.vel.int_error, i, e.vel.int_error, "int_error");
    expect_lanes(o.Rd, i, e.Rd, "Rd");
    expect_lanes(o.rate_sp, i, e.rate_sp, "rate_sp");
    expect_lanes(o.rate.torque_n, i, e.rate.torque_n, "torque_n");
    expect_lanes(o.rate.integral, i, e.rate.integral, "rate integral");
    EXPECT_LANE(o.thrust_n, i, e.thrust_n);
    expect_lanes(o.torque_nm, i, e.torque_nm, "torque_nm");
    expect_lanes(next.vel_int, i, en.vel_int, "vel_int");
    expect_lanes(next.rate_int, i, en.rate_int, "rate_int");
    EXPECT_TRUE(e.thrust_n <= cs[i].limits.max_n * (1 + 1e-12)) << i;
  }
  // The cases the lanes were built for.
  const Eigen::Vector3d ez1 = Rs[1].col(2);
  EXPECT_LT(ez1.dot(Eigen::Vector3d(o.Rd(0, 2)[1], o.Rd(1, 2)[1], o.Rd(2, 2)[1])),
            -1 + 1e-12);
  EXPECT_NEAR(Eigen::Vector2d(o.v_sp[0][2], o.v_sp[1][2]).norm(), gs[2].vel_max_xy, 1e-9);
  EXPECT_NEAR(o.thrust_n[2], cs[2].limits.max_n, 1e-9 * cs[2].limits.max_n);
  EXPECT_EQ(std::abs(o.rate.torque_n[0][2]), 1.0);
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
  const auto fb = gathered(fs);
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
  const auto mb = gathered(ms);
  const auto fb = gathered(fs);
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
