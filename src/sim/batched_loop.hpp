#pragma once
// The batched closed loop (docs/design.md, "Batched engine"): W samples of one quadrotor
// variant advance together, one per lane of batch type B, each with its own vehicle,
// gains and disturbances, in lockstep time. The variant's law is a batched adapter
// (CascadeLaw<B, TL, AL> for the ten cascades, LeeLaw<B> for `lee`, PidLaw<B> for `pid`):
// lane by lane the loop and the law perform the arithmetic of
// run_closed_loop<QuadrotorPlant, C> (src/sim/closed_loop.hpp) with C = Cascade<TL, AL>,
// Lee or Pid on the same values, so each
// lane's result is the scalar engine's bit for bit: the same failure checks and messages
// at the same sample, the same metrics. A lane that fails is masked: its arithmetic goes
// on (lanes cannot skip instructions) but nothing of it is recorded; the batch ends when
// every lane has failed or reached the end.
//
// Supported cases (batchable()): no rotor mixer, no motor lag, no transport delay, no
// sensor noise, no drag or wind, no trace; the lanes share the time grid, the reference
// trajectory and the settings that select code (saturation and switching kinds, inner
// sign, model compensation, the overturn check). Others run on the scalar engine.
//
// Included only by the instruction-set path units (src/simd/path_*.cpp), after their
// W-lane math overloads for B; the per-lane double inputs (QuadrotorLane) are built by
// the baseline unit src/sim/batched.cpp.

#include <array>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "batch_gather.hpp"
#include "closed_loop.hpp"
#include "controllers/cascade.hpp"
#include "controllers/lee.hpp"
#include "controllers/pid.hpp"
#include "plants/quadrotor.hpp"
#include "quadmc/control/attitude/abs.hpp"
#include "quadmc/control/attitude/asbs1.hpp"
#include "quadmc/control/attitude/asbs2.hpp"
#include "quadmc/control/attitude/bs.hpp"
#include "quadmc/control/attitude/sbs.hpp"
#include "quadmc/control/geometric/lee.hpp"
#include "quadmc/control/px4/px4_cascade.hpp"
#include "quadmc/control/translational/robust_teel.hpp"
#include "quadmc/control/translational/teel.hpp"
#include "quadmc/math/batch.hpp"
#include "quadmc/sim/batched.hpp"
#include "rk4.hpp"

namespace quadmc::batched {

/// The pointers to W lanes' inputs (the unused lanes repeat lane 0).
template <int W>
using Lanes = std::array<const QuadrotorLane*, W>;

/// What a batched law gives the loop at one control sample: the wrench, the lanes that
/// are singular (in the order the scalar law reports them, each with its literal
/// message) and the law's part of the step observation.
template <class B>
struct LawStep {
  B thrust;
  Vec3<B> torque;
  std::array<typename B::Mask, 2> singular;
  std::array<const char*, 2> singular_what;
  B yaw_error, att_error;
  typename B::Mask nu_saturated;
  Vec3<B> gain;
};

/// The plant output the laws see (QuadrotorPlant::Output without the actuator states).
template <class B>
struct LoopOutput {
  const Vec3<B>& p;
  const Vec3<B>& v;
  const Vec3<B>& w;
  const Mat3<B>& R;
  const ReferencePoint& ref;
  const Vec3<B>& e_p;
  const Vec3<B>& e_v;
};

/// Cascade<TL, AL> (src/sim/controllers/cascade.hpp) on W lanes.
template <class B, class TL, class AL>
struct CascadeLaw {
  using V3 = Vec3<B>;
  NestedSaturationParamsT<B> ptr;
  AttitudeGainsT<B> patt;
  CommandFilterT<B> filter;
  B m0;
  V3 J0, a0;
  // Controller state (Cascade<TL, AL>::State) and what update() needs of command().
  V3 chi = V3::Zero(), att_chi = V3::Zero(), gain;
  typename CommandFilterT<B>::template StateT<B> fs;
  V3 e_p;
  Vec2<B> b3d_xy;
  BacksteppingTermsT<B> bt;

  explicit CascadeLaw(const Lanes<B::kWidth>& lane)
      : ptr(lanes::gather_translational<B>(
            of(lane, [](const QuadrotorLane& l) { return &l.sc->translational; }))),
        patt(lanes::gather_attitude<B>(
            of(lane, [](const QuadrotorLane& l) { return &l.sc->attitude; }))),
        filter(lanes::gather_filter<B>(
            of(lane, [](const QuadrotorLane& l) { return &l.filter; }))) {
    for (int i = 0; i < B::kWidth; ++i) {
      const Scenario& s = *lane[i]->sc;
      m0.set(i, s.nominal.mass_kg);
      for (int k = 0; k < 3; ++k) {
        J0[k].set(i, s.nominal.inertia_kgm2[k]);
        a0[k].set(i, lane[i]->a0[k]);
      }
    }
    gain = AL::template initial_gain<B>(patt, a0);
  }
  /// Cascade::start at k = 0, Cascade::command, Cascade::observe.
  LawStep<B> command(long k, const LoopOutput<B>& y) {
    const ReferencePoint& ref = y.ref;
    const TranslationalCommand<B> tc = translational_command<TL>(
        ptr, m0, chi, y.e_p, y.e_v, V3(ref.a.template cast<B>()));
    if (k == 0) fs.x = tc.b3d.template head<2>();
    e_p = y.e_p;
    b3d_xy = tc.b3d.template head<2>();
    const Vec2<B> xdd = filter.acceleration(fs, b3d_xy);
    AttitudeReferenceT<B> aref;
    aref.eta << fs.x[0], fs.x[1], B(ref.yaw);
    aref.eta_dot << fs.xd[0], fs.xd[1], B(ref.yaw_rate);
    aref.eta_ddot << xdd[0], xdd[1], B(ref.yaw_acc);
    bt = backstepping_terms(y.R, y.w, att_chi, aref, patt);
    const V3 u = AL::command(bt, patt, a0, gain);
    LawStep<B> o;
    o.thrust = tc.thrust_n;
    o.torque = J0.cwiseProduct(u);
    o.singular = {tc.singular, bt.singular};
    o.singular_what = {kB3dSingular, kGSingular};
    o.yaw_error = bt.e[2];
    o.att_error = (y.R.col(2) - tc.b3d).norm();
    o.nu_saturated = tc.outer_saturated;
    o.gain = gain;
    return o;
  }
  /// Cascade::update.
  void update(double dt) {
    chi += dt * e_p;
    filter.step(fs, b3d_xy);
    att_chi += dt * bt.e;
    AL::update(gain, bt, patt, dt);
  }

 private:
  template <class F>
  static auto of(const Lanes<B::kWidth>& lane, F f) {
    lanes::Of<B::kWidth, std::remove_cvref_t<decltype(*f(*lane[0]))>> r;
    for (int i = 0; i < B::kWidth; ++i) r[i] = f(*lane[i]);
    return r;
  }
};

/// Lee (src/sim/controllers/lee.hpp) on W lanes: no controller state.
template <class B>
struct LeeLaw {
  using V3 = Vec3<B>;
  LeeGainsT<B> g;
  B m0;
  V3 J0;

  explicit LeeLaw(const Lanes<B::kWidth>& lane) {
    for (int i = 0; i < B::kWidth; ++i) {
      const Scenario& s = *lane[i]->sc;
      g.kx_per_kg.set(i, s.lee.kx_per_kg);
      g.kv_per_kg.set(i, s.lee.kv_per_kg);
      g.kR.set(i, s.lee.kR);
      g.kW.set(i, s.lee.kW);
      m0.set(i, s.nominal.mass_kg);
      for (int k = 0; k < 3; ++k) J0[k].set(i, s.nominal.inertia_kgm2[k]);
    }
  }
  /// Lee::command, Lee::observe (with QuadrotorPlant::Output::yaw_error).
  LawStep<B> command(long, const LoopOutput<B>& y) const {
    const ReferencePoint& r = y.ref;
    const geometric::LeeReference lr{r.p, r.v,   r.a,        r.j,
                                     r.s, r.yaw, r.yaw_rate, r.yaw_acc};
    const geometric::LeeCommandT<B> c =
        geometric::lee_command<B>(g, m0, J0, y.p, y.v, y.R, y.w, lr);
    LawStep<B> o;
    o.thrust = c.thrust_n;
    o.torque = c.moment_nm;
    o.singular = {c.desired.no_thrust, c.desired.parallel};
    o.singular_what = {geometric::kLeeNoThrust, geometric::kLeeParallel};
    o.yaw_error = wrap_angle(B(qm::atan2(y.R(1, 0), y.R(0, 0)) - r.yaw));
    o.att_error = (y.R.col(2) - c.desired.Rd.col(2)).norm();
    o.nu_saturated = typename B::Mask(false);
    o.gain = V3::Constant(B(NAN));
    return o;
  }
  void update(double) {}
};

/// Pid (src/sim/controllers/pid.hpp) on W lanes: each lane's gains, limits and
/// integrator and derivative states.
template <class B>
struct PidLaw {
  using V3 = Vec3<B>;
  PidGainsT<B> g;
  px4::PidConstantsT<B> c;
  double dt;
  px4::PidStateT<B> s;
  px4::PidStepT<B> step;
  V3 v, w;  // this period's measured velocity and rate, for update()

  explicit PidLaw(const Lanes<B::kWidth>& lane) : dt(lane[0]->sc->dt()) {
    for (int i = 0; i < B::kWidth; ++i) {
      const Scenario& sc = *lane[i]->sc;
      g.for_each_field(sc.pid,
                       [i](auto& dst, const auto& src) { set_lane(dst, i, src); });
      const px4::PidConstantsT<double> ci = Pid::Params::constants(sc);
      c.limits.min_n.set(i, ci.limits.min_n);
      c.limits.max_n.set(i, ci.limits.max_n);
      c.limits.xy_margin_n.set(i, ci.limits.xy_margin_n);
      c.limits.m0.set(i, ci.limits.m0);
      set_lane(c.torque_max, i, ci.torque_max);
      c.alpha.set(i, ci.alpha);
    }
  }
  /// Pid::start at k = 0, Pid::command, Pid::observe (with
  /// QuadrotorPlant::Output::yaw_error).
  LawStep<B> command(long k, const LoopOutput<B>& y) {
    const ReferencePoint& r = y.ref;
    if (k == 0) {
      s.v_prev = y.v;
      s.w_prev = y.w;
    }
    step = px4::pid_step<B>(g, c, s, dt, y.p, y.v, y.w, y.R, r.p, r.v, r.a, r.yaw,
                            r.yaw_rate);
    v = y.v;
    w = y.w;
    LawStep<B> o;
    o.thrust = step.thrust_n;
    o.torque = step.torque_nm;
    o.singular = {typename B::Mask(false), typename B::Mask(false)};
    o.singular_what = {nullptr, nullptr};
    o.yaw_error = wrap_angle(B(qm::atan2(y.R(1, 0), y.R(0, 0)) - r.yaw));
    o.att_error = (y.R.col(2) - step.Rd.col(2)).norm();
    o.nu_saturated = typename B::Mask(false);
    o.gain = V3::Constant(B(NAN));
    return o;
  }
  /// Pid::update.
  void update(double) { px4::pid_update<B>(g, dt, v, w, step, s); }

 private:
  static void set_lane(B& dst, int i, double src) { dst.set(i, src); }
  static void set_lane(V3& dst, int i, const Eigen::Vector3d& src) {
    for (int k = 0; k < 3; ++k) dst[k].set(i, src[k]);
  }
};

/// Runs lanes [0, n) of `in` (n <= W; the unused lanes repeat lane 0 and are discarded)
/// under the batched law Law.
template <class B, class Law>
QUADMC_FLATTEN void run_quadrotor(const QuadrotorLane* in, int n) {
  constexpr int W = B::kWidth;
  using Mask = typename B::Mask;
  using V3 = Vec3<B>;
  using State = Eigen::Matrix<B, 13, 1>;
  const Scenario& sc0 = *in[0].sc;
  const double dt = sc0.dt();
  const long steps = sc0.steps();
  const int sub = sc0.sim.substeps;
  const double h = dt / sub;

  Lanes<W> lane;
  for (int i = 0; i < W; ++i) lane[i] = &in[i < n ? i : 0];
  lanes::Of<W, QuadrotorModel> body;
  lanes::Of<W, DisturbanceStepper> fd, td;
  for (int i = 0; i < W; ++i) {
    body[i] = &lane[i]->body;
    fd[i] = &lane[i]->force;
    td[i] = &lane[i]->torque;
  }
  const QuadrotorModelT<B> mbody = lanes::gather_body<B>(body);
  const DisturbanceStepperT<B> force_d = lanes::gather_disturbance<B>(fd);
  const DisturbanceStepperT<B> torque_d = lanes::gather_disturbance<B>(td);
  Law law(lane);
  B pos_lim, rate_lim, settle_tol, tail_start, hover;
  State x;
  for (int i = 0; i < W; ++i) {
    const Scenario& s = *lane[i]->sc;
    pos_lim.set(i, s.fail.position_m);
    rate_lim.set(i, s.fail.rate_rad_s);
    settle_tol.set(i, s.metrics.settle_tol_m);
    tail_start.set(i, (1.0 - s.metrics.tail_fraction) * s.sim.duration_s);
    hover.set(i, QuadrotorPlant::hover_thrust(s));
    for (int k = 0; k < 13; ++k) x[k].set(i, lane[i]->x0[k]);
  }
  const bool overturn = sc0.fail.overturn;

  MetricAccumulatorT<B> acc(settle_tol, tail_start, hover);
  std::array<SimulationResult, W> res;
  for (auto& r : res) r.status = Status::kOk;
  Mask alive(true);
  for (int i = n; i < W; ++i) alive.m[i] = 0;  // padding lanes never count
  // Lanes of m fail with status st at t and message `what`.
  const auto fail_lanes = [&](Mask m, Status st, double t, const std::string& what) {
    for (int i = 0; i < W; ++i)
      if (m[i]) res[i].fail(st, t, what);
    alive = alive && !m;
  };

  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const Mask bad_state = alive && !qm::all_finite(x);
    if (qm::any(bad_state))
      fail_lanes(bad_state, Status::kNonfinite, t,
                 failure_message("non-finite plant state at t = %.6g s", t));
    if (!qm::any(alive)) break;

    // Plant output (QuadrotorPlant::output).
    const V3 p = x.template segment<3>(0), v = x.template segment<3>(3),
             w = x.template segment<3>(10);
    const Mat3<B> R =
        Eigen::Map<const Eigen::Quaternion<B>>(x.data() + 6).toRotationMatrix();
    const ReferencePoint ref = evaluate_trajectory(sc0.trajectory, t);
    const V3 e_p = p - ref.p.template cast<B>();
    const V3 e_v = v - ref.v.template cast<B>();
    const B error = e_p.norm();

    // Failure checks (QuadrotorPlant::check), lane by lane where one fires.
    const B rate = qm::max(qm::max(qm::abs(w[0]), qm::abs(w[1])), qm::abs(w[2]));
    Mask check = (error > pos_lim) || (rate > rate_lim);
    if (overturn) check = check || !(R(2, 2) > 0.0);
    check = check && alive;
    if (qm::any(check)) {
      for (int i = 0; i < W; ++i)
        if (check[i] && check_lane(lane[i]->sc->fail, error[i], lanes::lane(w, i),
                                   R(2, 2)[i], t, res[i]))
          alive.m[i] = 0;
      if (!qm::any(alive)) break;
    }

    // The law's command; its singular lanes fail in the scalar law's order.
    const LawStep<B> u = law.command(k, LoopOutput<B>{p, v, w, R, ref, e_p, e_v});
    for (int c = 0; c < 2; ++c) {
      const Mask s = alive && u.singular[c];
      if (qm::any(s)) fail_lanes(s, Status::kSingular, t, u.singular_what[c]);
    }
    // QuadrotorPlant::actuate without the mixer, QuadrotorPlant::finite.
    const Mask bad_cmd = alive && !(qm::isfinite(u.thrust) && qm::all_finite(u.torque));
    if (qm::any(bad_cmd))
      fail_lanes(bad_cmd, Status::kNonfinite, t,
                 failure_message("non-finite command at t = %.6g s", t));
    if (!qm::any(alive)) break;

    // Metrics (QuadrotorPlant::observe and the law's observe) of the live lanes.
    StepObservationT<B> ob;
    ob.t = t;
    ob.interval_s = k < steps ? dt : 0.0;
    ob.error = error;
    ob.thrust = u.thrust;
    ob.torque = u.torque;
    ob.rotor_clipped = Mask(false);
    ob.r33 = R(2, 2);
    ob.yaw_error = u.yaw_error;
    ob.att_error = u.att_error;
    ob.nu_saturated = u.nu_saturated;
    ob.gain = u.gain;
    acc.observe(ob, alive);
    if (k == steps) break;

    // The law's update, then the plant under the held command.
    law.update(dt);
    for (int j = 0; j < sub; ++j) {
      const double t0 = t + j * h;
      const DisturbanceStagesT<B> fst = force_d.at(t0), tst = torque_d.at(t0);
      const auto f = [&](int stage, const State& s) {
        QuadrotorInputT<B> in;
        in.thrust_n = u.thrust;
        in.torque_nm = u.torque;
        in.force_dist = stage == 0 ? fst.start : stage == 1 ? fst.half : fst.end;
        in.torque_dist = stage == 0 ? tst.start : stage == 1 ? tst.half : tst.end;
        return quadrotor_derivative(mbody, s, in);
      };
      x = rk4_step_staged(f, x, h);
      // QuadrotorPlant::project: the quaternion normalised (Eigen's normalize()).
      Eigen::Map<Eigen::Matrix<B, 4, 1>> q(x.data() + 6);
      const B z = q.squaredNorm();
      const B nz = qm::sqrt(z);
      const Mask pos = z > 0.0;
      for (int c = 0; c < 4; ++c) q[c] = qm::select(pos, B(q[c] / nz), q[c]);
    }
    for (int i = 0; i < W; ++i)
      if (alive[i]) ++res[i].steps;
  }
  for (int i = 0; i < n; ++i) {
    SimulationResult& r = res[i];
    r.simulated_s = static_cast<double>(r.steps) * dt;
    r.metrics = MetricAccumulator(acc.lane(i), lane[i]->sc->sim.duration_s)
                    .finish(r.status, r.fail_time_s);
    *lane[i]->out = std::move(r);
  }
}

/// run_quadrotor of the registry's quadrotor variant number `variant`: the ten cascades
/// (translational law slowest: teel, rteel; attitude law: bs, abs, sbs, asbs1, asbs2),
/// then lee (kBatchedLee) and pid (kBatchedPid).
template <class B>
void run_batched_index(std::size_t variant, const QuadrotorLane* in, int n) {
  using translational::RobustTeel;
  using translational::Teel;
  switch (variant) {
    case 0:
      return run_quadrotor<B, CascadeLaw<B, Teel, attitude::Bs>>(in, n);
    case 1:
      return run_quadrotor<B, CascadeLaw<B, Teel, attitude::Abs>>(in, n);
    case 2:
      return run_quadrotor<B, CascadeLaw<B, Teel, attitude::Sbs>>(in, n);
    case 3:
      return run_quadrotor<B, CascadeLaw<B, Teel, attitude::Asbs1>>(in, n);
    case 4:
      return run_quadrotor<B, CascadeLaw<B, Teel, attitude::Asbs2>>(in, n);
    case 5:
      return run_quadrotor<B, CascadeLaw<B, RobustTeel, attitude::Bs>>(in, n);
    case 6:
      return run_quadrotor<B, CascadeLaw<B, RobustTeel, attitude::Abs>>(in, n);
    case 7:
      return run_quadrotor<B, CascadeLaw<B, RobustTeel, attitude::Sbs>>(in, n);
    case 8:
      return run_quadrotor<B, CascadeLaw<B, RobustTeel, attitude::Asbs1>>(in, n);
    case 9:
      return run_quadrotor<B, CascadeLaw<B, RobustTeel, attitude::Asbs2>>(in, n);
    case kBatchedLee:
      return run_quadrotor<B, LeeLaw<B>>(in, n);
    case kBatchedPid:
      return run_quadrotor<B, PidLaw<B>>(in, n);
    default:
      throw std::logic_error("batched engine: no quadrotor variant number " +
                             std::to_string(variant));
  }
}

}  // namespace quadmc::batched
