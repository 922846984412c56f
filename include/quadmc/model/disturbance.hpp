#pragma once
/// @file
/// Per-axis sinusoid-plus-bias disturbances a_i sin(w_i t + phi_i) + b_i, in acceleration
/// units as the dissertation's Delta(t) (force, m/s^2, inertial frame) and delta(t)
/// (torque, rad/s^2, body frame).

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <type_traits>

#include "quadmc/math/scalar.hpp"

namespace quadmc {

/// One three-axis sinusoidal disturbance. Plain data, thread safe to share.
struct SinusoidalDisturbance {
  Eigen::Vector3d amplitude{0.0, 0.0, 0.0};        ///< a_i (units of the channel).
  Eigen::Vector3d frequency_rad_s{1.0, 1.0, 1.0};  ///< w_i [rad/s].
  Eigen::Vector3d phase_rad{0.0, 0.0, 0.0};        ///< phi_i [rad].
  Eigen::Vector3d bias{0.0, 0.0, 0.0};             ///< b_i (units of the channel).

  /// Value at time t [s].
  Eigen::Vector3d at(double t) const {
    Eigen::Vector3d d = bias;
    for (int i = 0; i < 3; ++i) {
      if (amplitude[i] != 0.0)
        d[i] += amplitude[i] * std::sin(frequency_rad_s[i] * t + phase_rad[i]);
    }
    return d;
  }
  /// Upper bound of |d_i(t)| over all t, per axis.
  Eigen::Vector3d bound() const { return amplitude.cwiseAbs() + bias.cwiseAbs(); }
  /// Throws std::invalid_argument naming `prefix`.field on non-finite or negative values.
  void validate(const char* prefix) const;
};

/// Disturbance values at the three distinct RK4 stage times t, t + h/2 and t + h.
template <class S = double>
struct DisturbanceStagesT {
  Vec3<S> start, half, end;
};
using DisturbanceStages = DisturbanceStagesT<double>;

/// Evaluates a SinusoidalDisturbance at the RK4 stage times of steps of length h with one
/// sin/cos pair per axis per step: the values at t + h/2 and t + h follow from the angle
/// addition formulas with cos/sin(w h/2) and cos/sin(w h) precomputed once. Coefficients
/// in scalar type P (double; a batch type holding each lane's sampled disturbance in the
/// batched engine); time is shared (double).
template <class P = double>
struct DisturbanceStepperT {
  Vec3<P> amplitude{Vec3<P>::Zero()}, frequency_rad_s{Vec3<P>::Ones()},
      phase_rad{Vec3<P>::Zero()}, bias{Vec3<P>::Zero()};
  /// cos/sin of w h/2 and of w h.
  Vec3<P> ch{Vec3<P>::Ones()}, sh{Vec3<P>::Zero()}, cf{Vec3<P>::Ones()},
      sf{Vec3<P>::Zero()};

  DisturbanceStepperT() = default;
  /// Precomputes the rotation constants for step length h [s].
  DisturbanceStepperT(const SinusoidalDisturbance& d,
                      double h) requires std::is_same_v<P, double>
      : amplitude(d.amplitude),
        frequency_rad_s(d.frequency_rad_s),
        phase_rad(d.phase_rad),
        bias(d.bias) {
    for (int i = 0; i < 3; ++i) {
      const double w = d.frequency_rad_s[i];
      ch[i] = std::cos(0.5 * w * h);
      sh[i] = std::sin(0.5 * w * h);
      cf[i] = std::cos(w * h);
      sf[i] = std::sin(w * h);
    }
  }
  /// Values at t, t + h/2, t + h [s]. Allocation free. An axis whose amplitude is 0 is
  /// skipped: in every lane by a branch, in some lanes of a batch by a select (the bias
  /// itself, bit for bit, also a -0 one).
  DisturbanceStagesT<P> at(double t) const {
    DisturbanceStagesT<P> s{bias, bias, bias};
    for (int i = 0; i < 3; ++i) {
      const P a = amplitude[i];
      if (qm::all(a == 0.0)) continue;
      const P ph = frequency_rad_s[i] * t + phase_rad[i];
      const P sn = qm::sin(ph), cs = qm::cos(ph);
      const auto on = !(a == 0.0);
      s.start[i] = qm::select(on, P(s.start[i] + a * sn), s.start[i]);
      s.half[i] = qm::select(on, P(s.half[i] + a * (sn * ch[i] + cs * sh[i])), s.half[i]);
      s.end[i] = qm::select(on, P(s.end[i] + a * (sn * cf[i] + cs * sf[i])), s.end[i]);
    }
    return s;
  }
  /// Values at t, t + hh/2, t + hh for a step of any length hh [s] (a plant step split
  /// at an actuator switching instant): three direct sin evaluations per axis.
  DisturbanceStagesT<P> at_span(double t, double hh) const {
    DisturbanceStagesT<P> s{bias, bias, bias};
    for (int i = 0; i < 3; ++i) {
      const P a = amplitude[i];
      if (qm::all(a == 0.0)) continue;
      const P w = frequency_rad_s[i], ph = phase_rad[i];
      const auto on = !(a == 0.0);
      s.start[i] = qm::select(on, P(s.start[i] + a * qm::sin(P(w * t + ph))), s.start[i]);
      s.half[i] = qm::select(on, P(s.half[i] + a * qm::sin(P(w * (t + 0.5 * hh) + ph))),
                             s.half[i]);
      s.end[i] =
          qm::select(on, P(s.end[i] + a * qm::sin(P(w * (t + hh) + ph))), s.end[i]);
    }
    return s;
  }
};
using DisturbanceStepper = DisturbanceStepperT<double>;

/// Force and torque disturbances of one scenario.
struct Disturbances {
  SinusoidalDisturbance
      force;  ///< Delta_F [m/s^2], inertial; small plants: input channel.
  SinusoidalDisturbance torque;  ///< Delta_tau [rad/s^2], body.
  void validate() const {
    force.validate("disturbance.force");
    torque.validate("disturbance.torque");
  }
};

}  // namespace quadmc
