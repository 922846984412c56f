#pragma once
/// @file
/// Scenario: everything one closed-loop simulation needs (true plant, nominal model,
/// disturbances, reference, gains, initial state, run settings). Plain data built by the
/// config layer, validated once, then shared read-only by every simulation of a sample.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "quadmc/control/attitude_gains.hpp"
#include "quadmc/control/command_filter_params.hpp"
#include "quadmc/control/geometric/lee_gains.hpp"
#include "quadmc/control/nested_saturation_params.hpp"
#include "quadmc/control/px4/pid_gains.hpp"
#include "quadmc/control/smc_gains.hpp"
#include "quadmc/model/actuator_params.hpp"
#include "quadmc/model/disturbance.hpp"
#include "quadmc/model/sensor_params.hpp"
#include "quadmc/model/vehicle_params.hpp"
#include "quadmc/model/wind.hpp"
#include "quadmc/sim/metric.hpp"
#include "quadmc/sim/plugin.hpp"
#include "quadmc/sim/trajectory.hpp"

namespace quadmc {

/// Simulated plant (`scenario.plant`). The order is that of the plant rows of the
/// variant registry (src/sim/registry.hpp), which names them.
enum class PlantKind {
  kQuadrotor,    ///< full rigid-body quadrotor (docs/design.md, "Plant")
  kIntegrator3,  ///< x1' = x2, x2' = x3, x3' = u + delta (dissertation 5.3)
  kAttitude,     ///< rotational dynamics only, Euler references (ch. 6-7)
  kSmc2,         ///< x'' = I sin x + delta + u (ch. 7 examples)
};

/// Controller's nominal model (diagonal inertia, as the laws assume).
struct NominalModel {
  double mass_kg{0.65};                                  ///< m0 [kg]
  Eigen::Vector3d inertia_kgm2{7.5e-3, 7.5e-3, 1.3e-2};  ///< J0 diagonal [kg m^2]
  void validate() const;  ///< throws std::invalid_argument naming `nominal.<key>`
};

/// How the initial body rate is chosen (`initial.omega`).
enum class OmegaInit { kZero, kReference, kValue };

/// Initial state.
struct InitialState {
  Eigen::Vector3d position_m{0.0, 0.0, 0.0};    ///< p(0) [m], inertial
  Eigen::Vector3d velocity_m_s{0.0, 0.0, 0.0};  ///< v(0) [m/s], inertial
  Eigen::Vector3d euler_rad{0.0, 0.0, 0.0};     ///< (phi, theta, psi)(0) [rad]
  OmegaInit omega_mode{OmegaInit::kZero};       ///< zero | reference | value
  Eigen::Vector3d omega_rad_s{0.0, 0.0, 0.0};  ///< w_B(0) [rad/s] when omega_mode = value
  Eigen::Vector3d x{0.0, 0.0, 0.0};  ///< small plants: integrator3 x, smc2 (x, x')
};

/// Euler-angle references a_i sin(w_i t) of the attitude plant.
struct AttitudeReferenceParams {
  Eigen::Vector3d amplitude_rad{0.2, 0.2, 0.0};  ///< (phi, theta, psi) amplitudes [rad]
  Eigen::Vector3d frequency_rad_s{3.141592653589793, 1.5707963267948966,
                                  3.141592653589793};
};

/// Run settings.
struct SimSettings {
  double duration_s{60.0};            ///< simulated time [s]
  double controller_rate_hz{1000.0};  ///< control (zero-order-hold) rate [Hz]
  int substeps{1};                    ///< RK4 steps of the plant per control period
  double smc2_I{2.0};                 ///< smc2 plant coefficient I (true value)
  int trace_stride{1};                ///< record every n-th control sample in traces
};

/// Failure limits (docs/design.md, "Closed loop").
struct FailureLimits {
  double position_m{10.0};   ///< |e| above this: diverged
  double rate_rad_s{100.0};  ///< |w|_inf above this: diverged
  bool overturn{true};       ///< R33 <= 0 is a failure (off: a recovery from inverted)
  /// Sustained-oscillation check (quadrotor): the run ends `oscillating` when the RMS of
  /// |w| over its last oscillation_window_s exceeds oscillation_rate_rad_s. Off by
  /// default; `quadmc margin` turns it on unless the config sets it (docs/design.md,
  /// "Closed loop").
  bool oscillation{false};
  double oscillation_window_s{5.0};    ///< tail window of the check [s]
  double oscillation_rate_rad_s{1.0};  ///< RMS |w| over the window above this [rad/s]
  /// Samples of the tail window at the control rate rate_hz (>= 1 when valid).
  long oscillation_samples(double rate_hz) const {
    return std::lround(oscillation_window_s * rate_hz);
  }
};

/// One fully specified simulation case.
struct Scenario {
  PlantKind plant{PlantKind::kQuadrotor};
  std::string vehicle_preset{"os4"};  ///< name of the preset the vehicle started from
  SimSettings sim;
  TrajectoryParams trajectory;
  AttitudeReferenceParams attitude_reference;
  VehicleParams vehicle;  ///< true plant
  NominalModel nominal;   ///< controller's model
  Disturbances disturbance;
  ActuatorParams actuator;  ///< motor lag and transport delay (quadrotor)
  WindParams wind;          ///< mean wind, Dryden turbulence, rotor drag (quadrotor)
  SensorParams sensor;      ///< measurement noise and gyro bias (quadrotor)
  /// Key of the stochastic sources of this case (turbulence): set per sample by the
  /// study (SampleGenerator::seed_of), so a replayed sample draws the same realisation;
  /// 0 for a nominal run.
  std::uint64_t noise_seed{0};
  NestedSaturationParams translational;
  AttitudeGains attitude;
  CommandFilterParams filter;
  SmcGains smc;
  LeeGains lee;  ///< geometric SE(3) baseline `lee`
  PidGains pid;  ///< PX4-style cascade baseline `pid`
  /// The loaded plug-ins' parameters `gains.<plug-in>.<param>` (quadmc/sim/plugin.hpp),
  /// each plug-in's at its PluginInfo::param_offset; empty without plug-ins.
  std::vector<double> plugin_params = plugin_param_defaults();
  InitialState initial;
  FailureLimits fail;
  MetricSettings metrics;

  /// Validates every part; throws std::invalid_argument naming the key and value.
  void validate() const;
  /// Number of control periods of the run.
  long steps() const;
  /// Control period [s].
  double dt() const { return 1.0 / sim.controller_rate_hz; }
};

}  // namespace quadmc
