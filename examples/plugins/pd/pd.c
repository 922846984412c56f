/* A quadmc controller plug-in in C: PD position control to a thrust direction, PD
 * attitude control on SO(3) (docs/plugins.md). NED, thrust along -b3. Build it with
 * examples/plugins/pd/CMakeLists.txt; run it with
 *   quadmc run study.ini --plugin build/pd.so --set study.variants=pd,lee,rteel+asbs2 */
#include <math.h>
#include <quadmc/plugin.h>

enum { KP, KD, KR, KW };
static const quadmc_param params[] = {
    {"kp", 16.0, 0.0, 1e4, "1/s^2", "position gain"},
    {"kd", 5.6, 0.0, 1e3, "1/s", "velocity gain"},
    {"kR", 106.0, 0.0, 1e5, "1/s^2", "attitude gain (per unit inertia)"},
    {"kw", 30.5, 0.0, 1e3, "1/s", "body-rate gain"},
};
typedef struct { double m, J[3], g; } pd_state;

static int init(void* s, const double* k, const quadmc_setup* su, char* msg) {
  pd_state* st = (pd_state*)s;
  (void)k; (void)msg;
  st->m = su->mass_kg; st->g = su->gravity_m_s2;
  for (int i = 0; i < 3; ++i) st->J[i] = su->inertia_kgm2[i];
  return 0;
}

static void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

static int compute(void* s, const double* k, const quadmc_observation* o,
                   quadmc_command* u) {
  const pd_state* st = (const pd_state*)s;
  const double* R = o->rotation;
  double F[3], b3d[3], b1c[3], b2d[3], b1d[3], Rd[9], eR[3], n = 0.0, n2 = 0.0;
  for (int i = 0; i < 3; ++i) { /* F = m (a_d - kp e - kd e' - g e3): -T b3 wanted */
    F[i] = st->m * (o->ref_acceleration_m_s2[i] - k[KP] * (o->position_m[i] - o->ref_position_m[i]) -
                    k[KD] * (o->velocity_m_s[i] - o->ref_velocity_m_s[i]) - (i == 2 ? st->g : 0.0));
    n += F[i] * F[i];
  }
  n = sqrt(n);
  if (!(n > 1e-9)) { u->message[0] = 'F'; u->message[1] = '\0'; return 1; }
  for (int i = 0; i < 3; ++i) b3d[i] = -F[i] / n;
  u->thrust_n = -(F[0] * R[2] + F[1] * R[5] + F[2] * R[8]); /* -F . (R e3) */
  b1c[0] = cos(o->ref_yaw_rad); b1c[1] = sin(o->ref_yaw_rad); b1c[2] = 0.0;
  cross(b3d, b1c, b2d);
  for (int i = 0; i < 3; ++i) n2 += b2d[i] * b2d[i];
  n2 = sqrt(n2);
  for (int i = 0; i < 3; ++i) b2d[i] /= n2;
  cross(b2d, b3d, b1d);
  for (int i = 0; i < 3; ++i) { Rd[3 * i] = b1d[i]; Rd[3 * i + 1] = b2d[i]; Rd[3 * i + 2] = b3d[i]; }
  /* e_R = vee(Rd^T R - R^T Rd) / 2 */
  double M[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double a = 0.0, b = 0.0;
      for (int l = 0; l < 3; ++l) { a += Rd[3 * l + i] * R[3 * l + j]; b += R[3 * l + i] * Rd[3 * l + j]; }
      M[3 * i + j] = a - b;
    }
  eR[0] = 0.5 * M[7]; eR[1] = 0.5 * M[2]; eR[2] = 0.5 * M[3];
  for (int i = 0; i < 3; ++i)
    u->torque_nm[i] = st->J[i] * (-k[KR] * eR[i] - k[KW] * o->rate_rad_s[i]);
  u->attitude_error = sqrt((R[2] - b3d[0]) * (R[2] - b3d[0]) + (R[5] - b3d[1]) * (R[5] - b3d[1]) +
                           (R[8] - b3d[2]) * (R[8] - b3d[2]));
  return 0;
}

static const quadmc_controller table = {QUADMC_PLUGIN_ABI_VERSION, "pd",
    "PD position and SO(3) attitude control (example plug-in)",
    sizeof params / sizeof params[0], params, sizeof(pd_state), init, compute, NULL};

QUADMC_PLUGIN_EXPORT const quadmc_controller* quadmc_controller_entry(void) { return &table; }
