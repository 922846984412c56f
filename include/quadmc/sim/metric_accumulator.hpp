#pragma once
/// @file
/// Streaming accumulation of the metrics of one simulation in O(1) memory: nothing grows
/// with the number of time steps. The per-step arithmetic (observe) is a template on
/// the scalar type of the observation (docs/design.md, "Scalar-templated kernels").

#include <Eigen/Core>
#include <cmath>
#include <type_traits>

#include "quadmc/math/scalar.hpp"
#include "quadmc/sim/metric.hpp"
#include "quadmc/sim/status.hpp"

namespace quadmc {

/// What the closed loop observes at one control sample (plant, actuator and controller
/// each fill their part; unset entries keep their defaults).
template <class S = double>
struct StepObservationT {
  double t{0.0};           ///< time [s]
  double interval_s{0.0};  ///< weight of this sample in integrals (dt, 0 at the end)
  S error{0.0};            ///< tracking-error norm (|e_p| [m] on the quadrotor)
  S yaw_error{NAN};        ///< psi - psi_d wrapped [rad]
  S att_error{NAN};        ///< |b3 - b3d|
  S thrust{NAN};           ///< applied thrust [N]
  Vec3<S> torque{Vec3<S>::Zero()};          ///< applied torque [N m] (u on small plants)
  qm::Mask<S> rotor_clipped{false};         ///< any rotor clipped by the mixer
  qm::Mask<S> nu_saturated{false};          ///< outer saturation beyond its linear region
  Vec3<S> gain{Vec3<S>::Constant(S(NAN))};  ///< K-hat or a-hat per axis
  S r33{NAN};                               ///< R33 of the attitude
};
using StepObservation = StepObservationT<double>;

/// Streaming accumulation of MetricValues in scalar type S: one simulation (double), or
/// one per lane of a batch type in the batched engine, where observe() leaves the lanes
/// outside `live` untouched. Lane by lane the arithmetic is the double one, so a lane's
/// result is the scalar engine's bit for bit (counts are exact doubles up to 2^53).
template <class S = double>
class MetricAccumulatorT {
 public:
  using Mask = qm::Mask<S>;
  /// settle_tol_m: tolerance of settle_time_s; tail_start_s: start of the tail window
  /// [s]; hover_thrust_n: m0 g for thrust_l2 [N] (each per lane for a batch type).
  MetricAccumulatorT(S settle_tol_m, S tail_start_s, S hover_thrust_n)
      : settle_tol_m_(settle_tol_m),
        tail_start_s_(tail_start_s),
        hover_thrust_n_(hover_thrust_n) {}

  /// Adds one control sample to the lanes of `live` (a scalar: always live). Allocation
  /// free.
  void observe(const StepObservationT<S>& o, Mask live = Mask(true)) {
    // x = v where live (every update below is one of these: a dead lane keeps its state).
    const auto upd = [&](auto& x, const auto& v) { x = qm::select(live, v, x); };
    const auto upd_if = [&](Mask m, auto& x, const auto& v) {
      x = qm::select(live && m, v, x);
    };
    upd(n_, S(n_ + 1.0));
    upd(last_t_, S(o.t));
    const S e = o.error;
    upd(sum_e2_, S(sum_e2_ + e * e));
    upd(max_e_, qm::max(max_e_, e));
    // Small tolerance so that the tail window starts on the sample at (1 - f) T.
    upd_if(S(o.t) >= tail_start_s_ - 1e-9, tail_max_e_, qm::max(tail_max_e_, e));
    const Mask violated = !(e < settle_tol_m_);
    upd_if(violated, last_violation_t_, S(o.t));
    upd_if(!violated && violated_last_, next_after_violation_t_, S(o.t));
    violated_last_ = (live && violated) || (!live && violated_last_);
    const Mask yaw = !qm::isnan(o.yaw_error);
    upd_if(yaw, sum_yaw2_, S(sum_yaw2_ + o.yaw_error * o.yaw_error));
    upd_if(yaw, n_yaw_, S(n_yaw_ + 1.0));
    const Mask att = !qm::isnan(o.att_error);
    upd_if(att, sum_att2_, S(sum_att2_ + o.att_error * o.att_error));
    upd_if(att, n_att_, S(n_att_ + 1.0));
    const Mask thr = !qm::isnan(o.thrust);
    upd_if(thr, thrust_max_, qm::max(thrust_max_, o.thrust));
    upd_if(thr, thrust_sum_, S(thrust_sum_ + o.thrust));
    upd_if(thr, n_thrust_, S(n_thrust_ + 1.0));
    const S dT = o.thrust - hover_thrust_n_;
    upd_if(thr, thrust_l2_, S(thrust_l2_ + dT * dT * o.interval_s));
    // max and sum in the order of Eigen's unrolled reduction of a 3-vector, x0 op (x1 op
    // x2).
    const Vec3<S>& u = o.torque;
    upd(torque_max_,
        qm::max(torque_max_,
                qm::max(qm::abs(u[0]), qm::max(qm::abs(u[1]), qm::abs(u[2])))));
    upd(effort_, S(effort_ + u.squaredNorm() * o.interval_s));
    const Vec3<S> du = u - prev_torque_;
    upd_if(n_ > 1.0, tv_, S(tv_ + (qm::abs(du[0]) + (qm::abs(du[1]) + qm::abs(du[2])))));
    upd(prev_torque_, u);
    upd(n_clipped_, S(n_clipped_ + qm::select(o.rotor_clipped, S(1.0), S(0.0))));
    upd(n_nu_sat_, S(n_nu_sat_ + qm::select(o.nu_saturated, S(1.0), S(0.0))));
    const Mask gain = !qm::isnan(o.gain.x());
    upd_if(gain, gain_last_, o.gain);
    for (int i = 0; i < 3; ++i)
      upd_if(gain, gain_max_[i], qm::fmax(gain_max_[i], o.gain[i]));
    upd_if(gain, gain_sum_, Vec3<S>(gain_sum_ + o.gain));
    upd_if(gain, n_gain_, S(n_gain_ + 1.0));
    upd_if(!qm::isnan(o.r33), r33_min_, qm::min(r33_min_, o.r33));
  }

  /// Lane i of a batch accumulator as a double one (a double accumulator itself).
  MetricAccumulatorT<double> lane(int i) const {
    if constexpr (std::is_same_v<S, double>) {
      return *this;
    } else {
      return lane_of_batch(i);
    }
  }

  /// Final values of a run planned for duration_s [s]; fail_time_s is NaN for status ok.
  /// Defined for double only (src/sim/metric_accumulator.cpp).
  MetricValues finish(Status status, double fail_time_s, double duration_s) const;

 private:
  template <class>
  friend class MetricAccumulatorT;
  MetricAccumulatorT<double> lane_of_batch(int i) const {
    const auto v3 = [i](const Vec3<S>& v) {
      return Eigen::Vector3d(v[0][i], v[1][i], v[2][i]);
    };
    MetricAccumulatorT<double> a(settle_tol_m_[i], tail_start_s_[i], hover_thrust_n_[i]);
    a.n_ = n_[i];
    a.sum_e2_ = sum_e2_[i];
    a.max_e_ = max_e_[i];
    a.tail_max_e_ = tail_max_e_[i];
    a.sum_yaw2_ = sum_yaw2_[i];
    a.sum_att2_ = sum_att2_[i];
    a.n_yaw_ = n_yaw_[i];
    a.n_att_ = n_att_[i];
    a.last_violation_t_ = last_violation_t_[i];
    a.next_after_violation_t_ = next_after_violation_t_[i];
    a.violated_last_ = violated_last_[i];
    a.thrust_max_ = thrust_max_[i];
    a.thrust_sum_ = thrust_sum_[i];
    a.n_thrust_ = n_thrust_[i];
    a.torque_max_ = torque_max_[i];
    a.effort_ = effort_[i];
    a.thrust_l2_ = thrust_l2_[i];
    a.tv_ = tv_[i];
    a.prev_torque_ = v3(prev_torque_);
    a.n_clipped_ = n_clipped_[i];
    a.n_nu_sat_ = n_nu_sat_[i];
    a.gain_last_ = v3(gain_last_);
    a.gain_max_ = v3(gain_max_);
    a.gain_sum_ = v3(gain_sum_);
    a.n_gain_ = n_gain_[i];
    a.r33_min_ = r33_min_[i];
    a.last_t_ = last_t_[i];
    return a;
  }
  S settle_tol_m_, tail_start_s_, hover_thrust_n_;
  S n_{0.0};
  S sum_e2_{0.0}, max_e_{0.0}, tail_max_e_{0.0}, sum_yaw2_{0.0}, sum_att2_{0.0};
  S n_yaw_{0.0}, n_att_{0.0};
  S last_violation_t_{-1.0}, next_after_violation_t_{0.0};
  Mask violated_last_{false};
  S thrust_max_{-INFINITY}, thrust_sum_{0.0};
  S n_thrust_{0.0};
  S torque_max_{0.0}, effort_{0.0}, thrust_l2_{0.0}, tv_{0.0};
  Vec3<S> prev_torque_{Vec3<S>::Zero()};
  S n_clipped_{0.0}, n_nu_sat_{0.0};
  Vec3<S> gain_last_{Vec3<S>::Constant(S(NAN))},
      gain_max_{Vec3<S>::Constant(S(-INFINITY))}, gain_sum_{Vec3<S>::Zero()};
  S n_gain_{0.0};
  S r33_min_{INFINITY};
  S last_t_{0.0};
};

template <>
MetricValues MetricAccumulatorT<double>::finish(Status status, double fail_time_s,
                                                double duration_s) const;

/// Streaming accumulator of the MetricValues of one simulation.
class MetricAccumulator : public MetricAccumulatorT<double> {
 public:
  /// duration_s: planned run length; hover_thrust_n: m0 g for thrust_l2.
  MetricAccumulator(const MetricSettings& s, double duration_s, double hover_thrust_n)
      : MetricAccumulatorT<double>(s.settle_tol_m, (1.0 - s.tail_fraction) * duration_s,
                                   hover_thrust_n),
        duration_s_(duration_s) {}
  /// The state `state` (a batch accumulator's lane) of a run planned for duration_s.
  MetricAccumulator(const MetricAccumulatorT<double>& state, double duration_s)
      : MetricAccumulatorT<double>(state), duration_s_(duration_s) {}

  /// Final values; fail_time_s is NaN for status ok.
  MetricValues finish(Status status, double fail_time_s) const {
    return MetricAccumulatorT<double>::finish(status, fail_time_s, duration_s_);
  }

 private:
  double duration_s_;
};

}  // namespace quadmc
