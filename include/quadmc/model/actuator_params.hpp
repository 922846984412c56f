#pragma once
/// @file
/// Actuator stage of the quadrotor (`[actuator]`; docs/design.md, "Actuators"): a
/// first-order lag of each rotor thrust toward its command (without the mixer: of the
/// collective thrust and the three torques) and a transport delay of the commands.

namespace quadmc {

/// Actuator parameters. Both off (0) by default: the commanded wrench acts at once.
struct ActuatorParams {
  /// Motor time constant tau_m [s]: T_i' = (T_i,cmd - T_i) / tau_m, integrated with the
  /// plant (RK4); 0: no lag.
  double motor_tau_s{0.0};
  /// Transport delay d [s] of the commands: the command computed at t_k acts from
  /// t_k + d, exactly (a switching instant inside a plant step splits that step); 0:
  /// none. Before t = d the trim command acts (hover thrust of the nominal mass, zero
  /// torque).
  double delay_s{0.0};

  bool lag() const { return motor_tau_s > 0.0; }    ///< motor lag on
  bool delay() const { return delay_s > 0.0; }      ///< transport delay on
  bool active() const { return lag() || delay(); }  ///< any actuator dynamics
  /// Throws std::invalid_argument naming `actuator.<key>`, the value and the
  /// constraint: both finite and >= 0, the delay at most 10 s.
  void validate() const;
};

}  // namespace quadmc
