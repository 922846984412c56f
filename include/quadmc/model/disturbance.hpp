#pragma once
/// @file
/// Per-axis sinusoid-plus-bias disturbances a_i sin(w_i t + phi_i) + b_i, in acceleration
/// units as the dissertation's Delta(t) (force, m/s^2, inertial frame) and delta(t)
/// (torque, rad/s^2, body frame).

#include <Eigen/Core>
#include <cmath>
#include <string>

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
/// addition formulas with cos/sin(w h/2) and cos/sin(w h) precomputed once. Template on
/// the scalar type of the time and the values (docs/design.md, scalar-templated kernels).
class DisturbanceStepper {
 public:
  DisturbanceStepper() = default;
  /// Precomputes the rotation constants for step length h [s].
  DisturbanceStepper(const SinusoidalDisturbance& d, double h) : d_(d) {
    for (int i = 0; i < 3; ++i) {
      const double w = d.frequency_rad_s[i];
      ch_[i] = std::cos(0.5 * w * h);
      sh_[i] = std::sin(0.5 * w * h);
      cf_[i] = std::cos(w * h);
      sf_[i] = std::sin(w * h);
    }
  }
  /// Values at t, t + h/2, t + h. Allocation free.
  template <class S = double>
  DisturbanceStagesT<S> at(const S& t) const {
    const Vec3<S> b = d_.bias.template cast<S>();
    DisturbanceStagesT<S> s{b, b, b};
    for (int i = 0; i < 3; ++i) {
      const double a = d_.amplitude[i];
      if (a == 0.0) continue;
      const S ph = d_.frequency_rad_s[i] * t + d_.phase_rad[i];
      const S sn = qm::sin(ph), cs = qm::cos(ph);
      s.start[i] += a * sn;
      s.half[i] += a * (sn * ch_[i] + cs * sh_[i]);
      s.end[i] += a * (sn * cf_[i] + cs * sf_[i]);
    }
    return s;
  }
  /// Values at t, t + hh/2, t + hh for a step of any length hh [s] (a plant step split
  /// at an actuator switching instant): three direct sin evaluations per axis.
  template <class S = double>
  DisturbanceStagesT<S> at_span(const S& t, double hh) const {
    const Vec3<S> b = d_.bias.template cast<S>();
    DisturbanceStagesT<S> s{b, b, b};
    for (int i = 0; i < 3; ++i) {
      const double a = d_.amplitude[i];
      if (a == 0.0) continue;
      const double w = d_.frequency_rad_s[i], ph = d_.phase_rad[i];
      s.start[i] += a * qm::sin(w * t + ph);
      s.half[i] += a * qm::sin(w * (t + 0.5 * hh) + ph);
      s.end[i] += a * qm::sin(w * (t + hh) + ph);
    }
    return s;
  }

 private:
  SinusoidalDisturbance d_;
  Eigen::Vector3d ch_{1, 1, 1}, sh_{0, 0, 0}, cf_{1, 1, 1}, sf_{0, 0, 0};
};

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
