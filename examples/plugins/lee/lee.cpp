// The built-in `lee` (Lee, Leok and McClamroch, CDC 2010) as a C++ controller plug-in:
// the same law header, quadmc/control/geometric/lee.hpp, behind the C table of
// quadmc/plugin.h. Given the same gains (gains.lee_abi.* = gains.lee.*) it gives the
// built-in's trajectories bit for bit (tests/cli/plugin_cli_test.cpp): what the ABI
// passes is exactly what the built-in controller reads. Build: examples/plugins/lee/
// CMakeLists.txt (needs quadmc's headers and Eigen).

#include <quadmc/plugin.h>

#include <cstdio>

#include "quadmc/control/geometric/lee.hpp"

namespace {

enum { kKx, kKv, kKR, kKW };
// Defaults: the paper's gains for its vehicle (preset lee2010), as the built-in's.
const quadmc_param kParams[] = {
    {"kx", 16.0, 0.0, 1e4, "1/s^2", "position gain kx per kg of nominal mass"},
    {"kv", 5.6, 0.0, 1e3, "1/s", "velocity gain kv per kg of nominal mass"},
    {"kR", 8.81, 0.0, 1e4, "N m", "attitude gain"},
    {"kW", 2.54, 0.0, 1e4, "N m s", "rate gain"},
};

struct State {
  double m0;
  double J0[3];
};

int init(void* state, const double*, const quadmc_setup* s, char*) {
  State* st = static_cast<State*>(state);
  st->m0 = s->mass_kg;
  for (int i = 0; i < 3; ++i) st->J0[i] = s->inertia_kgm2[i];
  return 0;
}

Eigen::Vector3d vec(const double* v) { return {v[0], v[1], v[2]}; }

int compute(void* state, const double* k, const quadmc_observation* o,
            quadmc_command* u) {
  const State* st = static_cast<const State*>(state);
  quadmc::LeeGains g;
  g.kx_per_kg = k[kKx];
  g.kv_per_kg = k[kKv];
  g.kR = k[kKR];
  g.kW = k[kKW];
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = o->rotation[3 * i + j];
  const quadmc::geometric::LeeReference r{
      vec(o->ref_position_m), vec(o->ref_velocity_m_s), vec(o->ref_acceleration_m_s2),
      vec(o->ref_jerk_m_s3),  vec(o->ref_snap_m_s4),    o->ref_yaw_rad,
      o->ref_yaw_rate_rad_s,  o->ref_yaw_acc_rad_s2};
  const quadmc::geometric::LeeCommand c = quadmc::geometric::lee_command(
      g, st->m0, vec(st->J0), vec(o->position_m), vec(o->velocity_m_s), R,
      vec(o->rate_rad_s), r);
  if (const char* why = quadmc::geometric::singular_message(c.desired)) {
    std::snprintf(u->message, QUADMC_PLUGIN_MESSAGE_SIZE, "%s", why);
    return 1;
  }
  u->thrust_n = c.thrust_n;
  for (int i = 0; i < 3; ++i) u->torque_nm[i] = c.moment_nm[i];
  u->attitude_error = (R.col(2) - c.desired.Rd.col(2)).norm();
  return 0;
}

const quadmc_controller kTable = {QUADMC_PLUGIN_ABI_VERSION,
                                  "lee_abi",
                                  "lee (geometric SE(3)) through the plug-in ABI",
                                  sizeof kParams / sizeof kParams[0],
                                  kParams,
                                  sizeof(State),
                                  init,
                                  compute,
                                  nullptr};

}  // namespace

extern "C" QUADMC_PLUGIN_EXPORT const quadmc_controller* quadmc_controller_entry(void) {
  return &kTable;
}
