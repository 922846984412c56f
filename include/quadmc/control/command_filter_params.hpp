#pragma once
/// @file
/// Constants of the second-order command filter of b3d (`gains.attitude.filter_*`).

namespace quadmc {

/// Filter constants. Defaults: wn = 20 rad/s, zeta = 1 (critically damped).
struct CommandFilterParams {
  double wn_rad_s{20.0};  ///< natural frequency [rad/s] (> 0)
  double zeta{1.0};       ///< damping ratio (> 0)
  void validate() const;  ///< throws std::invalid_argument naming gains.attitude.filter_*
};

}  // namespace quadmc
