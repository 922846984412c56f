/* quadmc controller plug-in ABI, version 1 (docs/plugins.md).
 *
 * A plug-in is a shared object exporting one C function,
 *
 *     QUADMC_PLUGIN_EXPORT const quadmc_controller* quadmc_controller_entry(void);
 *
 * returning a table that lives as long as the shared object (a static const). quadmc
 * loads it with `--plugin FILE.so` or `[plugins] paths = FILE.so` and runs its controller
 * as a quadrotor variant named `name`, paired with the built-in laws on the same cases.
 * Its parameters become config keys `gains.<name>.<param>`: sampled, swept, set with
 * `--set`, listed by `quadmc list` and stored in every result file's config.
 *
 * Frames and units are those of the rest of quadmc (docs/design.md, "Plant"): inertial
 * frame NED (z down, gravity +g e3), body frame FRD; SI units; the rotor thrust acts
 * along -b3 (so hovering needs thrust_n = m g > 0 and attitude R = I).
 *
 * Threads: quadmc calls a plug-in from many threads at once, each on its own run (its own
 * `state`); the functions must not keep other mutable data (globals) of their own.
 * Per run: quadmc zeroes `state_size` bytes (aligned to 16), calls init once, then
 * compute once per control period (t = 0, dt, 2 dt, ...), on every thread count the same
 * calls in the same order: a plug-in that is a pure function of its arguments and its
 * state gives bit-identical studies for any thread count, shard or resume.
 *
 * Plain C99: no C++ or Eigen types; every struct is doubles, ints and pointers. quadmc
 * refuses a table whose abi_version differs from QUADMC_PLUGIN_ABI_VERSION.
 */
#ifndef QUADMC_PLUGIN_H_
#define QUADMC_PLUGIN_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define QUADMC_PLUGIN_ABI_VERSION 1u
/* The one symbol quadmc looks up. */
#define QUADMC_PLUGIN_ENTRY "quadmc_controller_entry"
#define QUADMC_PLUGIN_MESSAGE_SIZE 160

#if defined(__GNUC__)
#define QUADMC_PLUGIN_EXPORT __attribute__((visibility("default")))
#else
#define QUADMC_PLUGIN_EXPORT
#endif

/* One parameter: the config key gains.<plugin name>.<name>. */
typedef struct quadmc_param {
  const char* name;     /* [A-Za-z0-9_]+, unique within the plug-in */
  double default_value; /* value when the config does not set it */
  double min_value;     /* declared range, inclusive: a value outside is refused */
  double max_value;     /*   (exit 2 naming the key), sampled values included */
  const char* unit;     /* e.g. "1/s^2" (documentation) */
  const char* doc;      /* one line (quadmc list) */
} quadmc_param;

/* What the controller is told once per run: the nominal vehicle (not the true one,
 * which the study samples) and the control period. */
typedef struct quadmc_setup {
  double mass_kg;         /* m0 [kg] (nominal.mass_kg) */
  double inertia_kgm2[3]; /* J0 diagonal (Jxx, Jyy, Jzz) [kg m^2], body FRD */
  double gravity_m_s2;    /* g [m/s^2] (quadmc's constant) */
  double dt_s;            /* control period 1/scenario.controller_rate_hz [s] */
} quadmc_setup;

/* What the controller sees at one control sample: the measured state (after sensor
 * noise and gyro bias when [sensor] is on; the true state otherwise) and the
 * reference. */
typedef struct quadmc_observation {
  double t_s;               /* time [s] */
  double position_m[3];     /* p, inertial NED [m] */
  double velocity_m_s[3];   /* v = p', inertial NED [m/s] */
  double rotation[9];       /* R_IB (body FRD to NED), row-major: R[3*i + j] */
  double rate_rad_s[3];     /* body rate w_B, body FRD [rad/s] */
  double ref_position_m[3]; /* p_d and its derivatives, inertial NED */
  double ref_velocity_m_s[3];
  double ref_acceleration_m_s2[3];
  double ref_jerk_m_s3[3];
  double ref_snap_m_s4[3];
  double ref_yaw_rad;       /* psi_d [rad] and its derivatives */
  double ref_yaw_rate_rad_s;
  double ref_yaw_acc_rad_s2;
} quadmc_observation;

/* The controller's command for the next control period (zero-order hold), before the
 * actuator stage (rotor mixer, motor lag, delay as configured). */
typedef struct quadmc_command {
  double thrust_n;     /* collective thrust along -b3 [N] */
  double torque_nm[3]; /* body torque, body FRD [N m] */
  /* Optional, NaN when not set (quadmc sets them to NaN before each call): */
  double attitude_error;  /* |b3 - b3d| for the att_* metrics [1] */
  double gain[3];         /* adapted gain estimates for the gain_* metrics */
  /* On a non-zero return: why (NUL-terminated; the sample's status is `error`). */
  char message[QUADMC_PLUGIN_MESSAGE_SIZE];
} quadmc_command;

/* The table a plug-in exports. */
typedef struct quadmc_controller {
  uint32_t abi_version;        /* QUADMC_PLUGIN_ABI_VERSION */
  const char* name;            /* the variant's name: [a-z0-9_+-]+, not a built-in's */
  const char* description;     /* one line (quadmc list) */
  uint32_t param_count;        /* entries of params (0: none) */
  const quadmc_param* params;  /* param values reach init and compute in this order */
  size_t state_size;           /* bytes of per-run state (0: none) */
  /* Once per run, before the first compute: state zeroed. Non-zero return: the sample's
   * status is `error` with `message` (QUADMC_PLUGIN_MESSAGE_SIZE bytes, pre-zeroed). */
  int (*init)(void* state, const double* params, const quadmc_setup* setup,
              char* message);
  /* Once per control period. Non-zero return: status `error` with out->message; a
   * non-finite command: status `nonfinite`. */
  int (*compute)(void* state, const double* params, const quadmc_observation* obs,
                 quadmc_command* out);
  /* Optional (may be NULL): once when a run ends (after init succeeded), to release
   * what init acquired. */
  void (*finish)(void* state);
} quadmc_controller;

typedef const quadmc_controller* (*quadmc_controller_entry_fn)(void);

#ifdef __cplusplus
}
#endif

#endif /* QUADMC_PLUGIN_H_ */
