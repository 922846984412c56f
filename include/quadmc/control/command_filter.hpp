#pragma once
/// @file
/// Second-order command filter (command-filtered backstepping, Farrell et al. 2009):
///   x_f'' = wn^2 (u - x_f) - 2 zeta wn x_f',
/// applied per component to the desired attitude b3d so that the attitude law receives
/// the reference (x_f, x_f', x_f'') without differentiating saturations and switching
/// terms. Discretised exactly for an input held over the control period (zero-order
/// hold).

#include <Eigen/Core>

#include "quadmc/control/command_filter_params.hpp"
#include "quadmc/math/scalar.hpp"

namespace quadmc {

/// Exact ZOH discretisation of the filter for the two components (rho13d, rho23d); its
/// coefficients in scalar type P (double; a batch type holding each lane's filter in the
/// batched engine).
template <class P = double>
class CommandFilterT {
 public:
  /// Filter state (per simulation), in scalar type S.
  template <class S = double>
  struct StateT {
    Vec2<S> x{Vec2<S>::Zero()};   ///< x_f
    Vec2<S> xd{Vec2<S>::Zero()};  ///< x_f'
  };
  using State = StateT<double>;
  using Vec = Eigen::Vector2d;

  CommandFilterT() = default;
  /// Precomputes the transition over one control period dt [s] (double filters).
  CommandFilterT(const CommandFilterParams& p, double dt_s);
  /// From its coefficients: wn^2, 2 zeta wn, the state transition and the input column.
  CommandFilterT(const P& wn2, const P& two_zeta_wn, const Eigen::Matrix<P, 2, 2>& phi,
                 const Vec2<P>& gamma)
      : wn2_(wn2), two_zeta_wn_(two_zeta_wn), phi_(phi), gamma_(gamma) {}
  /// Filter acceleration x_f'' for the current state and input.
  template <class S>
  Vec2<S> acceleration(const StateT<S>& s, const Vec2<S>& u) const {
    return wn2_ * (u - s.x) - two_zeta_wn_ * s.xd;
  }
  /// Advances the state by one period with input u held.
  template <class S>
  void step(StateT<S>& s, const Vec2<S>& u) const {
    const Vec2<S> x = phi_(0, 0) * s.x + phi_(0, 1) * s.xd + gamma_(0) * u;
    const Vec2<S> xd = phi_(1, 0) * s.x + phi_(1, 1) * s.xd + gamma_(1) * u;
    s.x = x;
    s.xd = xd;
  }
  const P& wn2() const { return wn2_; }
  const P& two_zeta_wn() const { return two_zeta_wn_; }
  const Eigen::Matrix<P, 2, 2>& phi() const { return phi_; }
  const Vec2<P>& gamma() const { return gamma_; }

 private:
  P wn2_{0.0}, two_zeta_wn_{0.0};
  Eigen::Matrix<P, 2, 2> phi_{Eigen::Matrix<P, 2, 2>::Identity()};
  Vec2<P> gamma_{Vec2<P>::Zero()};
};
template <>
CommandFilterT<double>::CommandFilterT(const CommandFilterParams& p, double dt_s);
using CommandFilter = CommandFilterT<double>;

}  // namespace quadmc
