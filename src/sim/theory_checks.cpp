#include "quadmc/sim/theory_checks.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "quadmc/sim/trajectory.hpp"

namespace quadmc {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Axis label of a condition: "all axes" when the three axes have identical gains.
std::vector<std::pair<int, std::string>> axes_to_check(const Scenario& sc, int n_axes) {
  const auto& ax = sc.translational.axis;
  bool same = n_axes == 3;
  for (int a = 1; a < n_axes && same; ++a) {
    for (int i = 0; i < 3; ++i) {
      same = same && ax[a].level[i].M == ax[0].level[i].M &&
             ax[a].level[i].L == ax[0].level[i].L && ax[a].k[i] == ax[0].k[i] &&
             sc.disturbance.force.bound()[a] == sc.disturbance.force.bound()[0];
    }
  }
  if (n_axes == 1) return {{0, "input channel"}};
  if (same) return {{0, "all axes"}};
  return {{0, "axis x"}, {1, "axis y"}, {2, "axis z"}};
}

void add(std::vector<TheoryCheck>& out, const std::string& group, bool ok,
         const std::string& text, const std::string& where) {
  out.push_back({group, ok, text + " (" + where + ")"});
}

}  // namespace

void translational_theory_checks(const Scenario& sc, int n_axes,
                                 std::vector<TheoryCheck>& out) {
  const bool hard = sc.translational.saturation == SaturationKind::kHard;
  for (const auto& [a, where] : axes_to_check(sc, n_axes)) {
    const NestedSaturationAxis& g = sc.translational.axis[a];
    auto L = [&](int i) { return hard ? g.level[i].M : g.level[i].L; };
    auto M = [&](int i) { return g.level[i].M; };
    const double D = sc.disturbance.force.bound()[a];
    if (!hard) {
      for (int i = 0; i < 3; ++i) {
        const bool ok = L(i) < M(i);
        add(out, "teel", ok,
            "L_" + std::to_string(i + 1) + " < M_" + std::to_string(i + 1) +
                (ok ? " holds: " : " fails: ") + num(L(i)) + (ok ? " < " : " >= ") +
                num(M(i)),
            where);
      }
    }
    for (int i = 0; i < 2; ++i) {
      const bool ok = M(i) < L(i + 1) / 2.0;
      add(out, "teel", ok,
          "M_" + std::to_string(i + 1) + " < L_" + std::to_string(i + 2) + "/2" +
              (ok ? " holds: " : " fails: ") + num(M(i)) + (ok ? " < " : " >= ") +
              num(L(i + 1) / 2.0),
          where);
    }
    const double k1 = g.k[0], k2 = g.k[1], k3 = g.k[2];
    // D bounds the [disturbance] force only. Rotor drag in the wind, F = -R D R^T (v - w),
    // has no a-priori bound (v is the closed loop's, the Dryden gusts are Gaussian): say
    // so rather than print D = 0 for a turbulence study.
    std::string dtext = " (disturbance bound D = " + num(D);
    if (sc.wind.drag()) {
      dtext += " from [disturbance] only; not covered: the rotor drag in the wind";
      if (sc.wind.turbulence())
        dtext += " (Dryden turbulence, unbounded Gaussian gusts)";
      else if (sc.wind.mean_m_s.norm() > 0.0)
        dtext += " (mean wind " + num(sc.wind.mean_m_s.norm()) + " m/s)";
      dtext += ", a force with no a-priori bound";
    }
    dtext += ")";
    {
      const bool ok = k3 > D;
      add(out, "robust", ok,
          std::string("k3 > D ") + (ok ? "holds: " : "fails: ") + num(k3) +
              (ok ? " > " : " <= ") + num(D) + dtext,
          where);
    }
    {
      const bool ok = k2 > k3 + D;
      add(out, "robust", ok,
          std::string("k2 > k3 + D ") + (ok ? "holds: " : "fails: ") + num(k2) +
              (ok ? " > " : " <= ") + num(k3 + D) + dtext,
          where);
    }
    {
      const bool ok = k1 > k2 + k3 + D;
      add(out, "robust", ok,
          std::string("k1 > k2 + k3 + D ") + (ok ? "holds: " : "fails: ") + num(k1) +
              (ok ? " > " : " <= ") + num(k2 + k3 + D) + dtext,
          where);
    }
    for (int i = 0; i < 2; ++i) {
      const double lhs = 2.0 * g.k[i] + M(i), rhs = L(i + 1) / 2.0;
      const bool ok = lhs < rhs;
      add(out, "robust", ok,
          "2 k_" + std::to_string(i + 1) + " + M_" + std::to_string(i + 1) + " < L_" +
              std::to_string(i + 2) + "/2" + (ok ? " holds: " : " fails: ") + num(lhs) +
              (ok ? " < " : " >= ") + num(rhs),
          where);
    }
  }
  if (sc.translational.inner_sign == InnerSign::kAsPrinted) {
    out.push_back(
        {"robust", false,
         "inner_sign = as_printed: the sign printed in (5.20)/(5.24) contradicts the "
         "theorem (K_{n-j} < 0); expect worse disturbance rejection than Teel's law"});
  }
}

void overturn_theory_check(const Scenario& sc, std::vector<TheoryCheck>& out) {
  const double M3 = sc.translational.axis[2].level[2].M,
               k3 = sc.translational.axis[2].k[2];
  const double margin = kGravity - M3 - k3;
  const double amax = max_vertical_acceleration(sc.trajectory, sc.sim.duration_s);
  const bool ok = margin > amax;
  std::ostringstream os;
  os << "no-overturn proposition g - M3z - k3z > max p_dz'' "
     << (ok ? "holds: " : "fails: ") << num(kGravity) << " - " << num(M3) << " - "
     << num(k3) << " = " << num(margin) << (ok ? " > " : " <= ") << num(amax)
     << " m/s^2 (max over the " << trajectory_name(sc.trajectory.kind)
     << " reference, 0.." << num(sc.sim.duration_s) << " s)"
     << (ok ? ": b3d_z > 0, the commanded attitude cannot overturn the vehicle"
            : ": the commanded thrust direction may overturn the vehicle");
  out.push_back({"overturn", ok, os.str()});
}

void translational_discrete_check(const Scenario& sc, int n_axes,
                                  std::vector<TheoryCheck>& out) {
  if (sc.translational.switching.kind == SwitchingKind::kSign) return;
  // Discrete loop gain of the outer sliding term k3 sgn(y3) on e_v' = nu: with
  // tanh/sat of width w its slope is k3/w, so one period changes y3 by ~k3 dt/w times
  // itself; beyond 1 the loop alternates sign every sample (Nyquist-rate chattering).
  double k3 = 0.0;
  for (int a = 0; a < n_axes; ++a) k3 = std::max(k3, sc.translational.axis[a].k[2]);
  const double r = k3 * sc.dt() / sc.translational.switching.width;
  const bool ok = r < 1.0;
  std::ostringstream os;
  os << "robust translational law: k3 dt / width = " << num(k3) << " * " << num(sc.dt())
     << " / " << num(sc.translational.switching.width) << " = " << num(r)
     << (ok ? " < 1" : " >= 1")
     << (ok ? ""
            : ": the sliding term chatters at the controller's Nyquist rate (raise "
              "scenario.controller_rate_hz or gains.translational.width)");
  out.push_back({"discrete", ok, os.str()});
}

void attitude_discrete_check(const Scenario& sc, std::vector<TheoryCheck>& out) {
  const double dt = sc.dt();
  const AttitudeGains& g = sc.attitude;
  if (g.switching.kind != SwitchingKind::kSign) {
    const double kmax = g.K.maxCoeff();
    const double r = kmax * dt / g.switching.width;
    const bool ok = r < 0.5;
    std::ostringstream os;
    os << "sliding attitude laws: K dt / width = " << num(kmax) << " * " << num(dt)
       << " / " << num(g.switching.width) << " = " << num(r)
       << (ok ? " < 0.5" : " >= 0.5")
       << (ok ? ""
              : ": the discrete loop gain is high, expect chattering or divergence "
                "(raise scenario.controller_rate_hz or gains.attitude.width)")
       << " (K-hat of asbs1/asbs2 can grow above K)";
    out.push_back({"discrete", ok, os.str()});
  }
}

void smc2_discrete_check(const Scenario& sc, std::vector<TheoryCheck>& out) {
  const SmcGains& g = sc.smc;
  if (g.switching.kind == SwitchingKind::kSign) return;
  // s = x' + lambda x and s' = ... - K sgn(s): with sgn = tanh(s/w) (or sat) the slope
  // is K/w, so one controller period maps s to (1 - K dt/w) s. Beyond 1 the sign of s
  // alternates every sample (the chattering a boundary layer is meant to remove).
  const double r = g.K * sc.dt() / g.switching.width;
  const bool ok = r < 1.0;
  std::ostringstream os;
  os << "smc2 sliding laws: K dt / width = " << num(g.K) << " * " << num(sc.dt()) << " / "
     << num(g.switching.width) << " = " << num(r) << (ok ? " < 1" : " >= 1")
     << (ok ? ""
            : ": the switching term chatters at the controller's Nyquist rate (raise "
              "scenario.controller_rate_hz or gains.smc.width)")
     << " (K-hat of asmc1/asmc2 can grow above K)";
  out.push_back({"discrete", ok, os.str()});
}

}  // namespace quadmc
