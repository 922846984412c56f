#pragma once
// The one closed loop (docs/design.md, "Closed loop"): the time loop, the zero-order hold
// at the controller rate, RK4 sub-steps of the plant, failure checks, the sensor stage,
// the transport delay, metric observation and traces, for any (Plant, Controller) pair
// on any scalar type S: double runs one sample (the scalar engine), a batch type
// (math/batch.hpp) W samples in lockstep, one per lane (the batched engine), with the
// same arithmetic lane by lane, so each lane's result is the scalar engine's bit for bit.
// A lane that fails is masked: its arithmetic goes on (lanes cannot skip instructions)
// but nothing of it is recorded; the run ends when every lane has failed or finished.
//
// Plant and controller are types with a nested template On<S> of static functions over
// their constant data (Model / Params, built once per run from the lanes' scenarios) and
// their per-run state (Pinocchio's Model/Data split); the loop is a template on both, so
// it is monomorphic: no virtual call, no std::function and no heap allocation per step
// (traces are reserved up front).
//
// Plant::On<S> (src/sim/plants/*.hpp; Mask = qm::Mask<S>):
//   using State;                                            integrated state (of S)
//   struct Model { Model(const Lanes<S>&, double h); };     constants, disturbance steppers
//   struct Output; Command; Applied; Stages; Columns;       observed at a sample; the
//                                                           controller's command, the
//                                                           applied input (after the
//                                                           actuator stage), the inputs
//                                                           at one step's RK4 stages;
//                                                           trace column ids
//   static State initial_state(const Model&, const Lanes<S>&);
//   static Output output(const Model&, const State&, double t);
//   static Mask failing(const Model&, const Output&);        lanes a failure check fires in
//   static bool check_lane(const Model&, const Output&, int lane, double t,
//                          SimulationResult&);              records that lane's failure
//   static Applied actuate(const Model&, const Command&);
//   static Mask finite(const Applied&);
//   static Stages stage_inputs(const Model&, const Applied&, double t);
//   static void advance(const Model&, State&, const Stages&, double h);
//                                                           one RK4 step (and projection)
//   static void observe(const Model&, const Output&, const Applied&,
//                       StepObservationT<S>&);
//   static void declare(TraceSink<S>&, const Model&, Columns&);
//   static void record(TraceSink<S>&, const Columns&, const Model&, const Output& y,
//                      const Output& seen, const Command& command,
//                      const Applied& acting, double t);
//                                                           y the true output, seen what
//                                                           the controller received
//                                                           (measured), command its output,
//                                                           acting the input applied now
//                                                           (after delay and lag)
//   the plant type itself: static double hover_thrust(const Scenario&)  m0 g (0: none)
//   optional: static S oscillation_sq(const Output&)        |w|^2, for the sustained-
//                                                           oscillation check
//                                                           (oscillation_check.hpp)
//
// Controller::On<S> (src/sim/controllers/*.hpp), for the plant type Controller::Plant:
//   struct Params { explicit Params(const Lanes<S>&); };    gains, nominal model, dt
//   struct State; struct Output { Plant::On<S>::Command command; ... }; struct Columns;
//   static State initial_state(const Params&, const Lanes<S>&);
//   static void start(const Params&, State&, const Plant::Output&);    once, at t = 0
//   static void command(const Params&, const State&, const Plant::Output&, Output&);
//   template <class F> static void singular(const Output&, F&& fail);  fail(mask,
//                                                           message[, status]) per
//                                                           singular condition, in
//                                                           report order (status
//                                                           default: singular)
//   static void observe(const Params&, const State&, const Plant::Output&, const Output&,
//                       StepObservationT<S>&);
//   static void update(const Params&, State&, const Plant::Output&, const Output&);
//   static void declare(TraceSink<S>&, const Params&, Columns&);
//   static void record(TraceSink<S>&, const Columns&, const Params&, const State&,
//                      const Plant::Output&, const Output&);
//
// A plant with an actuator stage (the quadrotor) also has
//   static Stages stage_inputs_span(const Model&, const Applied&, double t, double hh);
//                                                           a step of any length
//   Model::trim                                             the command before t = delay
// for the transport delay (`actuator.delay_s`), which this loop applies: the command of
// sample k acts from t_k + d; with d = m dt + r (0 <= r < dt) the plant period
// [t_k, t_k+1) runs under the command of sample k - m - 1 until t_k + r and under that of
// sample k - m after, a plant step containing t_k + r being split there (docs/design.md,
// "Actuators"). The motor lag is the plant's (actuator states under RK4). A plant with
//   static Output measure(const Model&, const Output&, long k);   Model::sensed
// has a sensor stage: when `sensed`, the controller gets measure(y, k) (docs/design.md,
// "Sensors"); the plant's metrics, checks and trace keep the true y.
//
// Lanes share what selects code and the time grid; those settings are read from lane 0
// after lanes::uniform has checked them (NotUniform otherwise: simulate_batch then runs
// the lanes one by one).

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "failure_message.hpp"
#include "lanes.hpp"
#include "oscillation_check.hpp"
#include "quadmc/sim/metric_accumulator.hpp"
#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/sim/trace.hpp"
#include "rk4.hpp"
#include "trace_sink.hpp"

// Sanitizer builds check correctness, not speed: flattening the instrumented loop makes
// its translation units take many minutes to compile.
#if defined(__SANITIZE_ADDRESS__) || defined(QUADMC_NO_FLATTEN)
#define QUADMC_FLATTEN
#else
#define QUADMC_FLATTEN [[gnu::flatten]]
#endif

namespace quadmc {

/// How the loop calls its cold parts (set-up, failures, sensors, traces): Out::call(f)
/// runs f(). The variant units pass a policy whose call is a separate function built for
/// their instruction set (src/sim/variant-inl.hpp), which keeps the flattened step small
/// (compile time) without a batch crossing functions built for different instruction
/// sets; this default inlines.
struct InlineCalls {
  template <class F>
  static void call(const F& f) {
    f();
  }
};

/// False for a controller that runs one sample at a time only (`static constexpr bool
/// kBatched = false;`: its variant has no batched engine).
template <class C>
inline constexpr bool batched_controller = [] {
  if constexpr (requires { C::kBatched; })
    return static_cast<bool>(C::kBatched);
  else
    return true;
}();

/// Runs the lanes of `in` with plant P under controller C on scalar type S, writing each
/// live lane's result to in.out[i] and its time series (every stride-th sample and the
/// last) to in.trace[i] when set. Thread safe for distinct traces and results.
/// Preconditions: every scenario passed validate(), has plant P::kKind and (for a batch)
/// shares lane 0's time grid. Throws NotUniform (nothing written) when lanes differ in a
/// setting they must share. Inlined into the flattened entry points of the variant units
/// (src/sim/variant-inl.hpp), as a hand-written loop would be.
template <class P, class C, class S, class Out = InlineCalls>
inline void run_closed_loop(const Lanes<S>& in) {
  static_assert(std::is_same_v<typename C::Plant, P>, "controller drives another plant");
  using Pl = typename P::template On<S>;
  using Ct = typename C::template On<S>;
  using Mask = qm::Mask<S>;
  constexpr int W = Lanes<S>::kWidth;

  const Scenario& sc0 = in[0];
  lanes::uniform(in, [](const Scenario& s) { return s.sim.duration_s; },
                 "scenario.duration_s");
  lanes::uniform(in, [](const Scenario& s) { return s.sim.controller_rate_hz; },
                 "scenario.controller_rate_hz");
  lanes::uniform(in, [](const Scenario& s) { return s.sim.substeps; }, "scenario.substeps");
  const double delay_s =
      lanes::uniform(in, [](const Scenario& s) { return s.actuator.delay_s; },
                     "actuator.delay_s");
  const double dt = sc0.dt();
  const long n = sc0.steps();
  const int sub = sc0.sim.substeps;
  const double h = dt / sub;
  // Sustained oscillation (fail.oscillation): |w|^2 summed over the tail window.
  OscillationCheck<Pl, S> osc(in, n);
  // Set-up (once per run): the lanes' constants, initial states, accumulators, traces.
  std::optional<typename Pl::Model> model_storage;
  std::optional<typename Ct::Params> params_storage;
  std::optional<MetricAccumulatorT<S>> acc_storage;
  typename Pl::State x;
  typename Ct::State cs;
  Out::call([&] {
    model_storage.emplace(in, h);
    params_storage.emplace(in);
    x = Pl::initial_state(*model_storage, in);
    cs = Ct::initial_state(*params_storage, in);
    acc_storage.emplace(
        lanes::gather(in, [](const Scenario& s) { return s.metrics.settle_tol_m; }),
        lanes::gather(in,
                      [](const Scenario& s) {
                        return (1.0 - s.metrics.tail_fraction) * s.sim.duration_s;
                      }),
        lanes::gather(in, [](const Scenario& s) { return P::hover_thrust(s); }));
  });
  const typename Pl::Model& model = *model_storage;
  const typename Ct::Params& params = *params_storage;
  MetricAccumulatorT<S>& acc = *acc_storage;
  std::array<SimulationResult, W> res;
  for (SimulationResult& r : res) r.status = Status::kOk;
  Mask alive = qm::first_lanes<S>(in.n);  // padding lanes never count
  // Lanes of m fail with status st at t and message `what` (message(t) makes it).
  const auto fail_lanes = [&](const Mask& m, Status st, double t, const auto& message) {
    Out::call([&] {
      const std::string what = message(t);
      for (int i = 0; i < W; ++i)
        if (qm::lane(m, i)) res[static_cast<std::size_t>(i)].fail(st, t, what);
      alive = alive && !m;
    });
  };

  TraceSink<S> traces(in.trace);
  const bool traced = traces.any();
  int stride = 1, c_t = 0;
  typename Pl::Columns pcols{};
  typename Ct::Columns ccols{};
  if (traced) {
    Out::call([&] {
      stride = traces.stride();
      c_t = traces.add_column("t", 1, "s");
      Pl::declare(traces, model, pcols);
      Ct::declare(traces, params, ccols);
      traces.reserve(static_cast<std::size_t>(n / stride + 2));
    });
  }

  // Transport delay: a ring of the last m + 2 applied commands (allocated once).
  constexpr bool kDelayable =
      requires(const typename Pl::Model& md, const typename Pl::Applied& ap) {
    Pl::stage_inputs_span(md, ap, 0.0, 1.0);
    md.trim;
  };
  long delay_m = 0;      // whole control periods of the delay
  double delay_r = 0.0;  // the rest, in [0, dt)
  bool delayed = false;
  std::vector<typename Pl::Applied> line;
  if constexpr (kDelayable) {
    if (delay_s > 0.0) {
      delayed = true;
      delay_m = static_cast<long>(std::floor(delay_s / dt));
      delay_r = delay_s - static_cast<double>(delay_m) * dt;
      if (delay_r >= dt * (1.0 - 1e-12)) {  // d / dt rounded below an integer
        ++delay_m;
        delay_r = 0.0;
      } else if (delay_r <= dt * 1e-12) {
        delay_r = 0.0;
      }
      line.assign(static_cast<std::size_t>(delay_m + 2), model.trim);
    }
  }
  const auto line_at = [&](long i) -> const typename Pl::Applied& {
    if constexpr (kDelayable) {
      if (i < 0) return model.trim;
    }
    return line[static_cast<std::size_t>(i % static_cast<long>(line.size()))];
  };

  // Sensor stage: the controller sees a measured copy of the output (metrics and
  // traces keep the true one).
  constexpr bool kSensed =
      requires(const typename Pl::Model& md, const typename Pl::Output& yo) {
    Pl::measure(md, yo, 0L);
    md.sensed;
  };
  bool sensed = false;
  if constexpr (kSensed) sensed = model.sensed;
  [[maybe_unused]] typename Pl::Output measured{};

  typename Ct::Output u{};
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * dt;
    const Mask bad_state = alive && !qm::all_finite(x);
    if (qm::any(bad_state))
      fail_lanes(bad_state, Status::kNonfinite, t, [](double tt) {
        return failure_message("non-finite plant state at t = %.6g s", tt);
      });
    if (!qm::any(alive)) break;
    const typename Pl::Output y = Pl::output(model, x, t);
    // Failure checks (diverged, overturned), lane by lane where one fires.
    const Mask check = alive && Pl::failing(model, y);
    if (qm::any(check)) {
      Out::call([&] {
        for (int i = 0; i < W; ++i)
          if (qm::lane(check, i) &&
              Pl::check_lane(model, y, i, t, res[static_cast<std::size_t>(i)]))
            qm::set_lane(alive, i, false);
      });
      if (!qm::any(alive)) break;
    }
    osc.observe(k, y);
    const typename Pl::Output* seen = &y;
    if constexpr (kSensed) {
      if (sensed) {
        Out::call([&] { measured = Pl::measure(model, y, k); });
        seen = &measured;
      }
    }
    if (k == 0) Ct::start(params, cs, *seen);
    Ct::command(params, cs, *seen, u);
    Ct::singular(u, [&](const Mask& m, const char* what, Status st = Status::kSingular) {
      const Mask s = alive && m;
      if (qm::any(s)) fail_lanes(s, st, t, [what](double) { return std::string(what); });
    });
    if (!qm::any(alive)) break;
    const typename Pl::Applied computed = Pl::actuate(model, u.command);
    const Mask bad_command = alive && !Pl::finite(computed);
    if (qm::any(bad_command))
      fail_lanes(bad_command, Status::kNonfinite, t, [](double tt) {
        return failure_message("non-finite command at t = %.6g s", tt);
      });
    if (!qm::any(alive)) break;
    // With a delay: `after` acts from t + delay_r to t + dt, `a` (acting now) before.
    if (delayed)
      line[static_cast<std::size_t>(k % static_cast<long>(line.size()))] = computed;
    const typename Pl::Applied& after = delayed ? line_at(k - delay_m) : computed;
    const typename Pl::Applied& a =
        delayed && delay_r > 0.0 ? line_at(k - delay_m - 1) : after;

    StepObservationT<S> ob;
    ob.t = t;
    ob.interval_s = k < n ? dt : 0.0;
    Pl::observe(model, y, a, ob);
    Ct::observe(params, cs, *seen, u, ob);
    acc.observe(ob, alive);
    if (traced && (k % stride == 0 || k == n)) {
      Out::call([&] {
        traces.live(alive);
        traces.put(c_t, t);
        Pl::record(traces, pcols, model, y, *seen, u.command, a, t);
        Ct::record(traces, ccols, params, cs, *seen, u);
      });
    }
    if (k == n) {
      // The oscillation check, once the run is through (after every other check).
      const Mask o = osc.on ? alive && osc.failing() : Mask(false);
      if (qm::any(o)) {
        Out::call([&] {
          for (int i = 0; i < W; ++i)
            if (qm::lane(o, i))
              res[static_cast<std::size_t>(i)].fail(Status::kOscillating, t,
                                                    osc.message(in[i], i, t));
        });
      }
      break;
    }

    // Controller states advance once per control period; the plant integrates with the
    // command held (zero-order hold), inputs at the RK4 stage times.
    Ct::update(params, cs, *seen, u);
    for (int j = 0; j < sub; ++j) {
      const double t0 = t + j * h;
      // The step's parts: the whole step under one command, or (with a delay whose
      // switching instant falls inside it) two, split there, their stage inputs
      // evaluated directly (stage_inputs_span).
      const typename Pl::Applied* held[2] = {&after, &after};
      double t_part[2] = {t0, t0}, h_part[2] = {h, h};
      int parts = 1;
      bool split = false;
      if (delayed && delay_r > 0.0) {
        const double local = delay_r - j * h;  // the switching instant, from t0
        if (local >= h) {
          held[0] = &a;
        } else if (local > 0.0) {
          split = true;
          parts = 2;
          held[0] = &a;
          h_part[0] = local;
          t_part[1] = t0 + local;
          h_part[1] = h - local;
        }
      }
      for (int part = 0; part < parts; ++part) {
        if constexpr (kDelayable) {
          if (split) {
            Pl::advance(model, x,
                        Pl::stage_inputs_span(model, *held[part], t_part[part],
                                              h_part[part]),
                        h_part[part]);
            continue;
          }
        }
        Pl::advance(model, x, Pl::stage_inputs(model, *held[part], t_part[part]),
                    h_part[part]);
      }
    }
    for (int i = 0; i < W; ++i)
      if (qm::lane(alive, i)) ++res[static_cast<std::size_t>(i)].steps;
  }
  for (int i = 0; i < in.n; ++i) {
    SimulationResult& r = res[static_cast<std::size_t>(i)];
    r.simulated_s = static_cast<double>(r.steps) * dt;
    r.metrics = MetricAccumulator(acc.lane(i), in[i].sim.duration_s)
                    .finish(r.status, r.fail_time_s);
    *in.out[static_cast<std::size_t>(i)] = std::move(r);
  }
}

/// One simulation of plant P under controller C on the scalar engine: for tests that pair
/// a plant with a controller of their own (the registry's variants: simulate()).
template <class P, class C>
SimulationResult run_one(const Scenario& sc, Trace* trace = nullptr) {
  SimulationResult r;
  run_closed_loop<P, C, double>(Lanes<double>(sc, trace, r));
  return r;
}

}  // namespace quadmc
