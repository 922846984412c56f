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

namespace quadmc {

/// Gains and limits of the `pid` cascade, per axis (x, y, z) or (roll, pitch, yaw).
struct PidGains {
  Eigen::Vector3d pos_p{0.95, 0.95, 1.0};   ///< MPC_XY_P, MPC_Z_P [1/s]
  Eigen::Vector3d vel_p{1.8, 1.8, 4.0};     ///< MPC_XY_VEL_P_ACC, MPC_Z_VEL_P_ACC [1/s]
  Eigen::Vector3d vel_i{0.4, 0.4, 2.0};     ///< MPC_XY_VEL_I_ACC, MPC_Z_VEL_I_ACC [1/s^2]
  Eigen::Vector3d vel_d{0.2, 0.2, 0.0};     ///< MPC_XY_VEL_D_ACC, MPC_Z_VEL_D_ACC [1]
  double vel_max_xy{12.0};                  ///< MPC_XY_VEL_MAX [m/s]
  double vel_max_up{3.0};                   ///< MPC_Z_VEL_MAX_UP [m/s]
  double vel_max_down{1.5};                 ///< MPC_Z_VEL_MAX_DN [m/s]
  double tilt_max_rad{0.7853981633974483};  ///< MPC_TILTMAX_AIR = 45 deg [rad]
  double thrust_min{0.12};                  ///< MPC_THR_MIN [fraction of full thrust]
  double thrust_max{1.0};                   ///< MPC_THR_MAX [fraction of full thrust]
  double thrust_xy_margin{0.3};             ///< MPC_THR_XY_MARG [fraction]
  Eigen::Vector3d att_p{6.5, 6.5, 2.8};     ///< MC_ROLL_P, MC_PITCH_P, MC_YAW_P [1/s]
  double yaw_weight{0.4};                   ///< MC_YAW_WEIGHT [1]
  /// MC_ROLLRATE_MAX, MC_PITCHRATE_MAX = 220 deg/s, MC_YAWRATE_MAX = 200 deg/s [rad/s]
  Eigen::Vector3d rate_max{3.839724354387525, 3.839724354387525, 3.490658503988659};
  Eigen::Vector3d rate_p{0.15, 0.15, 0.2};      ///< MC_*RATE_P [1/(rad/s)]
  Eigen::Vector3d rate_i{0.2, 0.2, 0.1};        ///< MC_*RATE_I [1/rad]
  Eigen::Vector3d rate_d{0.003, 0.003, 0.0};    ///< MC_*RATE_D [1/(rad/s^2)]
  Eigen::Vector3d rate_int_lim{0.3, 0.3, 0.3};  ///< MC_RR/PR/YR_INT_LIM [1]
  /// Low-pass cutoff of the derivative terms (finite differences of the measured rate
  /// and velocity): IMU_DGYRO_CUTOFF [Hz].
  double dterm_cutoff_hz{30.0};
  /// Throws std::invalid_argument naming `gains.pid.<key>`.
  void validate() const;
};

}  // namespace quadmc
