#include "quadmc/study/parameters.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>

#include "quadmc/sim/plant_info.hpp"

namespace quadmc {

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;  // commas inside parentheses belong to the item ("f(a, b), c": 2 items)
  for (char c : text) {
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (c == ',' && depth == 0) {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(trim(cur));
  return out;
}

std::string format_real(double v) {
  // Shortest representation that parses back to the same double.
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

double parse_real(const std::string& key, const std::string& text) {
  const std::string t = trim(text);
  if (t.empty())
    throw ConfigError("config key '" + key + "': empty value, expected a number");
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size()) {
    throw ConfigError("config key '" + key + "': '" + t + "' is not a number");
  }
  if (errno == ERANGE) {  // a number, but none a double holds
    throw ConfigError("config key '" + key + "': '" + t + "' is " +
                      (std::fabs(v) > 1.0 ? "beyond the largest double (1.8e308)"
                                          : "below the smallest normal double (2.2e-308)"));
  }
  if (!std::isfinite(v)) {
    throw ConfigError("config key '" + key + "': '" + t + "' is not a finite number");
  }
  return v;
}

namespace {

long parse_int(const std::string& key, const std::string& text) {
  const std::string t = trim(text);
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(t.c_str(), &end, 10);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE) {
    throw ConfigError("config key '" + key + "': '" + t + "' is not an integer");
  }
  return v;
}

bool parse_bool(const std::string& key, const std::string& text) {
  std::string t = trim(text);
  std::transform(t.begin(), t.end(), t.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (t == "true" || t == "1" || t == "yes" || t == "on") return true;
  if (t == "false" || t == "0" || t == "no" || t == "off") return false;
  throw ConfigError("config key '" + key + "': '" + trim(text) +
                    "' is not a boolean (true/false)");
}

std::string suffix_of(char family, int i) {
  const char* xs = "xyz";
  return family == 'x' ? std::string(1, xs[i]) : std::to_string(i + 1);
}

// ---- builders
// --------------------------------------------------------------------------

using ElemFn = std::function<double*(Scenario&, int)>;

ParamDef real(const char* section, const char* name, const char* unit, const char* doc,
              std::function<double&(Scenario&)> ref) {
  ParamDef d;
  d.section = section;
  d.name = name;
  d.kind = ParamKind::kReal;
  d.unit = unit;
  d.doc = doc;
  d.element = [ref](Scenario& s, int) { return &ref(s); };
  return d;
}

ParamDef vec(const char* section, const char* name, char suffix, const char* unit,
             const char* doc, ElemFn elem) {
  ParamDef d;
  d.section = section;
  d.name = name;
  d.kind = ParamKind::kVector;
  d.suffix = suffix;
  d.unit = unit;
  d.doc = doc;
  d.element = std::move(elem);
  return d;
}

ParamDef vec3(const char* section, const char* name, char suffix, const char* unit,
              const char* doc, std::function<Eigen::Vector3d&(Scenario&)> ref) {
  return vec(section, name, suffix, unit, doc,
             [ref](Scenario& s, int i) { return &ref(s)[i]; });
}

ParamDef integer(const char* section, const char* name, const char* doc,
                 std::function<int&(Scenario&)> ref) {
  ParamDef d;
  d.section = section;
  d.name = name;
  d.kind = ParamKind::kInt;
  d.doc = doc;
  const std::string key = d.key();
  d.set_text = [ref, key](Scenario& s, const std::string& v) {
    const long x = parse_int(key, v);
    if (x < 1 || x > 1000000) {
      throw ConfigError("config key '" + key + "' = " + trim(v) +
                        " must be in [1, 1000000]");
    }
    ref(s) = static_cast<int>(x);
  };
  d.get_text = [ref](const Scenario& s) {
    return std::to_string(ref(const_cast<Scenario&>(s)));
  };
  return d;
}

ParamDef boolean(const char* section, const char* name, const char* doc,
                 std::function<bool&(Scenario&)> ref) {
  ParamDef d;
  d.section = section;
  d.name = name;
  d.kind = ParamKind::kBool;
  d.doc = doc;
  const std::string key = d.key();
  d.set_text = [ref, key](Scenario& s, const std::string& v) {
    ref(s) = parse_bool(key, v);
  };
  d.get_text = [ref](const Scenario& s) {
    return ref(const_cast<Scenario&>(s)) ? std::string("true") : std::string("false");
  };
  return d;
}

template <class E>
ParamDef choice(const char* section, const char* name, const char* doc,
                std::vector<std::string> names, std::function<E&(Scenario&)> ref) {
  ParamDef d;
  d.section = section;
  d.name = name;
  d.kind = ParamKind::kChoice;
  d.doc = doc;
  d.choices = names;
  const std::string key = d.key();
  d.set_text = [ref, key, names](Scenario& s, const std::string& v) {
    const std::string t = trim(v);
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == t) {
        ref(s) = static_cast<E>(i);
        return;
      }
    }
    std::string all;
    for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
    throw ConfigError("config key '" + key + "': unknown value '" + t + "'" +
                      did_you_mean(nearest_all(t, names)) + " (valid: " + all + ")");
  };
  d.get_text = [ref, names](const Scenario& s) {
    return names[static_cast<std::size_t>(ref(const_cast<Scenario&>(s)))];
  };
  return d;
}

const std::vector<std::string> kSwitchingNames{"tanh", "sign", "sat"};

// Per-axis translational gain accessor: field 0 = M, 1 = L, 2 = K.
double& trans_gain(Scenario& s, int axis, int field, int level) {
  NestedSaturationAxis& a = s.translational.axis[static_cast<std::size_t>(axis)];
  if (field == 0) return a.level[static_cast<std::size_t>(level)].M;
  if (field == 1) return a.level[static_cast<std::size_t>(level)].L;
  return a.k[static_cast<std::size_t>(level)];
}

bool axes_equal(const Scenario& s, int field) {
  Scenario& m = const_cast<Scenario&>(s);
  for (int a = 1; a < 3; ++a)
    for (int l = 0; l < 3; ++l)
      if (trans_gain(m, a, field, l) != trans_gain(m, 0, field, l)) return false;
  return true;
}

std::vector<ParamDef> build() {
  std::vector<ParamDef> P;
  // [scenario]
  P.push_back(choice<PlantKind>("scenario", "plant", "simulated plant", plant_names(),
                                [](Scenario& s) -> PlantKind& { return s.plant; }));
  P.push_back(choice<TrajectoryKind>(
      "scenario", "trajectory", "reference trajectory (quadrotor)", trajectory_names(),
      [](Scenario& s) -> TrajectoryKind& { return s.trajectory.kind; }));
  P.push_back(real("scenario", "duration_s", "s", "simulated time",
                   [](Scenario& s) -> double& { return s.sim.duration_s; }));
  P.push_back(real("scenario", "controller_rate_hz", "Hz",
                   "controller (zero-order hold) rate",
                   [](Scenario& s) -> double& { return s.sim.controller_rate_hz; }));
  P.push_back(integer("scenario", "substeps", "RK4 plant steps per control period",
                      [](Scenario& s) -> int& { return s.sim.substeps; }));
  P.push_back(real("scenario", "smc2_I", "1", "smc2 plant coefficient I (true value)",
                   [](Scenario& s) -> double& { return s.sim.smc2_I; }));
  P.push_back(integer("output", "trace_stride",
                      "record every n-th control sample in traces",
                      [](Scenario& s) -> int& { return s.sim.trace_stride; }));
  // vehicle.preset is applied before any other key (see build_config).
  {
    ParamDef d;
    d.section = "vehicle";
    d.name = "preset";
    d.kind = ParamKind::kChoice;
    d.doc = "vehicle preset; sets the true plant, the nominal model and the lee gains";
    d.choices = vehicle_preset_names();
    d.set_text = [](Scenario& s, const std::string& v) {
      const std::string t = trim(v);
      VehicleParams p;
      try {
        p = vehicle_preset(t);
      } catch (const std::invalid_argument& e) {
        throw ConfigError(std::string("config key 'vehicle.preset': ") + e.what());
      }
      p.mixer = s.vehicle.mixer;
      s.vehicle = p;
      s.nominal.mass_kg = p.mass_kg;
      s.nominal.inertia_kgm2 = p.inertia_kgm2;
      s.lee = lee_gains_for_preset(p);
      s.vehicle_preset = t;
    };
    d.get_text = [](const Scenario& s) { return s.vehicle_preset; };
    P.push_back(d);
  }
  // [vehicle] (true plant)
  P.push_back(real("vehicle", "mass", "kg", "true mass",
                   [](Scenario& s) -> double& { return s.vehicle.mass_kg; }));
  const char* in[3] = {"inertia_xx", "inertia_yy", "inertia_zz"};
  for (int i = 0; i < 3; ++i) {
    P.push_back(real("vehicle", in[i], "kg m^2", "true principal inertia",
                     [i](Scenario& s) -> double& { return s.vehicle.inertia_kgm2[i]; }));
  }
  const char* pr[3] = {"inertia_xy", "inertia_xz", "inertia_yz"};
  for (int i = 0; i < 3; ++i) {
    P.push_back(real("vehicle", pr[i], "kg m^2", "true product of inertia (3.22)",
                     [i](Scenario& s) -> double& { return s.vehicle.products_kgm2[i]; }));
  }
  P.push_back(real("vehicle", "inertia_scale", "1",
                   "factor on the true inertia matrix (principal moments and products)",
                   [](Scenario& s) -> double& { return s.vehicle.inertia_scale; }));
  P.push_back(real("vehicle", "arm", "m", "rotor arm length l",
                   [](Scenario& s) -> double& { return s.vehicle.arm_m; }));
  P.push_back(real("vehicle", "yaw_moment_ratio", "m", "c_Q / c_T of the mixer",
                   [](Scenario& s) -> double& { return s.vehicle.yaw_moment_ratio_m; }));
  P.push_back(real("vehicle", "thrust_to_weight", "1",
                   "rotor limit T_max = ratio m g / 4 (mixer)",
                   [](Scenario& s) -> double& { return s.vehicle.thrust_to_weight; }));
  P.push_back(boolean("vehicle", "mixer", "map the wrench through clipped rotor thrusts",
                      [](Scenario& s) -> bool& { return s.vehicle.mixer; }));
  // [nominal] (controller model)
  P.push_back(real("nominal", "mass", "kg", "controller's nominal mass m0",
                   [](Scenario& s) -> double& { return s.nominal.mass_kg; }));
  for (int i = 0; i < 3; ++i) {
    P.push_back(real("nominal", in[i], "kg m^2", "controller's nominal inertia J0",
                     [i](Scenario& s) -> double& { return s.nominal.inertia_kgm2[i]; }));
  }
  // [initial]
  P.push_back(vec3("initial", "position", 'x', "m", "initial position (NED)",
                   [](Scenario& s) -> Eigen::Vector3d& { return s.initial.position_m; }));
  P.push_back(
      vec3("initial", "velocity", 'x', "m/s", "initial velocity (NED)",
           [](Scenario& s) -> Eigen::Vector3d& { return s.initial.velocity_m_s; }));
  P.push_back(vec3("initial", "euler", '1', "rad", "initial (phi, theta, psi)",
                   [](Scenario& s) -> Eigen::Vector3d& { return s.initial.euler_rad; }));
  {
    ParamDef d =
        vec3("initial", "omega", 'x', "rad/s",
             "initial body rate: zero, reference or three numbers",
             [](Scenario& s) -> Eigen::Vector3d& { return s.initial.omega_rad_s; });
    d.kind = ParamKind::kOmega;
    d.set_text = [](Scenario& s, const std::string& v) {
      const std::string t = trim(v);
      if (t == "zero") {
        s.initial.omega_mode = OmegaInit::kZero;
        s.initial.omega_rad_s.setZero();
        return;
      }
      if (t == "reference") {
        s.initial.omega_mode = OmegaInit::kReference;
        return;
      }
      const auto items = split_list(t);
      if (items.size() != 1 && items.size() != 3) {
        throw ConfigError("config key 'initial.omega': '" + t +
                          "' must be zero, reference, or 1 or 3 numbers");
      }
      for (int i = 0; i < 3; ++i) {
        s.initial.omega_rad_s[i] =
            parse_real("initial.omega", items[items.size() == 1 ? 0 : i]);
      }
      s.initial.omega_mode = OmegaInit::kValue;
    };
    d.get_text = [](const Scenario& s) -> std::string {
      if (s.initial.omega_mode == OmegaInit::kZero) return "zero";
      if (s.initial.omega_mode == OmegaInit::kReference) return "reference";
      const auto& w = s.initial.omega_rad_s;
      return format_real(w[0]) + ", " + format_real(w[1]) + ", " + format_real(w[2]);
    };
    P.push_back(d);
  }
  {
    ParamDef d = vec3("initial", "x", '1', "1",
                      "small-plant state: integrator3 (x1, x2, x3), smc2 (x, x')",
                      [](Scenario& s) -> Eigen::Vector3d& { return s.initial.x; });
    d.pad = true;
    P.push_back(d);
  }
  // [reference]
  P.push_back(vec3("reference", "attitude_amplitude", '1', "rad",
                   "attitude plant: amplitudes a of a sin(w t) for (phi, theta, psi)",
                   [](Scenario& s) -> Eigen::Vector3d& {
                     return s.attitude_reference.amplitude_rad;
                   }));
  P.push_back(vec3("reference", "attitude_frequency", '1', "rad/s",
                   "attitude plant: frequencies w of a sin(w t) for (phi, theta, psi)",
                   [](Scenario& s) -> Eigen::Vector3d& {
                     return s.attitude_reference.frequency_rad_s;
                   }));
  P.push_back(real("reference", "climb", "m",
                   "climb height h of z_d = -h (1 - exp(-t/tau))",
                   [](Scenario& s) -> double& { return s.trajectory.climb_m; }));
  P.push_back(real("reference", "climb_tau", "s", "climb time constant tau",
                   [](Scenario& s) -> double& { return s.trajectory.climb_tau_s; }));
  P.push_back(real("reference", "ax", "m", "figure8 x amplitude / circle radius",
                   [](Scenario& s) -> double& { return s.trajectory.ax_m; }));
  P.push_back(real("reference", "ay", "m", "figure8 y amplitude",
                   [](Scenario& s) -> double& { return s.trajectory.ay_m; }));
  P.push_back(real("reference", "px", "s", "figure8 x period / circle period",
                   [](Scenario& s) -> double& { return s.trajectory.px_s; }));
  P.push_back(real("reference", "py", "s", "figure8 y period",
                   [](Scenario& s) -> double& { return s.trajectory.py_s; }));
  P.push_back(real("reference", "t0", "s",
                   "start of the horizontal motion (figure8, circle)",
                   [](Scenario& s) -> double& { return s.trajectory.t0_s; }));
  P.push_back(real("reference", "yaw", "rad", "yaw reference psi_d at t = 0",
                   [](Scenario& s) -> double& { return s.trajectory.yaw_rad; }));
  P.push_back(real("reference", "yaw_rate", "rad/s",
                   "constant yaw rate: psi_d = yaw + yaw_rate t (lee2010 helix: pi)",
                   [](Scenario& s) -> double& { return s.trajectory.yaw_rate_rad_s; }));
  // [disturbance]
  struct DistField {
    const char* name;
    const char* unit;
    Eigen::Vector3d SinusoidalDisturbance::*member;
  };
  const DistField fields[4] = {
      {"amplitude", "accel", &SinusoidalDisturbance::amplitude},
      {"frequency", "rad/s", &SinusoidalDisturbance::frequency_rad_s},
      {"phase", "rad", &SinusoidalDisturbance::phase_rad},
      {"bias", "accel", &SinusoidalDisturbance::bias}};
  static const std::string dnames[2][4] = {
      {"force.amplitude", "force.frequency", "force.phase", "force.bias"},
      {"torque.amplitude", "torque.frequency", "torque.phase", "torque.bias"}};
  for (int ch = 0; ch < 2; ++ch) {
    for (int f = 0; f < 4; ++f) {
      auto member = fields[f].member;
      P.push_back(
          vec3("disturbance", dnames[ch][f].c_str(), 'x',
               ch == 0 ? (f == 0 || f == 3 ? "m/s^2" : fields[f].unit)
                       : (f == 0 || f == 3 ? "rad/s^2" : fields[f].unit),
               ch == 0 ? "force disturbance a sin(w t + phi) + b per axis (inertial; "
                         "small plants: input channel)"
                       : "torque disturbance a sin(w t + phi) + b per body axis",
               [ch, member](Scenario& s) -> Eigen::Vector3d& {
                 return (ch == 0 ? s.disturbance.force : s.disturbance.torque).*member;
               }));
    }
  }
  // [gains.translational]
  const char* tf[3] = {"M", "L", "K"};
  const char* tdoc[3] = {"saturation levels M_i by level (all axes)",
                         "linear-region bounds L_i by level (all axes)",
                         "sliding-term magnitudes k_i by level (all axes; rteel)"};
  for (int f = 0; f < 3; ++f) {
    // Reads axis x; set_param_value() mirrors a write to every axis.
    ParamDef d = vec("gains.translational", tf[f], '1', "m/s^2", tdoc[f],
                     [f](Scenario& s, int l) { return &trans_gain(s, 0, f, l); });
    d.print_if = [f](const Scenario& s) { return axes_equal(s, f); };
    P.push_back(d);
  }
  static const std::string axkeys[3][3] = {
      {"M_x", "M_y", "M_z"}, {"L_x", "L_y", "L_z"}, {"K_x", "K_y", "K_z"}};
  for (int f = 0; f < 3; ++f) {
    for (int a = 0; a < 3; ++a) {
      ParamDef d = vec("gains.translational", axkeys[f][a].c_str(), '1', "m/s^2",
                       "per-axis override of the level gains",
                       [f, a](Scenario& s, int l) { return &trans_gain(s, a, f, l); });
      d.print_if = [f](const Scenario& s) { return !axes_equal(s, f); };
      P.push_back(d);
    }
  }
  P.push_back(choice<SaturationKind>(
      "gains.translational", "saturation", "saturation function: exp (5.8) or hard (5.7)",
      {"exp", "hard"},
      [](Scenario& s) -> SaturationKind& { return s.translational.saturation; }));
  P.push_back(choice<SwitchingKind>(
      "gains.translational", "switching", "switching function of the sliding terms",
      kSwitchingNames,
      [](Scenario& s) -> SwitchingKind& { return s.translational.switching.kind; }));
  P.push_back(
      real("gains.translational", "width", "m/s", "boundary-layer width of tanh/sat",
           [](Scenario& s) -> double& { return s.translational.switching.width; }));
  P.push_back(choice<InnerSign>(
      "gains.translational", "inner_sign",
      "sign of the inner sliding terms: theorem (correct) or as_printed (erratum 2)",
      {"theorem", "as_printed"},
      [](Scenario& s) -> InnerSign& { return s.translational.inner_sign; }));
  // [gains.attitude]
  P.push_back(vec3("gains.attitude", "lambda1", '1', "1/s",
                   "integral gains Lambda1 by channel",
                   [](Scenario& s) -> Eigen::Vector3d& { return s.attitude.lambda1; }));
  P.push_back(vec3("gains.attitude", "lambda2", '1', "1/s", "gains Lambda2 by channel",
                   [](Scenario& s) -> Eigen::Vector3d& { return s.attitude.lambda2; }));
  P.push_back(vec3("gains.attitude", "lambda3", '1', "1/s", "gains Lambda3 by body axis",
                   [](Scenario& s) -> Eigen::Vector3d& { return s.attitude.lambda3; }));
  P.push_back(vec3("gains.attitude", "K", '1', "rad/s^2",
                   "damping (abs), switching gain (sbs), initial K-hat (asbs1/2)",
                   [](Scenario& s) -> Eigen::Vector3d& { return s.attitude.K; }));
  P.push_back(real("gains.attitude", "gamma", "1", "adaptation rate",
                   [](Scenario& s) -> double& { return s.attitude.gamma; }));
  P.push_back(real("gains.attitude", "mu", "rad/s^2", "asbs2 lower bound of K-hat",
                   [](Scenario& s) -> double& { return s.attitude.mu; }));
  P.push_back(real("gains.attitude", "epsilon", "rad/s", "asbs2 boundary |z2| = epsilon",
                   [](Scenario& s) -> double& { return s.attitude.epsilon; }));
  P.push_back(choice<SwitchingKind>(
      "gains.attitude", "switching", "switching function of the sliding terms",
      kSwitchingNames,
      [](Scenario& s) -> SwitchingKind& { return s.attitude.switching.kind; }));
  P.push_back(real("gains.attitude", "width", "rad/s", "boundary-layer width of tanh/sat",
                   [](Scenario& s) -> double& { return s.attitude.switching.width; }));
  P.push_back(
      boolean("gains.attitude", "model_compensation",
              "sliding variants also subtract the nominal Coriolis term",
              [](Scenario& s) -> bool& { return s.attitude.model_compensation; }));
  P.push_back(real("gains.attitude", "filter_wn", "rad/s",
                   "command filter natural frequency",
                   [](Scenario& s) -> double& { return s.filter.wn_rad_s; }));
  P.push_back(real("gains.attitude", "filter_zeta", "1", "command filter damping ratio",
                   [](Scenario& s) -> double& { return s.filter.zeta; }));
  // [gains.smc]
  P.push_back(real("gains.smc", "lambda", "1/s", "sliding surface slope (lambda1 of sbs)",
                   [](Scenario& s) -> double& { return s.smc.lambda; }));
  P.push_back(real("gains.smc", "lambda2", "1/s", "lambda2 of sbs1",
                   [](Scenario& s) -> double& { return s.smc.lambda2; }));
  P.push_back(real("gains.smc", "K", "1",
                   "switching gain (smc, sbs), initial K-hat (asmc)",
                   [](Scenario& s) -> double& { return s.smc.K; }));
  P.push_back(real("gains.smc", "gamma", "1", "adaptation rate",
                   [](Scenario& s) -> double& { return s.smc.gamma; }));
  P.push_back(real("gains.smc", "mu", "1", "asmc2 lower bound of K-hat",
                   [](Scenario& s) -> double& { return s.smc.mu; }));
  P.push_back(real("gains.smc", "epsilon", "1", "asmc2 boundary |s| = epsilon",
                   [](Scenario& s) -> double& { return s.smc.epsilon; }));
  P.push_back(choice<SwitchingKind>(
      "gains.smc", "switching", "switching function", kSwitchingNames,
      [](Scenario& s) -> SwitchingKind& { return s.smc.switching.kind; }));
  P.push_back(real("gains.smc", "width", "1", "boundary-layer width (tanh(s/width))",
                   [](Scenario& s) -> double& { return s.smc.switching.width; }));
  // [gains.lee]
  P.push_back(real("gains.lee", "kx", "1/s^2", "position gain kx per kg of nominal mass",
                   [](Scenario& s) -> double& { return s.lee.kx_per_kg; }));
  P.push_back(real("gains.lee", "kv", "1/s", "velocity gain kv per kg of nominal mass",
                   [](Scenario& s) -> double& { return s.lee.kv_per_kg; }));
  P.push_back(real("gains.lee", "kR", "N m", "attitude gain kR (preset-scaled default)",
                   [](Scenario& s) -> double& { return s.lee.kR; }));
  P.push_back(real("gains.lee", "kW", "N m s",
                   "angular-rate gain k_Omega (preset-scaled default)",
                   [](Scenario& s) -> double& { return s.lee.kW; }));
  // [gains.pid] (PX4 parameter names in control/px4/pid_gains.hpp and the README)
  struct PidVec {
    const char* name;
    const char* unit;
    const char* doc;
    Eigen::Vector3d PidGains::*member;
  };
  const PidVec pid_vecs[] = {
      {"pos_p", "1/s", "position P gains (MPC_XY_P, MPC_Z_P)", &PidGains::pos_p},
      {"vel_p", "1/s", "velocity P gains (MPC_*_VEL_P_ACC)", &PidGains::vel_p},
      {"vel_i", "1/s^2", "velocity I gains (MPC_*_VEL_I_ACC)", &PidGains::vel_i},
      {"vel_d", "1", "velocity D gains (MPC_*_VEL_D_ACC)", &PidGains::vel_d},
      {"att_p", "1/s", "attitude P gains (MC_ROLL_P, MC_PITCH_P, MC_YAW_P)",
       &PidGains::att_p},
      {"rate_max", "rad/s", "body-rate setpoint limits (MC_*RATE_MAX)",
       &PidGains::rate_max},
      {"rate_p", "1/(rad/s)", "rate P gains on normalised torque (MC_*RATE_P)",
       &PidGains::rate_p},
      {"rate_i", "1/rad", "rate I gains (MC_*RATE_I)", &PidGains::rate_i},
      {"rate_d", "s/rad", "rate D gains (MC_*RATE_D)", &PidGains::rate_d},
      {"rate_int_lim", "1", "rate integrator limits (MC_*R_INT_LIM)",
       &PidGains::rate_int_lim}};
  for (const PidVec& f : pid_vecs) {
    auto member = f.member;
    P.push_back(
        vec3("gains.pid", f.name, 'x', f.unit, f.doc,
             [member](Scenario& s) -> Eigen::Vector3d& { return s.pid.*member; }));
  }
  struct PidReal {
    const char* name;
    const char* unit;
    const char* doc;
    double PidGains::*member;
  };
  const PidReal pid_reals[] = {
      {"vel_max_xy", "m/s", "horizontal velocity limit (MPC_XY_VEL_MAX)",
       &PidGains::vel_max_xy},
      {"vel_max_up", "m/s", "climb rate limit (MPC_Z_VEL_MAX_UP)", &PidGains::vel_max_up},
      {"vel_max_down", "m/s", "descent rate limit (MPC_Z_VEL_MAX_DN)",
       &PidGains::vel_max_down},
      {"tilt_max", "rad", "tilt limit (MPC_TILTMAX_AIR)", &PidGains::tilt_max_rad},
      {"thrust_min", "1", "minimum thrust, fraction of full (MPC_THR_MIN)",
       &PidGains::thrust_min},
      {"thrust_max", "1", "maximum thrust, fraction of full (MPC_THR_MAX)",
       &PidGains::thrust_max},
      {"thrust_xy_margin", "1", "horizontal thrust margin (MPC_THR_XY_MARG)",
       &PidGains::thrust_xy_margin},
      {"yaw_weight", "1", "yaw weight of the attitude error (MC_YAW_WEIGHT)",
       &PidGains::yaw_weight},
      {"dterm_cutoff_hz", "Hz", "low-pass of the rate D term (IMU_DGYRO_CUTOFF)",
       &PidGains::dterm_cutoff_hz},
      {"veld_lp_hz", "Hz", "low-pass of the velocity derivative (MPC_VELD_LP)",
       &PidGains::veld_lp_hz}};
  for (const PidReal& f : pid_reals) {
    auto member = f.member;
    P.push_back(real("gains.pid", f.name, f.unit, f.doc,
                     [member](Scenario& s) -> double& { return s.pid.*member; }));
  }
  // [actuator] (docs/design.md, "Actuators")
  P.push_back(real("actuator", "motor_tau_s", "s",
                   "motor time constant of each rotor thrust (without the mixer: of "
                   "thrust and torques); 0: no lag",
                   [](Scenario& s) -> double& { return s.actuator.motor_tau_s; }));
  P.push_back(real("actuator", "delay_s", "s",
                   "transport delay of the commands, exact for any value; 0: none",
                   [](Scenario& s) -> double& { return s.actuator.delay_s; }));
  // [wind] (docs/design.md, "Wind and drag")
  P.push_back(vec3("wind", "mean_m_s", 'x', "m/s", "mean wind velocity (NED)",
                   [](Scenario& s) -> Eigen::Vector3d& { return s.wind.mean_m_s; }));
  P.push_back(
      real("wind", "w20_m_s", "m/s",
           "wind speed at 20 ft of the Dryden low-altitude model; 0: no turbulence",
           [](Scenario& s) -> double& { return s.wind.w20_m_s; }));
  P.push_back(real("wind", "altitude_m", "m", "altitude of the Dryden scales (3 ... 300)",
                   [](Scenario& s) -> double& { return s.wind.altitude_m; }));
  P.push_back(vec3("wind", "sigma_m_s", 'x', "m/s",
                   "Dryden sigma (u, v, w) given directly (overrides w20_m_s)",
                   [](Scenario& s) -> Eigen::Vector3d& { return s.wind.sigma_m_s; }));
  P.push_back(vec3("wind", "length_m", 'x', "m",
                   "Dryden length scales (u, v, w) with wind.sigma_m_s",
                   [](Scenario& s) -> Eigen::Vector3d& { return s.wind.length_m; }));
  P.push_back(vec3("wind", "drag_kg_s", 'x', "kg/s",
                   "rotor-drag coefficients D (body): F = -R D R^T (v - w); 0: none",
                   [](Scenario& s) -> Eigen::Vector3d& { return s.wind.drag_kg_s; }));
  // [sensor] (docs/design.md, "Sensors")
  P.push_back(
      vec3("sensor", "position_std_m", 'x', "m",
           "std of the white noise on the measured position (NED)",
           [](Scenario& s) -> Eigen::Vector3d& { return s.sensor.position_std_m; }));
  P.push_back(
      vec3("sensor", "velocity_std_m_s", 'x', "m/s",
           "std of the white noise on the measured velocity (NED)",
           [](Scenario& s) -> Eigen::Vector3d& { return s.sensor.velocity_std_m_s; }));
  P.push_back(
      vec3("sensor", "attitude_std_rad", 'x', "rad",
           "std of the measured attitude's small rotation about the body axes",
           [](Scenario& s) -> Eigen::Vector3d& { return s.sensor.attitude_std_rad; }));
  P.push_back(
      vec3("sensor", "rate_std_rad_s", 'x', "rad/s",
           "std of the white noise on the measured body rate",
           [](Scenario& s) -> Eigen::Vector3d& { return s.sensor.rate_std_rad_s; }));
  P.push_back(
      vec3("sensor", "gyro_bias_rad_s", 'x', "rad/s",
           "constant bias of the measured body rate",
           [](Scenario& s) -> Eigen::Vector3d& { return s.sensor.gyro_bias_rad_s; }));
  // [fail], [metrics]
  P.push_back(real("fail", "position_m", "m",
                   "diverged when the tracking error exceeds this",
                   [](Scenario& s) -> double& { return s.fail.position_m; }));
  P.push_back(real("fail", "rate_rad_s", "rad/s", "diverged when |w|_inf exceeds this",
                   [](Scenario& s) -> double& { return s.fail.rate_rad_s; }));
  P.push_back(boolean("fail", "overturn",
                      "R33 <= 0 is a failure (false: e.g. a recovery from inverted)",
                      [](Scenario& s) -> bool& { return s.fail.overturn; }));
  P.push_back(boolean("fail", "oscillation",
                      "sustained-oscillation check (quadrotor): RMS |w| over the last "
                      "oscillation_window_s above oscillation_rate_rad_s ends the run "
                      "oscillating (default false; quadmc margin: true unless set)",
                      [](Scenario& s) -> bool& { return s.fail.oscillation; }));
  P.push_back(real("fail", "oscillation_window_s", "s",
                   "tail window of the oscillation check (<= scenario.duration_s)",
                   [](Scenario& s) -> double& { return s.fail.oscillation_window_s; }));
  P.push_back(real("fail", "oscillation_rate_rad_s", "rad/s",
                   "oscillating when RMS |w| over the window exceeds this",
                   [](Scenario& s) -> double& { return s.fail.oscillation_rate_rad_s; }));
  P.push_back(real("metrics", "tail_fraction", "1", "tail window of pos_tail_max",
                   [](Scenario& s) -> double& { return s.metrics.tail_fraction; }));
  P.push_back(real("metrics", "settle_tol_m", "m", "tolerance of settle_time_s",
                   [](Scenario& s) -> double& { return s.metrics.settle_tol_m; }));
  return P;
}

}  // namespace

namespace {

/// Room for plug-in keys: ParamRefs point into the table, which must never reallocate.
constexpr std::size_t kPluginKeyCapacity = 1024;

std::vector<ParamDef>& mutable_params() {
  static std::vector<ParamDef> p = [] {
    std::vector<ParamDef> v = build();
    v.reserve(v.size() + kPluginKeyCapacity);
    return v;
  }();
  return p;
}

}  // namespace

const std::vector<ParamDef>& scenario_params() { return mutable_params(); }

void add_plugin_params(const PluginInfo& plugin) {
  std::vector<ParamDef>& P = mutable_params();
  if (P.size() + plugin.params.size() > P.capacity())
    throw ConfigError("plug-in " + plugin.path + ": too many plug-in parameters (at most " +
                      std::to_string(kPluginKeyCapacity) + " in all)");
  for (std::size_t i = 0; i < plugin.params.size(); ++i) {
    const PluginParam& q = plugin.params[i];
    const std::size_t at = plugin.param_offset + i;
    ParamDef d;
    d.section = "gains." + plugin.name;
    d.name = q.name;
    d.kind = ParamKind::kReal;
    d.unit = q.unit;
    d.doc = q.doc + " (plug-in " + plugin.name + ", range [" + format_real(q.min_value) +
            ", " + format_real(q.max_value) + "])";
    d.element = [at](Scenario& s, int) {
      if (s.plugin_params.size() <= at) {
        const std::vector<double> def = plugin_param_defaults();
        for (std::size_t j = s.plugin_params.size(); j < def.size(); ++j)
          s.plugin_params.push_back(def[j]);
      }
      return &s.plugin_params.at(at);
    };
    P.push_back(std::move(d));
  }
}

std::string ParamRef::name() const {
  if (element < 0) return def->key();
  return def->key() + "_" + suffix_of(def->suffix, element);
}

std::optional<ParamRef> find_param(const std::string& key) {
  const auto& P = scenario_params();
  for (const auto& d : P) {
    if (d.key() == key) return ParamRef{&d, -1};
  }
  const auto us = key.rfind('_');
  if (us == std::string::npos || us + 2 != key.size()) return std::nullopt;
  const std::string base = key.substr(0, us);
  const char sfx = key.back();
  for (const auto& d : P) {
    if (d.key() != base || !(d.kind == ParamKind::kVector || d.kind == ParamKind::kOmega))
      continue;
    for (int i = 0; i < 3; ++i) {
      if (suffix_of(d.suffix, i)[0] == sfx) return ParamRef{&d, i};
    }
  }
  return std::nullopt;
}

bool params_overlap(const ParamDef& a, int ea, const ParamDef& b, int eb) {
  const bool elements = ea < 0 || eb < 0 || ea == eb;
  if (&a == &b) return elements;
  // gains.translational: "K" (all axes) and "K_x" (axis x) share their level elements.
  if (a.section == "gains.translational" && b.section == "gains.translational" &&
      !a.name.empty() && a.name[0] == b.name[0] &&
      (a.name.size() == 1 || b.name.size() == 1) &&
      (a.name[0] == 'M' || a.name[0] == 'L' || a.name[0] == 'K')) {
    return elements;
  }
  return false;
}

std::vector<std::string> all_param_spellings() {
  std::vector<std::string> out;
  for (const auto& d : scenario_params()) {
    out.push_back(d.key());
    if (d.kind == ParamKind::kVector || d.kind == ParamKind::kOmega) {
      for (int i = 0; i < 3; ++i) out.push_back(d.key() + "_" + suffix_of(d.suffix, i));
    }
  }
  return out;
}

void set_param(Scenario& sc, const ParamRef& ref, const std::string& value) {
  const ParamDef& d = *ref.def;
  if (!d.numeric() && !(d.kind == ParamKind::kOmega && ref.element >= 0)) {
    d.set_text(sc, value);
    return;
  }
  const std::string key = ref.name();
  const auto items = split_list(value);
  if (ref.element >= 0 || d.kind == ParamKind::kReal) {
    if (items.size() != 1) {
      throw ConfigError("config key '" + key + "': '" + trim(value) +
                        "' must be a single number");
    }
    set_param_value(sc, ref, std::max(ref.element, 0), parse_real(key, items[0]));
    return;
  }
  const bool ok = items.size() == 1 || items.size() == 3 || (d.pad && items.size() == 2);
  if (!ok) {
    throw ConfigError("config key '" + key + "': '" + trim(value) + "' has " +
                      std::to_string(items.size()) +
                      " values; expected 1 (fills every entry) or 3");
  }
  for (int i = 0; i < 3; ++i) {
    double v = 0.0;
    if (items.size() == 1) {
      v = parse_real(key, items[0]);
    } else if (i < static_cast<int>(items.size())) {
      v = parse_real(key, items[static_cast<std::size_t>(i)]);
    }
    set_param_value(sc, ref, i, v);
  }
}

double get_param(const Scenario& sc, const ParamRef& ref, int element) {
  return *ref.def->element(const_cast<Scenario&>(sc), element);
}

void set_param_value(Scenario& sc, const ParamRef& ref, int element, double v) {
  const ParamDef& d = *ref.def;
  *d.element(sc, element) = v;
  if (d.section == "gains.translational" &&
      (d.name == "M" || d.name == "L" || d.name == "K")) {
    const int f = d.name == "M" ? 0 : (d.name == "L" ? 1 : 2);
    for (int a = 1; a < 3; ++a) trans_gain(sc, a, f, element) = v;
  }
  if (d.kind == ParamKind::kOmega) sc.initial.omega_mode = OmegaInit::kValue;
}

std::string scenario_to_ini(const Scenario& sc) {
  std::ostringstream os;
  std::string section;
  for (const auto& d : scenario_params()) {
    if (d.print_if && !d.print_if(sc)) continue;
    if (d.section != section) {
      section = d.section;
      os << (os.tellp() > 0 ? "\n" : "") << "[" << section << "]\n";
    }
    os << d.name << " = ";
    if (d.kind == ParamKind::kReal) {
      os << format_real(*d.element(const_cast<Scenario&>(sc), 0));
    } else if (d.kind == ParamKind::kVector) {
      for (int i = 0; i < 3; ++i) {
        os << (i ? ", " : "") << format_real(*d.element(const_cast<Scenario&>(sc), i));
      }
    } else {
      os << d.get_text(sc);
    }
    os << "\n";
  }
  return os.str();
}

std::string default_text(const ParamDef& d) {
  Scenario def;
  if (d.kind == ParamKind::kReal) return format_real(*d.element(def, 0));
  if (d.kind != ParamKind::kVector) return d.get_text(def);
  std::string val;
  for (int i = 0; i < 3; ++i) val += (i ? ", " : "") + format_real(*d.element(def, i));
  return val;
}

}  // namespace quadmc
