#pragma once
/// @file
/// Gains of the PX4-style cascade `pid` (`[gains.pid]`; docs/design.md, "Baseline
/// laws"). Defaults: PX4 v1.14 multicopter parameter defaults (the PX4 name of each is
/// given). Position and velocity gains are in PX4's physical units; thrust limits are
/// fractions of the vehicle's full thrust thrust_to_weight m0 g; the rate-loop gains
/// act, as in PX4, on the normalised torque (1 = the vehicle's maximum torque about the
/// axis: l T_max about roll and pitch, 2 c T_max about yaw, T_max the rotor limit), so
/// they scale with each preset's geometry and rotor limit.

#include <Eigen/Core>

#include "quadmc/math/scalar.hpp"

namespace quadmc {

/// Gains and limits of the `pid` cascade, per axis (x, y, z) or (roll, pitch, yaw), in
/// scalar type S (double; a batch type holding each lane's gains in the batched engine).
template <class S = double>
struct PidGainsT {
  Vec3<S> pos_p{0.95, 0.95, 1.0};      ///< MPC_XY_P, MPC_Z_P [1/s]
  Vec3<S> vel_p{1.8, 1.8, 4.0};        ///< MPC_XY_VEL_P_ACC, MPC_Z_VEL_P_ACC [1/s]
  Vec3<S> vel_i{0.4, 0.4, 2.0};        ///< MPC_XY_VEL_I_ACC, MPC_Z_VEL_I_ACC [1/s^2]
  Vec3<S> vel_d{0.2, 0.2, 0.0};        ///< MPC_XY_VEL_D_ACC, MPC_Z_VEL_D_ACC [1]
  S vel_max_xy{12.0};                  ///< MPC_XY_VEL_MAX [m/s]
  S vel_max_up{3.0};                   ///< MPC_Z_VEL_MAX_UP [m/s]
  S vel_max_down{1.5};                 ///< MPC_Z_VEL_MAX_DN [m/s]
  S tilt_max_rad{0.7853981633974483};  ///< MPC_TILTMAX_AIR = 45 deg [rad]
  S thrust_min{0.12};                  ///< MPC_THR_MIN [fraction of full thrust]
  S thrust_max{1.0};                   ///< MPC_THR_MAX [fraction of full thrust]
  S thrust_xy_margin{0.3};             ///< MPC_THR_XY_MARG [fraction]
  Vec3<S> att_p{6.5, 6.5, 2.8};        ///< MC_ROLL_P, MC_PITCH_P, MC_YAW_P [1/s]
  S yaw_weight{0.4};                   ///< MC_YAW_WEIGHT [1]
  /// MC_ROLLRATE_MAX, MC_PITCHRATE_MAX = 220 deg/s, MC_YAWRATE_MAX = 200 deg/s [rad/s]
  Vec3<S> rate_max{3.839724354387525, 3.839724354387525, 3.490658503988659};
  Vec3<S> rate_p{0.15, 0.15, 0.2};      ///< MC_*RATE_P [1/(rad/s)]
  Vec3<S> rate_i{0.2, 0.2, 0.1};        ///< MC_*RATE_I [1/rad]
  Vec3<S> rate_d{0.003, 0.003, 0.0};    ///< MC_*RATE_D [1/(rad/s^2)]
  Vec3<S> rate_int_lim{0.3, 0.3, 0.3};  ///< MC_RR/PR/YR_INT_LIM [1]
  /// Low-pass cutoff of the rate controller's D term (finite difference of the measured
  /// body rate): IMU_DGYRO_CUTOFF [Hz].
  S dterm_cutoff_hz{30.0};
  /// Low-pass cutoff of the velocity derivative (finite difference of the measured
  /// velocity, the velocity controller's D input): MPC_VELD_LP [Hz].
  S veld_lp_hz{5.0};
  /// Throws std::invalid_argument naming `gains.pid.<key>`.
  void validate() const;

  /// Calls f(this field, o's field) for every field, in declaration order.
  template <class O, class F>
  void for_each_field(const PidGainsT<O>& o, F&& f) {
    for_each_projection<O>([&](auto& field, const auto& proj) { f(field, proj(o)); });
  }
  /// Calls f(this field, proj) for every field, in declaration order, proj(o) being the
  /// same field of a PidGainsT<O> o (the batched engine gathers the lanes' gains with it).
  template <class O, class F>
  void for_each_projection(F&& f) {
#define QUADMC_PID_FIELD(name) f(name, [](const PidGainsT<O>& o) -> const auto& { return o.name; })
    QUADMC_PID_FIELD(pos_p);
    QUADMC_PID_FIELD(vel_p);
    QUADMC_PID_FIELD(vel_i);
    QUADMC_PID_FIELD(vel_d);
    QUADMC_PID_FIELD(vel_max_xy);
    QUADMC_PID_FIELD(vel_max_up);
    QUADMC_PID_FIELD(vel_max_down);
    QUADMC_PID_FIELD(tilt_max_rad);
    QUADMC_PID_FIELD(thrust_min);
    QUADMC_PID_FIELD(thrust_max);
    QUADMC_PID_FIELD(thrust_xy_margin);
    QUADMC_PID_FIELD(att_p);
    QUADMC_PID_FIELD(yaw_weight);
    QUADMC_PID_FIELD(rate_max);
    QUADMC_PID_FIELD(rate_p);
    QUADMC_PID_FIELD(rate_i);
    QUADMC_PID_FIELD(rate_d);
    QUADMC_PID_FIELD(rate_int_lim);
    QUADMC_PID_FIELD(dterm_cutoff_hz);
    QUADMC_PID_FIELD(veld_lp_hz);
#undef QUADMC_PID_FIELD
  }
};
template <>
void PidGainsT<double>::validate() const;
using PidGains = PidGainsT<double>;

}  // namespace quadmc
