#pragma once
// The batched closed loop (docs/design.md, "Batched engine"): W samples of one cascade
// variant (translational law TL, attitude law AL) on the quadrotor advance together, one
// per lane of batch type B, each with its own vehicle, gains and disturbances, in
// lockstep time. Lane by lane it performs the arithmetic of
// run_closed_loop<QuadrotorPlant, Cascade<TL, AL>> (src/sim/closed_loop.hpp) on the same
// values, so each lane's result is the scalar engine's bit for bit: the same failure
// checks and messages at the same sample, the same metrics. A lane that fails is masked:
// its arithmetic goes on (lanes cannot skip instructions) but nothing of it is recorded;
// the batch ends when every lane has failed or reached the end.
//
// Supported cases (batchable()): no rotor mixer, no motor lag, no transport delay, no
// sensor noise, no drag or wind, no trace; the lanes share the time grid, the reference
// trajectory and the settings that select code (saturation and switching kinds, inner
// sign, model compensation, the overturn check). Others run on the scalar engine.
//
// Included only by the instruction-set path units (src/simd/path_*.cpp), after their
// W-lane math overloads for B; the per-lane double inputs (CascadeLane) are built by the
// baseline unit src/sim/batched.cpp.

#include <array>
#include <stdexcept>
#include <string>
#include <utility>

#include "batch_gather.hpp"
#include "closed_loop.hpp"
#include "controllers/cascade.hpp"
#include "plants/quadrotor.hpp"
#include "quadmc/control/attitude/abs.hpp"
#include "quadmc/control/attitude/asbs1.hpp"
#include "quadmc/control/attitude/asbs2.hpp"
#include "quadmc/control/attitude/bs.hpp"
#include "quadmc/control/attitude/sbs.hpp"
#include "quadmc/control/translational/robust_teel.hpp"
#include "quadmc/control/translational/teel.hpp"
#include "quadmc/math/batch.hpp"
#include "quadmc/sim/batched.hpp"
#include "rk4.hpp"

namespace quadmc::batched {

/// Runs lanes [0, n) of `in` (n <= W; the unused lanes repeat lane 0 and are discarded).
template <class B, class TL, class AL>
QUADMC_FLATTEN void run_cascade(const CascadeLane* in, int n) {
  constexpr int W = B::kWidth;
  using Mask = typename B::Mask;
  using V3 = Vec3<B>;
  using State = Eigen::Matrix<B, 13, 1>;
  const Scenario& sc0 = *in[0].sc;
  const double dt = sc0.dt();
  const long steps = sc0.steps();
  const int sub = sc0.sim.substeps;
  const double h = dt / sub;

  std::array<const CascadeLane*, W> lane;
  for (int i = 0; i < W; ++i) lane[i] = &in[i < n ? i : 0];
  lanes::Of<W, NestedSaturationParams> tr;
  lanes::Of<W, AttitudeGains> ag;
  lanes::Of<W, QuadrotorModel> body;
  lanes::Of<W, DisturbanceStepper> fd, td;
  lanes::Of<W, CommandFilter> cf;
  for (int i = 0; i < W; ++i) {
    tr[i] = &lane[i]->sc->translational;
    ag[i] = &lane[i]->sc->attitude;
    body[i] = &lane[i]->body;
    fd[i] = &lane[i]->force;
    td[i] = &lane[i]->torque;
    cf[i] = &lane[i]->filter;
  }
  const NestedSaturationParamsT<B> ptr = lanes::gather_translational<B>(tr);
  const AttitudeGainsT<B> patt = lanes::gather_attitude<B>(ag);
  const QuadrotorModelT<B> mbody = lanes::gather_body<B>(body);
  const DisturbanceStepperT<B> force_d = lanes::gather_disturbance<B>(fd);
  const DisturbanceStepperT<B> torque_d = lanes::gather_disturbance<B>(td);
  const CommandFilterT<B> filter = lanes::gather_filter<B>(cf);
  B m0, pos_lim, rate_lim;
  V3 J0, a0;
  State x;
  for (int i = 0; i < W; ++i) {
    const Scenario& s = *lane[i]->sc;
    m0.set(i, s.nominal.mass_kg);
    pos_lim.set(i, s.fail.position_m);
    rate_lim.set(i, s.fail.rate_rad_s);
    for (int k = 0; k < 3; ++k) {
      J0[k].set(i, s.nominal.inertia_kgm2[k]);
      a0[k].set(i, lane[i]->a0[k]);
    }
    for (int k = 0; k < 13; ++k) x[k].set(i, lane[i]->x0[k]);
  }
  const bool overturn = sc0.fail.overturn;

  // Controller state (Cascade<TL, AL>::State, per lane).
  V3 chi = V3::Zero(), att_chi = V3::Zero();
  typename CommandFilterT<B>::template StateT<B> fs;
  V3 gain = AL::template initial_gain<B>(patt, a0);

  B settle_tol, tail_start, hover;
  for (int i = 0; i < W; ++i) {
    const Scenario& s = *lane[i]->sc;
    settle_tol.set(i, s.metrics.settle_tol_m);
    tail_start.set(i, (1.0 - s.metrics.tail_fraction) * s.sim.duration_s);
    hover.set(i, QuadrotorPlant::hover_thrust(s));
  }
  MetricAccumulatorT<B> acc(settle_tol, tail_start, hover);
  std::array<SimulationResult, W> res;
  for (auto& r : res) r.status = Status::kOk;
  Mask alive(true);
  for (int i = n; i < W; ++i) alive.m[i] = 0;  // padding lanes never count
  // Lanes of m fail with status st at t: message `what` (a literal), or `fmt` with t.
  const auto fail_lanes = [&](Mask m, Status st, double t, const char* fmt,
                              const char* what = nullptr) {
    for (int i = 0; i < W; ++i)
      if (m[i]) res[i].fail(st, t, what ? std::string(what) : failure_message(fmt, t));
    alive = alive && !m;
  };

  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const Mask bad_state = alive && !qm::all_finite(x);
    if (qm::any(bad_state))
      fail_lanes(bad_state, Status::kNonfinite, t,
                 "non-finite plant state at t = %.6g s");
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

    // Controller command (Cascade::start at k = 0, Cascade::command).
    const TranslationalCommand<B> tc =
        translational_command<TL>(ptr, m0, chi, e_p, e_v, V3(ref.a.template cast<B>()));
    if (k == 0) fs.x = tc.b3d.template head<2>();
    const Vec2<B> b3d_xy = tc.b3d.template head<2>();
    const Vec2<B> xdd = filter.acceleration(fs, b3d_xy);
    AttitudeReferenceT<B> aref;
    aref.eta << fs.x[0], fs.x[1], B(ref.yaw);
    aref.eta_dot << fs.xd[0], fs.xd[1], B(ref.yaw_rate);
    aref.eta_ddot << xdd[0], xdd[1], B(ref.yaw_acc);
    const BacksteppingTermsT<B> bt = backstepping_terms(R, w, att_chi, aref, patt);
    const Mask s1 = alive && tc.singular;
    if (qm::any(s1)) fail_lanes(s1, Status::kSingular, t, nullptr, kB3dSingular);
    const Mask s2 = alive && bt.singular;
    if (qm::any(s2)) fail_lanes(s2, Status::kSingular, t, nullptr, kGSingular);
    const V3 u = AL::command(bt, patt, a0, gain);
    const B thrust = tc.thrust_n;
    const V3 torque = J0.cwiseProduct(u);
    // QuadrotorPlant::actuate without the mixer, QuadrotorPlant::finite.
    const Mask bad_cmd = alive && !(qm::isfinite(thrust) && qm::all_finite(torque));
    if (qm::any(bad_cmd))
      fail_lanes(bad_cmd, Status::kNonfinite, t, "non-finite command at t = %.6g s");
    if (!qm::any(alive)) break;

    // Metrics (QuadrotorPlant::observe, Cascade::observe), per live lane.
    const B att_error = (R.col(2) - tc.b3d).norm();
    StepObservationT<B> ob;
    ob.t = t;
    ob.interval_s = k < steps ? dt : 0.0;
    ob.error = error;
    ob.thrust = thrust;
    ob.torque = torque;
    ob.rotor_clipped = Mask(false);
    ob.r33 = R(2, 2);
    ob.yaw_error = bt.e[2];
    ob.att_error = att_error;
    ob.nu_saturated = tc.outer_saturated;
    ob.gain = gain;
    acc.observe(ob, alive);
    if (k == steps) break;

    // Cascade::update, then the plant under the held command.
    chi += dt * e_p;
    filter.step(fs, b3d_xy);
    att_chi += dt * bt.e;
    AL::update(gain, bt, patt, dt);
    for (int j = 0; j < sub; ++j) {
      const double t0 = t + j * h;
      const DisturbanceStagesT<B> fst = force_d.at(t0), tst = torque_d.at(t0);
      const auto f = [&](int stage, const State& s) {
        QuadrotorInputT<B> in;
        in.thrust_n = thrust;
        in.torque_nm = torque;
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

/// run_cascade of the registry's cascade number `cascade` (translational law slowest:
/// teel, rteel; attitude law: bs, abs, sbs, asbs1, asbs2).
template <class B>
void run_cascade_index(std::size_t cascade, const CascadeLane* in, int n) {
  using translational::RobustTeel;
  using translational::Teel;
  switch (cascade) {
    case 0:
      return run_cascade<B, Teel, attitude::Bs>(in, n);
    case 1:
      return run_cascade<B, Teel, attitude::Abs>(in, n);
    case 2:
      return run_cascade<B, Teel, attitude::Sbs>(in, n);
    case 3:
      return run_cascade<B, Teel, attitude::Asbs1>(in, n);
    case 4:
      return run_cascade<B, Teel, attitude::Asbs2>(in, n);
    case 5:
      return run_cascade<B, RobustTeel, attitude::Bs>(in, n);
    case 6:
      return run_cascade<B, RobustTeel, attitude::Abs>(in, n);
    case 7:
      return run_cascade<B, RobustTeel, attitude::Sbs>(in, n);
    case 8:
      return run_cascade<B, RobustTeel, attitude::Asbs1>(in, n);
    case 9:
      return run_cascade<B, RobustTeel, attitude::Asbs2>(in, n);
    default:
      throw std::logic_error("batched engine: no cascade number " +
                             std::to_string(cascade));
  }
}

}  // namespace quadmc::batched
