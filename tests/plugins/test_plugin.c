/* Plug-ins for the plug-in tests (tests/cli/plugin_cli_test.cpp), one shared object per
 * QP_* definition: a hover law that is fine (QP_OK), or one broken in one way each. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <quadmc/plugin.h>

#ifndef QP_NAME
#define QP_NAME "qp_test"
#endif
#ifndef QP_ABI
#define QP_ABI QUADMC_PLUGIN_ABI_VERSION
#endif
#ifndef QP_DEFAULT
#define QP_DEFAULT 2.0
#endif

static const quadmc_param params[] = {
    {"k", QP_DEFAULT, 0.0, 10.0, "1/s^2", "position gain"},
    {"fail_at", 1e9, 0.0, 1e9, "s", "time of the injected failure"},
};
typedef struct { double m, g; long calls; } qp_state;

static int init(void* s, const double* k, const quadmc_setup* su, char* msg) {
  qp_state* st = (qp_state*)s;
  (void)k; (void)msg;
  st->m = su->mass_kg;
  st->g = su->gravity_m_s2;
  return st->calls != 0; /* the state must come zeroed */
}

static int compute(void* s, const double* k, const quadmc_observation* o,
                   quadmc_command* u) {
  qp_state* st = (qp_state*)s;
  ++st->calls;
  /* QP_CRASH_AFTER=n: a segmentation fault at the process's n-th call (a crash inside
   * native plug-in code, for the resume test; one thread: deterministic). */
  static long process_calls = 0;
  const char* crash = getenv("QP_CRASH_AFTER");
  if (crash != NULL && ++process_calls >= atol(crash)) *(volatile int*)0 = 1;
  /* Vertical PD about hover, level attitude held by a rate damper. */
  const double ez = o->position_m[2] - o->ref_position_m[2];
  const double vz = o->velocity_m_s[2] - o->ref_velocity_m_s[2];
  u->thrust_n = st->m * (st->g + k[0] * ez + 2.0 * sqrt(k[0]) * vz);
  for (int i = 0; i < 3; ++i) u->torque_nm[i] = -0.02 * o->rate_rad_s[i];
  if (o->t_s >= k[1]) {
#if defined(QP_NAN)
    u->thrust_n = NAN;
#else
    snprintf(u->message, QUADMC_PLUGIN_MESSAGE_SIZE, "injected failure at call %ld", st->calls);
    return 7;
#endif
  }
  return 0;
}

static const quadmc_controller table = {QP_ABI, QP_NAME, "test plug-in", 2, params,
                                        sizeof(qp_state), init, compute, NULL};

#ifndef QP_NO_ENTRY
QUADMC_PLUGIN_EXPORT const quadmc_controller* quadmc_controller_entry(void) { return &table; }
#else
QUADMC_PLUGIN_EXPORT const quadmc_controller* some_other_symbol(void) { return &table; }
#endif
