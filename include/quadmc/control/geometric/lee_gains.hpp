#pragma once
/// @file
/// Gains of the geometric SE(3) tracking law `lee` (`[gains.lee]`; docs/design.md,
/// "Baseline laws"). Lee, Leok, McClamroch, "Geometric tracking control of a quadrotor
/// UAV on SE(3)", CDC 2010, section V: kx = 16 m, kv = 5.6 m, kR = 8.81, kW = 2.54 for
/// m = 4.34 kg, J = diag(0.0820, 0.0845, 0.1377) kg m^2 (preset `lee2010`).

#include "quadmc/model/vehicle_params.hpp"

namespace quadmc {

/// Mean roll/pitch inertia of the paper's vehicle, (0.0820 + 0.0845) / 2 [kg m^2].
inline constexpr double kLee2010MeanInertia = 0.5 * (0.0820 + 0.0845);

/// Gains of the `lee` law, in scalar type S (double; a batch type holding each lane's
/// gains in the batched engine). kx and kv are per kilogram of the nominal mass (the
/// paper's "16 m", "5.6 m"); kR and kW are absolute. The defaults are those of the os4
/// preset (lee_gains_for_preset).
template <class S = double>
struct LeeGainsT {
  S kx_per_kg{16.0};                            ///< position gain kx / m0 [1/s^2]
  S kv_per_kg{5.6};                             ///< velocity gain kv / m0 [1/s]
  S kR{8.81 * (7.5e-3 / kLee2010MeanInertia)};  ///< attitude gain [N m] (os4: 0.794)
  S kW{2.54 * (7.5e-3 / kLee2010MeanInertia)};  ///< rate gain [N m s] (os4: 0.229)
  /// Throws std::invalid_argument naming `gains.lee.<key>`.
  void validate() const;
};
template <>
void LeeGainsT<double>::validate() const;
using LeeGains = LeeGainsT<double>;

/// Default `lee` gains of a vehicle: the paper's kx/m and kv/m, and kR, kW scaled by the
/// vehicle's mean roll/pitch inertia over the paper's, (Jxx + Jyy) / 2 / 0.08325 kg m^2,
/// so that sqrt(kR/J) and kW/J (the attitude loop's frequency and damping rate) are the
/// paper's. For the lee2010 preset this gives exactly kR = 8.81, kW = 2.54.
LeeGains lee_gains_for_preset(const VehicleParams& v);

}  // namespace quadmc
