#pragma once
// Gathering W per-sample (double) parameter structs into one struct of batches, lane i
// holding sample i's value (docs/design.md, "Batched engine"): the translational and
// attitude gains, the command filter, the true rigid body and the disturbance steppers.
// Settings that select code (saturation and switching kinds, signs, flags) must agree
// across the lanes; `same_settings` tells whether they do.

#include <array>

#include "quadmc/control/attitude_gains.hpp"
#include "quadmc/control/command_filter.hpp"
#include "quadmc/control/nested_saturation_params.hpp"
#include "quadmc/math/batch.hpp"
#include "quadmc/model/disturbance.hpp"
#include "quadmc/model/quadrotor_dynamics.hpp"

namespace quadmc::lanes {

template <int W, class T>
using Of = std::array<const T*, W>;

/// Batch (type B) whose lane i is f(*in[i]).
template <class B, class T, class F>
inline B gather(const Of<B::kWidth, T>& in, F f) {
  B r;
  for (int i = 0; i < B::kWidth; ++i) r.set(i, f(*in[i]));
  return r;
}
/// Fixed-size Eigen object of batches whose lane i is f(*in[i]).
template <class B, int R, int C, class T, class F>
inline Eigen::Matrix<B, R, C> gather_matrix(const Of<B::kWidth, T>& in, F f) {
  Eigen::Matrix<B, R, C> r;
  for (int k = 0; k < R * C; ++k)
    r.coeffRef(k) = gather<B>(in, [&](const T& x) { return f(x).coeff(k); });
  return r;
}

template <class B>
inline NestedSaturationParamsT<B> gather_translational(
    const Of<B::kWidth, NestedSaturationParams>& in) {
  NestedSaturationParamsT<B> p;
  for (int a = 0; a < 3; ++a)
    for (int l = 0; l < 3; ++l) {
      using P = NestedSaturationParams;
      p.axis[a].level[l].L =
          gather<B>(in, [&](const P& x) { return x.axis[a].level[l].L; });
      p.axis[a].level[l].M =
          gather<B>(in, [&](const P& x) { return x.axis[a].level[l].M; });
      p.axis[a].k[l] = gather<B>(in, [&](const P& x) { return x.axis[a].k[l]; });
    }
  p.saturation = in[0]->saturation;
  p.switching.kind = in[0]->switching.kind;
  p.switching.width =
      gather<B>(in, [](const NestedSaturationParams& x) { return x.switching.width; });
  p.inner_sign = in[0]->inner_sign;
  return p;
}

template <class B>
inline AttitudeGainsT<B> gather_attitude(const Of<B::kWidth, AttitudeGains>& in) {
  using G = AttitudeGains;
  AttitudeGainsT<B> g;
  g.lambda1 = gather_matrix<B, 3, 1>(in, [](const G& x) { return x.lambda1; });
  g.lambda2 = gather_matrix<B, 3, 1>(in, [](const G& x) { return x.lambda2; });
  g.lambda3 = gather_matrix<B, 3, 1>(in, [](const G& x) { return x.lambda3; });
  g.K = gather_matrix<B, 3, 1>(in, [](const G& x) { return x.K; });
  g.gamma = gather<B>(in, [](const G& x) { return x.gamma; });
  g.mu = gather<B>(in, [](const G& x) { return x.mu; });
  g.epsilon = gather<B>(in, [](const G& x) { return x.epsilon; });
  g.switching.kind = in[0]->switching.kind;
  g.switching.width = gather<B>(in, [](const G& x) { return x.switching.width; });
  g.model_compensation = in[0]->model_compensation;
  return g;
}

template <class B>
inline CommandFilterT<B> gather_filter(const Of<B::kWidth, CommandFilter>& in) {
  using F = CommandFilter;
  return CommandFilterT<B>(
      gather<B>(in, [](const F& f) { return f.wn2(); }),
      gather<B>(in, [](const F& f) { return f.two_zeta_wn(); }),
      gather_matrix<B, 2, 2>(in, [](const F& f) { return f.phi(); }),
      gather_matrix<B, 2, 1>(in, [](const F& f) { return f.gamma(); }));
}

template <class B>
inline QuadrotorModelT<B> gather_body(const Of<B::kWidth, QuadrotorModel>& in) {
  using M = QuadrotorModel;
  QuadrotorModelT<B> m;
  m.mass_kg = gather<B>(in, [](const M& x) { return x.mass_kg; });
  m.J = gather_matrix<B, 3, 3>(in, [](const M& x) { return x.J; });
  m.J_inv = gather_matrix<B, 3, 3>(in, [](const M& x) { return x.J_inv; });
  return m;
}

template <class B>
inline DisturbanceStepperT<B> gather_disturbance(
    const Of<B::kWidth, DisturbanceStepper>& in) {
  using D = DisturbanceStepper;
  DisturbanceStepperT<B> d;
  d.amplitude = gather_matrix<B, 3, 1>(in, [](const D& x) { return x.amplitude; });
  d.frequency_rad_s =
      gather_matrix<B, 3, 1>(in, [](const D& x) { return x.frequency_rad_s; });
  d.phase_rad = gather_matrix<B, 3, 1>(in, [](const D& x) { return x.phase_rad; });
  d.bias = gather_matrix<B, 3, 1>(in, [](const D& x) { return x.bias; });
  d.ch = gather_matrix<B, 3, 1>(in, [](const D& x) { return x.ch; });
  d.sh = gather_matrix<B, 3, 1>(in, [](const D& x) { return x.sh; });
  d.cf = gather_matrix<B, 3, 1>(in, [](const D& x) { return x.cf; });
  d.sf = gather_matrix<B, 3, 1>(in, [](const D& x) { return x.sf; });
  return d;
}

/// Lane i of a fixed-size Eigen object of batches.
template <class Derived>
inline auto lane(const Eigen::MatrixBase<Derived>& m, int i) {
  Eigen::Matrix<double, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime> r;
  for (Eigen::Index k = 0; k < m.size(); ++k) r.coeffRef(k) = m.coeff(k)[i];
  return r;
}

}  // namespace quadmc::lanes
