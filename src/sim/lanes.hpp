#pragma once
// The lanes of one closed-loop run (docs/design.md, "Closed loop"): the scenarios, traces
// and results of the samples that advance together, one per lane of scalar type S (one
// for double, W for a batch type), and the gathering of their per-sample constants into
// values of type S: lane i of a gathered value is sample i's. What selects code (an enum,
// a flag, the time grid, a delay) cannot differ between lanes: `uniform` (and `gather` of
// such a type) throws NotUniform when lanes differ, and simulate_batch then runs the
// lanes one by one, so a batch is never run with another lane's setting.

#include <Eigen/Core>
#include <array>
#include <bit>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "quadmc/control/attitude_gains.hpp"
#include "quadmc/control/command_filter.hpp"
#include "quadmc/control/geometric/lee_gains.hpp"
#include "quadmc/control/nested_saturation_params.hpp"
#include "quadmc/control/px4/pid_gains.hpp"
#include "quadmc/math/scalar.hpp"
#include "quadmc/model/disturbance.hpp"
#include "quadmc/model/quadrotor_dynamics.hpp"
#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/sim/trace.hpp"

namespace quadmc {

/// Samples of one run, one per lane of S. Lanes [n, W) are padding: they repeat lane 0's
/// scenario, have no trace and no result, and never count.
template <class S>
struct Lanes {
  static constexpr int kWidth = qm::width<S>;
  std::array<const Scenario*, kWidth> sc{};
  std::array<Trace*, kWidth> trace{};            ///< nullptr: not traced
  std::array<SimulationResult*, kWidth> out{};  ///< where lane i's result goes
  int n{1};                                      ///< live lanes
  /// What the variant's entry passes its controller (a plug-in's PluginInfo); null for
  /// the compiled-in variants.
  const void* context{nullptr};
  const Scenario& operator[](int i) const { return *sc[static_cast<std::size_t>(i)]; }

  /// One sample (width 1: the scalar engine).
  Lanes(const Scenario& one, Trace* t, SimulationResult& res) requires(kWidth == 1)
      : sc{&one}, trace{t}, out{&res}, n(1) {}
  /// n <= W samples (scs[i], traces[i] (may be null), out[i]); the rest padding.
  Lanes(const Scenario* const* scs, Trace* const* traces, SimulationResult* res, int count)
      : n(count) {
    for (int i = 0; i < kWidth; ++i) {
      const bool live = i < count;
      sc[static_cast<std::size_t>(i)] = scs[live ? i : 0];
      trace[static_cast<std::size_t>(i)] = live && traces ? traces[i] : nullptr;
      out[static_cast<std::size_t>(i)] = live ? &res[i] : nullptr;
    }
  }
};

/// Lanes differ in a setting they must share (its message names it).
struct NotUniform : std::logic_error {
  using std::logic_error::logic_error;
};

namespace lanes {

template <class T>
struct IsEigenDouble : std::false_type {};
template <int R, int C, int O, int MR, int MC>
struct IsEigenDouble<Eigen::Matrix<double, R, C, O, MR, MC>> : std::true_type {};

/// Gathers a struct T field by field (specialised below for the parameter structs the
/// kernels read in scalar type S): `to<S>(g)` with g(proj) the gathered proj(lane's T).
template <class T>
struct Gather;

/// True when a and b have the same bits (doubles: -0 and +0 differ) or compare equal.
template <class T>
bool same(const T& a, const T& b) {
  if constexpr (std::is_same_v<T, double>)
    return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
  else
    return a == b;
}

/// The same bits in every coefficient.
template <class D>
bool same(const Eigen::MatrixBase<D>& a, const Eigen::MatrixBase<D>& b) {
  for (Eigen::Index k = 0; k < a.size(); ++k)
    if (!same(a.coeff(k), b.coeff(k))) return false;
  return true;
}
/// The reference trajectories are the same, bit for bit (lane 0's serves every lane).
inline bool same(const TrajectoryParams& a, const TrajectoryParams& b) {
  return a.kind == b.kind && same(a.climb_m, b.climb_m) &&
         same(a.climb_tau_s, b.climb_tau_s) && same(a.ax_m, b.ax_m) &&
         same(a.ay_m, b.ay_m) && same(a.px_s, b.px_s) && same(a.py_s, b.py_s) &&
         same(a.t0_s, b.t0_s) && same(a.yaw_rad, b.yaw_rad) &&
         same(a.yaw_rate_rad_s, b.yaw_rate_rad_s);
}
/// The same time grid: duration, control rate, substeps and so the step count.
inline bool same_grid(const Scenario& a, const Scenario& b) {
  return same(a.sim.duration_s, b.sim.duration_s) &&
         same(a.sim.controller_rate_hz, b.sim.controller_rate_hz) &&
         a.sim.substeps == b.sim.substeps && a.steps() == b.steps();
}

template <class S, class T, class Ref>
auto convert(const Ref& ref);

/// The value of scalar type S whose lane i is get(i) (get returns a T or a const T&):
/// double -> S; a fixed-size Eigen matrix of double -> the same matrix of S; a struct
/// with a Gather specialisation -> its form in S; std::array elementwise; anything else
/// (enums, flags, counts) must be the same in every lane (NotUniform otherwise) and is
/// returned as is. For double (one lane): get(0) itself.
template <class S, class Get>
auto gather_by(const Get& get) {
  using R = decltype(get(0));
  using T = std::remove_cvref_t<R>;
  constexpr int W = qm::width<S>;
  if constexpr (W == 1) {
    return T(get(0));
  } else if constexpr (std::is_reference_v<R>) {
    return convert<S, T>([&](int i) -> const T& { return get(i); });
  } else {  // values: made once per lane
    const auto vals = [&]<std::size_t... I>(std::index_sequence<I...>) {
      return std::array<T, W>{get(static_cast<int>(I))...};
    }(std::make_index_sequence<W>{});
    return convert<S, T>(
        [&](int i) -> const T& { return vals[static_cast<std::size_t>(i)]; });
  }
}

/// Field access for Gather<T>::to: fields(proj) is gather_by of proj on each lane's T.
template <class S, class Ref>
struct Fields {
  const Ref& ref;
  template <class Proj>
  auto operator()(const Proj& proj) const {
    return gather_by<S>([&](int i) -> decltype(auto) { return proj(ref(i)); });
  }
};

template <class S, class T, class Ref>
auto convert(const Ref& ref) {
  constexpr int W = qm::width<S>;
  if constexpr (std::is_same_v<T, double>) {
    S r;
    for (int i = 0; i < W; ++i) qm::set_lane(r, i, ref(i));
    return r;
  } else if constexpr (IsEigenDouble<T>::value) {
    Eigen::Matrix<S, T::RowsAtCompileTime, T::ColsAtCompileTime> r;
    for (Eigen::Index k = 0; k < r.size(); ++k)
      for (int i = 0; i < W; ++i) qm::set_lane(r.coeffRef(k), i, ref(i).coeff(k));
    return r;
  } else if constexpr (requires { Gather<T>{}; }) {
    return Gather<T>::template to<S>(Fields<S, Ref>{ref});
  } else if constexpr (requires { std::tuple_size<T>::value; typename T::value_type; }) {
    using E = typename T::value_type;
    constexpr std::size_t N = std::tuple_size<T>::value;
    using G = decltype(gather_by<S>([&](int i) -> const E& { return ref(i)[0]; }));
    std::array<G, N> r;
    for (std::size_t k = 0; k < N; ++k)
      r[k] = gather_by<S>([&](int i) -> const E& { return ref(i)[k]; });
    return r;
  } else {
    static_assert(std::is_enum_v<T> || std::is_integral_v<T>,
                  "lanes::gather: a struct needs a Gather specialisation");
    for (int i = 1; i < W; ++i)
      if (!same(ref(i), ref(0)))
        throw NotUniform("lanes of one batch differ in a setting they must share");
    return T(ref(0));
  }
}

/// gather_by over the scenarios: lane i of the result is f(scenario of lane i).
template <class S, class F>
auto gather(const Lanes<S>& in, const F& f) {
  return gather_by<S>([&](int i) -> decltype(auto) { return f(in[i]); });
}

/// f(scenario) of every lane, which must be the same (bits for doubles); throws
/// NotUniform naming `what` otherwise. For settings that select code or the time grid.
template <class S, class F>
auto uniform(const Lanes<S>& in, const F& f, const char* what) {
  const auto v0 = f(in[0]);
  if constexpr (Lanes<S>::kWidth > 1) {
    for (int i = 1; i < Lanes<S>::kWidth; ++i)
      if (!same(f(in[i]), v0))
        throw NotUniform(std::string("lanes of one batch differ in ") + what);
  } else {
    (void)what;
  }
  return v0;
}

// ---- the parameter structs the kernels read in S --------------------------------------

template <>
struct Gather<SaturationLevel> {
  template <class S, class G>
  static SaturationLevelT<S> to(const G& g) {
    SaturationLevelT<S> l;
    l.L = g([](const SaturationLevel& x) { return x.L; });
    l.M = g([](const SaturationLevel& x) { return x.M; });
    return l;
  }
};
template <>
struct Gather<Switching> {
  template <class S, class G>
  static SwitchingT<S> to(const G& g) {
    SwitchingT<S> s;
    s.kind = g([](const Switching& x) { return x.kind; });
    s.width = g([](const Switching& x) { return x.width; });
    return s;
  }
};
template <>
struct Gather<NestedSaturationAxis> {
  template <class S, class G>
  static NestedSaturationAxisT<S> to(const G& g) {
    NestedSaturationAxisT<S> a;
    a.level = g([](const NestedSaturationAxis& x) -> const auto& { return x.level; });
    a.k = g([](const NestedSaturationAxis& x) -> const auto& { return x.k; });
    return a;
  }
};
template <>
struct Gather<NestedSaturationParams> {
  template <class S, class G>
  static NestedSaturationParamsT<S> to(const G& g) {
    using P = NestedSaturationParams;
    NestedSaturationParamsT<S> p;
    p.axis = g([](const P& x) -> const auto& { return x.axis; });
    p.saturation = g([](const P& x) { return x.saturation; });
    p.switching = g([](const P& x) -> const auto& { return x.switching; });
    p.inner_sign = g([](const P& x) { return x.inner_sign; });
    return p;
  }
};
template <>
struct Gather<AttitudeGains> {
  template <class S, class G>
  static AttitudeGainsT<S> to(const G& g) {
    using A = AttitudeGains;
    AttitudeGainsT<S> a;
    a.lambda1 = g([](const A& x) -> const auto& { return x.lambda1; });
    a.lambda2 = g([](const A& x) -> const auto& { return x.lambda2; });
    a.lambda3 = g([](const A& x) -> const auto& { return x.lambda3; });
    a.K = g([](const A& x) -> const auto& { return x.K; });
    a.gamma = g([](const A& x) { return x.gamma; });
    a.mu = g([](const A& x) { return x.mu; });
    a.epsilon = g([](const A& x) { return x.epsilon; });
    a.switching = g([](const A& x) -> const auto& { return x.switching; });
    a.model_compensation = g([](const A& x) { return x.model_compensation; });
    return a;
  }
};
template <>
struct Gather<CommandFilter> {
  template <class S, class G>
  static CommandFilterT<S> to(const G& g) {
    using F = CommandFilter;
    return CommandFilterT<S>(g([](const F& f) { return f.wn2(); }),
                             g([](const F& f) { return f.two_zeta_wn(); }),
                             g([](const F& f) -> const auto& { return f.phi(); }),
                             g([](const F& f) -> const auto& { return f.gamma(); }));
  }
};
template <>
struct Gather<QuadrotorModel> {
  template <class S, class G>
  static QuadrotorModelT<S> to(const G& g) {
    using M = QuadrotorModel;
    QuadrotorModelT<S> m;
    m.mass_kg = g([](const M& x) { return x.mass_kg; });
    m.J = g([](const M& x) -> const auto& { return x.J; });
    m.J_inv = g([](const M& x) -> const auto& { return x.J_inv; });
    return m;
  }
};
template <>
struct Gather<DisturbanceStepper> {
  template <class S, class G>
  static DisturbanceStepperT<S> to(const G& g) {
    using D = DisturbanceStepper;
    DisturbanceStepperT<S> d;
    d.amplitude = g([](const D& x) -> const auto& { return x.amplitude; });
    d.frequency_rad_s = g([](const D& x) -> const auto& { return x.frequency_rad_s; });
    d.phase_rad = g([](const D& x) -> const auto& { return x.phase_rad; });
    d.bias = g([](const D& x) -> const auto& { return x.bias; });
    d.ch = g([](const D& x) -> const auto& { return x.ch; });
    d.sh = g([](const D& x) -> const auto& { return x.sh; });
    d.cf = g([](const D& x) -> const auto& { return x.cf; });
    d.sf = g([](const D& x) -> const auto& { return x.sf; });
    return d;
  }
};
template <>
struct Gather<LeeGains> {
  template <class S, class G>
  static LeeGainsT<S> to(const G& g) {
    LeeGainsT<S> l;
    l.kx_per_kg = g([](const LeeGains& x) { return x.kx_per_kg; });
    l.kv_per_kg = g([](const LeeGains& x) { return x.kv_per_kg; });
    l.kR = g([](const LeeGains& x) { return x.kR; });
    l.kW = g([](const LeeGains& x) { return x.kW; });
    return l;
  }
};
template <>
struct Gather<PidGains> {
  template <class S, class G>
  static PidGainsT<S> to(const G& g) {
    PidGainsT<S> p;
    p.template for_each_projection<double>(
        [&](auto& field, const auto& proj) { field = g(proj); });
    return p;
  }
};

}  // namespace lanes
}  // namespace quadmc
