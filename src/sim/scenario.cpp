#include "quadmc/sim/scenario.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace quadmc {

void NominalModel::validate() const {
  auto fail = [](const char* key, double v, const char* what) {
    std::ostringstream os;
    os << "nominal." << key << " = " << v << " violates " << what;
    throw std::invalid_argument(os.str());
  };
  if (!(std::isfinite(mass_kg) && mass_kg > 0.0)) fail("mass", mass_kg, "mass > 0");
  const char* k[3] = {"inertia_xx", "inertia_yy", "inertia_zz"};
  for (int i = 0; i < 3; ++i) {
    if (!(std::isfinite(inertia_kgm2[i]) && inertia_kgm2[i] > 0.0))
      fail(k[i], inertia_kgm2[i], "inertia > 0");
  }
}

namespace {

void check(bool ok, const char* key, double v, const char* what) {
  if (ok) return;
  std::ostringstream os;
  os << key << " = " << v << " violates " << what;
  throw std::invalid_argument(os.str());
}

// fail.oscillation_*: a positive window and rate always; with the check on, a quadrotor
// (the plant with a body rate and no reference of its own in it) and a window of at least
// one control sample within the run.
void validate_oscillation(const Scenario& sc) {
  const FailureLimits& f = sc.fail;
  check(std::isfinite(f.oscillation_window_s) && f.oscillation_window_s > 0.0,
        "fail.oscillation_window_s", f.oscillation_window_s, "oscillation_window_s > 0");
  check(std::isfinite(f.oscillation_rate_rad_s) && f.oscillation_rate_rad_s > 0.0,
        "fail.oscillation_rate_rad_s", f.oscillation_rate_rad_s,
        "oscillation_rate_rad_s > 0");
  if (!f.oscillation) return;
  if (sc.plant != PlantKind::kQuadrotor)
    throw std::invalid_argument(
        "fail.oscillation (the sustained-oscillation check on |w|) applies to "
        "scenario.plant = quadrotor only");
  std::ostringstream os;
  os << "oscillation_window_s <= scenario.duration_s = " << sc.sim.duration_s;
  check(f.oscillation_window_s <= sc.sim.duration_s * (1.0 + 1e-12),
        "fail.oscillation_window_s", f.oscillation_window_s, os.str().c_str());
  check(f.oscillation_samples(sc.sim.controller_rate_hz) >= 1, "fail.oscillation_window_s",
        f.oscillation_window_s, "oscillation_window_s >= one control period");
}

}  // namespace

void Scenario::validate() const {
  check(std::isfinite(sim.duration_s) && sim.duration_s > 0.0, "scenario.duration_s",
        sim.duration_s, "duration_s > 0");
  check(std::isfinite(sim.controller_rate_hz) && sim.controller_rate_hz > 0.0,
        "scenario.controller_rate_hz", sim.controller_rate_hz, "controller_rate_hz > 0");
  check(sim.substeps >= 1 && sim.substeps <= 1000, "scenario.substeps", sim.substeps,
        "1 <= substeps <= 1000");
  if (!(sim.duration_s * sim.controller_rate_hz <= 1e9)) {
    // Both keys make the step count: name both (either may be the one mistyped).
    std::ostringstream os;
    os << "scenario.duration_s = " << sim.duration_s << " with scenario.controller_rate_hz = "
       << sim.controller_rate_hz << " is " << sim.duration_s * sim.controller_rate_hz
       << " control steps, more than 1e9 (duration_s * controller_rate_hz <= 1e9)";
    throw std::invalid_argument(os.str());
  }
  // At least one control period, and not one longer than the run (it would simulate
  // past duration_s).
  check(sim.duration_s * sim.controller_rate_hz >= 1.0, "scenario.duration_s",
        sim.duration_s,
        "duration_s >= one control period 1 / scenario.controller_rate_hz (a run needs "
        "at least one control step)");
  check(std::isfinite(sim.smc2_I), "scenario.smc2_I", sim.smc2_I, "finite");
  check(sim.trace_stride >= 1, "output.trace_stride", sim.trace_stride,
        "trace_stride >= 1");
  trajectory.validate();
  validate_plugin_params(*this);
  for (int i = 0; i < 3; ++i) {
    check(std::isfinite(attitude_reference.amplitude_rad[i]),
          "reference.attitude_amplitude", attitude_reference.amplitude_rad[i], "finite");
    check(std::isfinite(attitude_reference.frequency_rad_s[i]),
          "reference.attitude_frequency", attitude_reference.frequency_rad_s[i],
          "finite");
    check(initial.position_m.allFinite(), "initial.position", initial.position_m[i],
          "finite");
    check(initial.velocity_m_s.allFinite(), "initial.velocity", initial.velocity_m_s[i],
          "finite");
    check(initial.euler_rad.allFinite(), "initial.euler", initial.euler_rad[i], "finite");
    check(initial.omega_rad_s.allFinite(), "initial.omega", initial.omega_rad_s[i],
          "finite");
    check(initial.x.allFinite(), "initial.x", initial.x[i], "finite");
  }
  check(std::fabs(initial.euler_rad.y()) < 1.5707963267948966, "initial.euler_2",
        initial.euler_rad.y(), "|theta| < pi/2");
  vehicle.validate();
  nominal.validate();
  disturbance.validate();
  actuator.validate();
  wind.validate();
  sensor.validate();
  if (plant != PlantKind::kQuadrotor && sensor.active())
    throw std::invalid_argument(
        "sensor.* (measurement noise, gyro bias) applies to scenario.plant = quadrotor "
        "only");
  if (plant != PlantKind::kQuadrotor && wind.active())
    throw std::invalid_argument(
        "wind.* (rotor drag, mean wind, turbulence) applies to scenario.plant = "
        "quadrotor only");
  if (plant != PlantKind::kQuadrotor && actuator.active())
    throw std::invalid_argument(
        "actuator.motor_tau_s / actuator.delay_s apply to scenario.plant = quadrotor "
        "only (the small plants have no actuator stage)");
  translational.validate();
  attitude.validate();
  filter.validate();
  smc.validate();
  lee.validate();
  pid.validate();
  check(fail.position_m > 0.0, "fail.position_m", fail.position_m, "position_m > 0");
  check(fail.rate_rad_s > 0.0, "fail.rate_rad_s", fail.rate_rad_s, "rate_rad_s > 0");
  validate_oscillation(*this);
  metrics.validate();
}

long Scenario::steps() const {
  return std::lround(sim.duration_s * sim.controller_rate_hz);
}

}  // namespace quadmc
