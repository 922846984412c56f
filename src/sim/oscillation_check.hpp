#pragma once
// The sustained-oscillation check of the closed loop (docs/design.md, "Closed loop",
// `fail.oscillation`): a running sum of the plant's |w|^2 over the samples of the run's
// tail window (the last fail.oscillation_window_s, known in samples from the duration and
// the control period), judged once at the last sample: RMS |w| above
// fail.oscillation_rate_rad_s ends the run `oscillating`. One addition per sample in the
// window, no allocation; the same arithmetic on every lane as on the scalar engine.
//
// A plant takes part with
//   static S oscillation_sq(const Output&);     |w|^2 of the true body rate
// (the quadrotor); Scenario::validate() rejects fail.oscillation for the others.

#include <cstddef>
#include <string>

#include "failure_message.hpp"
#include "lanes.hpp"
#include "quadmc/sim/scenario.hpp"

namespace quadmc {

template <class Pl, class S>
struct OscillationCheck {
  using Mask = qm::Mask<S>;
  static constexpr bool kApplies =
      requires(const typename Pl::Output& y) { Pl::oscillation_sq(y); };

  bool on{false};
  long samples{0};  ///< samples in the window
  long from{0};     ///< first sample of the window (samples n - samples + 1 .. n)
  S sum{0.0};       ///< running sum of |w|^2 over the window's samples so far
  S limit{0.0};     ///< fail.oscillation_rate_rad_s

  /// The lanes' settings (on/off and the window shared: NotUniform otherwise), for a run
  /// of samples 0 .. n.
  OscillationCheck(const Lanes<S>& in, long n) {
    if constexpr (kApplies) {
      on = lanes::uniform(in, [](const Scenario& s) { return s.fail.oscillation; },
                          "fail.oscillation");
      if (!on) return;
      samples = lanes::uniform(
          in,
          [](const Scenario& s) {
            return s.fail.oscillation_samples(s.sim.controller_rate_hz);
          },
          "fail.oscillation_window_s");
      from = n - samples + 1;
      limit = lanes::gather(in, [](const Scenario& s) { return s.fail.oscillation_rate_rad_s; });
    }
  }

  /// Adds sample k's |w|^2 when k is in the window.
  void observe(long k, const typename Pl::Output& y) {
    if constexpr (kApplies) {
      if (on && k >= from) sum += Pl::oscillation_sq(y);
    }
  }
  /// RMS |w| over the window [rad/s] (after the last sample).
  S rms() const { return qm::sqrt(sum / static_cast<double>(samples)); }
  /// The lanes whose window RMS exceeds the limit (after the last sample).
  Mask failing() const { return rms() > limit; }
  /// The failure message of lane i.
  std::string message(const Scenario& sc, int i, double t) const {
    return failure_message(
        "RMS |w| = %.6g rad/s over the last %.6g s > fail.oscillation_rate_rad_s = %.6g "
        "at t = %.6g s",
        qm::lane(rms(), i), static_cast<double>(samples) / sc.sim.controller_rate_hz,
        sc.fail.oscillation_rate_rad_s, t);
  }
};

}  // namespace quadmc
