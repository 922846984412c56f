#pragma once
/// @file
/// Simulation outcome codes (contract, stored as uint8 in HDF5; docs/design.md, "Closed
/// loop").

#include <cstddef>
#include <cstdint>
#include <string>

namespace quadmc {

/// Outcome of one closed-loop simulation.
enum class Status : std::uint8_t {
  kOk = 0,          ///< ran to the end
  kDiverged = 1,    ///< |e_p| > fail.position_m or |w|_inf > fail.rate_rad_s
  kOverturned = 2,  ///< R33 <= 0
  kSingular = 3,    ///< controller's G(Theta) or b3d undefined
  kNonfinite = 4,   ///< NaN or Inf in the state or the command
  kError = 5,       ///< an exception inside the simulation (message kept)
  /// The sampled case violates a physical constraint (a negative mass, ...; the message
  /// names the key): not simulated, and excluded from failure rates and comparisons.
  kInvalid = 6,
  /// A sustained oscillation (fail.oscillation on): the RMS of |w| over the last
  /// fail.oscillation_window_s of the run exceeds fail.oscillation_rate_rad_s. A failure,
  /// judged at the end of the run.
  kOscillating = 7,
  kNotRun = 255,  ///< not simulated (yet)
};

/// Lower-case name of a status (`ok`, `diverged`, ...).
const char* status_name(Status s);
/// All statuses in code order, for tables and attributes.
inline constexpr Status kAllStatuses[] = {
    Status::kOk,        Status::kDiverged, Status::kOverturned,  Status::kSingular,
    Status::kNonfinite, Status::kError,    Status::kInvalid,     Status::kOscillating,
    Status::kNotRun};
/// Index of status s in kAllStatuses (kStatusCount when it is not one).
constexpr std::size_t status_index(Status s) {
  std::size_t i = 0;
  while (i < sizeof(kAllStatuses) / sizeof(Status) && kAllStatuses[i] != s) ++i;
  return i;
}
/// Number of statuses (entries of kAllStatuses).
inline constexpr std::size_t kStatusCount = sizeof(kAllStatuses) / sizeof(Status);

/// Whether a stored status leaves the row out of failure rates, comparisons and
/// criteria: not run (yet), or an invalid sampled case.
inline bool excluded_status(std::uint8_t s) {
  return s == static_cast<std::uint8_t>(Status::kNotRun) ||
         s == static_cast<std::uint8_t>(Status::kInvalid);
}

}  // namespace quadmc
