#pragma once
/// @file
/// Second-order command filter (command-filtered backstepping, Farrell et al. 2009):
///   x_f'' = wn^2 (u - x_f) - 2 zeta wn x_f',
/// applied per component to the desired attitude b3d so that the attitude law receives
/// the reference (x_f, x_f', x_f'') without differentiating saturations and switching
/// terms. Discretised exactly for an input held over the control period (zero-order
/// hold).

#include <Eigen/Core>

namespace quadmc {

/// Filter constants. Defaults: wn = 20 rad/s, zeta = 1 (critically damped).
struct CommandFilterParams {
  double wn_rad_s{20.0};  ///< natural frequency [rad/s] (> 0)
  double zeta{1.0};       ///< damping ratio (> 0)
  void validate() const;  ///< throws std::invalid_argument naming gains.attitude.filter_*
};

/// Exact ZOH discretisation of the filter for N independent components.
class CommandFilter {
 public:
  using Vec = Eigen::Vector2d;  ///< the two filtered components (rho13d, rho23d)
  struct State {
    Vec x{Vec::Zero()};   ///< x_f
    Vec xd{Vec::Zero()};  ///< x_f'
  };
  CommandFilter() = default;
  /// Precomputes the transition over one control period dt [s].
  CommandFilter(const CommandFilterParams& p, double dt_s);
  /// Filter acceleration x_f'' for the current state and input.
  Vec acceleration(const State& s, const Vec& u) const {
    return wn2_ * (u - s.x) - two_zeta_wn_ * s.xd;
  }
  /// Advances the state by one period with input u held.
  void step(State& s, const Vec& u) const {
    const Vec x = phi_(0, 0) * s.x + phi_(0, 1) * s.xd + gamma_(0) * u;
    const Vec xd = phi_(1, 0) * s.x + phi_(1, 1) * s.xd + gamma_(1) * u;
    s.x = x;
    s.xd = xd;
  }

 private:
  double wn2_{0.0}, two_zeta_wn_{0.0};
  Eigen::Matrix2d phi_{Eigen::Matrix2d::Identity()};
  Eigen::Vector2d gamma_{Eigen::Vector2d::Zero()};
};

}  // namespace quadmc
