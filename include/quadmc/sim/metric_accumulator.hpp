#pragma once
/// @file
/// Streaming accumulation of the metrics of one simulation in O(1) memory: nothing grows
/// with the number of time steps. The per-step arithmetic (observe) is a template on
/// the scalar type of the observation (docs/design.md, "Scalar-templated kernels").

#include <Eigen/Core>
#include <cmath>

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

/// Streaming accumulator of MetricValues.
class MetricAccumulator {
 public:
  /// duration_s: planned run length; hover_thrust_n: m0 g for thrust_l2.
  MetricAccumulator(const MetricSettings& s, double duration_s, double hover_thrust_n)
      : settings_(s),
        duration_s_(duration_s),
        hover_thrust_n_(hover_thrust_n),
        tail_start_s_((1.0 - s.tail_fraction) * duration_s) {}

  /// Adds one control sample. Allocation free.
  template <class S>
  void observe(const StepObservationT<S>& o) {
    ++n_;
    last_t_ = o.t;
    const S e = o.error;
    sum_e2_ += e * e;
    max_e_ = qm::max(max_e_, e);
    // Small tolerance so that the tail window starts on the sample at (1 - f) T.
    if (o.t >= tail_start_s_ - 1e-9) tail_max_e_ = qm::max(tail_max_e_, e);
    const qm::Mask<S> violated = !(e < settings_.settle_tol_m);
    last_violation_t_ = qm::select(violated, o.t, last_violation_t_);
    next_after_violation_t_ =
        qm::select(!violated && violated_last_, o.t, next_after_violation_t_);
    violated_last_ = violated;
    if (!qm::isnan(o.yaw_error)) {
      sum_yaw2_ += o.yaw_error * o.yaw_error;
      ++n_yaw_;
    }
    if (!qm::isnan(o.att_error)) {
      sum_att2_ += o.att_error * o.att_error;
      ++n_att_;
    }
    if (!qm::isnan(o.thrust)) {
      thrust_max_ = qm::max(thrust_max_, o.thrust);
      thrust_sum_ += o.thrust;
      ++n_thrust_;
      const S dT = o.thrust - hover_thrust_n_;
      thrust_l2_ += dT * dT * o.interval_s;
    }
    torque_max_ = qm::max(torque_max_, o.torque.cwiseAbs().maxCoeff());
    effort_ += o.torque.squaredNorm() * o.interval_s;
    if (n_ > 1) tv_ += (o.torque - prev_torque_).cwiseAbs().sum();
    prev_torque_ = o.torque;
    n_clipped_ += qm::select(o.rotor_clipped, 1.0, 0.0);
    n_nu_sat_ += qm::select(o.nu_saturated, 1.0, 0.0);
    if (!qm::isnan(o.gain.x())) {
      gain_last_ = o.gain;
      for (int i = 0; i < 3; ++i) gain_max_[i] = qm::fmax(gain_max_[i], o.gain[i]);
      gain_sum_ += o.gain;
      ++n_gain_;
    }
    if (!qm::isnan(o.r33)) r33_min_ = qm::min(r33_min_, o.r33);
  }

  /// Final values; fail_time_s is NaN for status ok.
  MetricValues finish(Status status, double fail_time_s) const;

 private:
  MetricSettings settings_;
  double duration_s_, hover_thrust_n_, tail_start_s_;
  long n_{0};
  double sum_e2_{0}, max_e_{0}, tail_max_e_{0}, sum_yaw2_{0}, sum_att2_{0};
  long n_yaw_{0}, n_att_{0};
  double last_violation_t_{-1.0}, next_after_violation_t_{0.0};
  bool violated_last_{false};
  double thrust_max_{-INFINITY}, thrust_sum_{0};
  long n_thrust_{0};
  double torque_max_{0}, effort_{0}, thrust_l2_{0}, tv_{0};
  Eigen::Vector3d prev_torque_{0, 0, 0};
  double n_clipped_{0}, n_nu_sat_{0};
  Eigen::Vector3d gain_last_{NAN, NAN, NAN}, gain_max_{-INFINITY, -INFINITY, -INFINITY},
      gain_sum_{0, 0, 0};
  long n_gain_{0};
  double r33_min_{INFINITY};
  double last_t_{0.0};
};

}  // namespace quadmc
