#pragma once
// The one closed-loop skeleton (docs/design.md, "Closed loop"): the time loop, the
// zero-order hold at the controller rate, RK4 sub-steps of the plant, failure checks,
// metric observation and trace decimation, for any (Plant, Controller) pair. Both are
// types with static functions over their constant data (Model / Params, built once per
// simulation) and their per-run state (Pinocchio's Model/Data split); the loop is a
// template on both, so it is monomorphic: no virtual call, no std::function and no heap
// allocation per step (traces are reserved up front).
//
// Plant concept (src/sim/plants/*.hpp):
//   static constexpr PlantKind kKind;                       the scenario.plant it is
//   using State = Eigen::Matrix<double, n, 1>;              integrated state
//   struct Model { Model(const Scenario&, double h); };     constants, disturbance
//   steppers struct Output;                                          what is observed at
//   a sample using Command; struct Applied; struct Input;            controller command,
//   applied
//                                                           input (after the actuator
//                                                           stage), input at an RK4 stage
//   struct Columns;                                         trace column ids
//   static double hover_thrust(const Scenario&);            m0 g of thrust_l2 (0: none)
//   static State initial_state(const Model&, const Scenario&);
//   static Output output(const Model&, const State&, double t);
//   static bool check(const Model&, const Output&, double t, SimulationResult&);
//   static Applied actuate(const Model&, const Command&);
//   static bool finite(const Applied&);
//   static std::array<Input, 3> stage_inputs(const Model&, const Applied&, double t);
//   static State derivative(const Model&, const State&, const Input&);
//   static void project(State&);                            e.g. renormalise quaternions
//   static void observe(const Model&, const Output&, const Applied&, StepObservation&);
//   static void declare(Trace&, const Model&, Columns&);
//   static void record(Trace&, const Columns&, const Model&, const Output&,
//                      const Applied&, double t);
//
// Controller concept (src/sim/controllers/*.hpp):
//   using Plant;                                            the plant type it drives
//   static std::string name();                              variant name
//   struct Params { explicit Params(const Scenario&); };    gains, nominal model, dt
//   struct State; struct Output { Plant::Command command; const char* singular; ... };
//   struct Columns;
//   static State initial_state(const Params&, const Scenario&);
//   static void start(const Params&, State&, const Plant::Output&);    once, at t = 0
//   static void command(const Params&, const State&, const Plant::Output&, Output&);
//   static void observe(const Params&, const State&, const Plant::Output&, const Output&,
//                       StepObservation&);
//   static void update(const Params&, State&, const Plant::Output&, const Output&);
//   static void declare(Trace&, const Params&, Columns&);
//   static void record(Trace&, const Columns&, const Params&, const State&,
//                      const Plant::Output&, const Output&);
//
// A plant with an actuator stage (the quadrotor) also has
//   static std::array<Input, 3> stage_inputs_span(const Model&, const Applied&, double t,
//                                                 double hh);   a step of any length
//   Model::trim                                             the command before t = delay
// for the transport delay (`actuator.delay_s`), which this loop applies: the command of
// sample k acts from t_k + d; with d = m dt + r (0 <= r < dt) the plant period
// [t_k, t_k+1) runs under the command of sample k - m - 1 until t_k + r and under that of
// sample k - m after, a plant step containing t_k + r being split there (docs/design.md,
// "Actuators"). The motor lag is the plant's (actuator states under RK4). A plant with
//   static Output measure(const Model&, const Output&, long k);   Model::sensed
// has a sensor stage: when `sensed`, the controller gets measure(y, k) (docs/design.md,
// "Sensors"); the plant's metrics, checks and trace keep the true y.

#include <cmath>
#include <vector>

#include "failure_message.hpp"
#include "quadmc/sim/metric_accumulator.hpp"
#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/sim/trace.hpp"
#include "rk4.hpp"

// Sanitizer builds check correctness, not speed: flattening the instrumented loop makes
// the registry's translation unit take many minutes to compile.
#if defined(__SANITIZE_ADDRESS__) || defined(QUADMC_NO_FLATTEN)
#define QUADMC_FLATTEN
#else
#define QUADMC_FLATTEN [[gnu::flatten]]
#endif

namespace quadmc {

/// Runs one simulation of `sc` with plant P under controller C. `trace` (optional)
/// receives the time series (every trace->stride-th sample and the last). Thread safe
/// for distinct traces. Precondition: sc.validate() passed and sc.plant == P::kKind.
/// `flatten` inlines every call of the loop body into one function, as a hand-written
/// loop would be; without it GCC calls some of the small per-step functions out of line
/// (measured: 2-5 % more instructions per step).
template <class P, class C>
QUADMC_FLATTEN SimulationResult run_closed_loop(const Scenario& sc, Trace* trace) {
  static_assert(std::is_same_v<typename C::Plant, P>, "controller drives another plant");
  const double dt = sc.dt();
  const long n = sc.steps();
  const int sub = sc.sim.substeps;
  const double h = dt / sub;
  const typename P::Model model(sc, h);
  const typename C::Params params(sc);
  typename P::State x = P::initial_state(model, sc);
  typename C::State cs = C::initial_state(params, sc);
  MetricAccumulator acc(sc.metrics, sc.sim.duration_s, P::hover_thrust(sc));
  SimulationResult res;
  res.status = Status::kOk;

  int c_t = 0;
  typename P::Columns pcols{};
  typename C::Columns ccols{};
  if (trace) {
    c_t = trace->add_column("t", 1, "s");
    P::declare(*trace, model, pcols);
    C::declare(*trace, params, ccols);
    trace->reserve(static_cast<std::size_t>(n / trace->stride + 2));
  }

  // Transport delay: a ring of the last m + 2 applied commands (allocated once).
  constexpr bool kDelayable =
      requires(const typename P::Model& md, const typename P::Applied& ap) {
    P::stage_inputs_span(md, ap, 0.0, 1.0);
    md.trim;
  };
  long delay_m = 0;      // whole control periods of the delay
  double delay_r = 0.0;  // the rest, in [0, dt)
  bool delayed = false;
  std::vector<typename P::Applied> line;
  if constexpr (kDelayable) {
    if (sc.actuator.delay()) {
      delayed = true;
      delay_m = static_cast<long>(std::floor(sc.actuator.delay_s / dt));
      delay_r = sc.actuator.delay_s - static_cast<double>(delay_m) * dt;
      if (delay_r >= dt * (1.0 - 1e-12)) {  // d / dt rounded below an integer
        ++delay_m;
        delay_r = 0.0;
      } else if (delay_r <= dt * 1e-12) {
        delay_r = 0.0;
      }
      line.assign(static_cast<std::size_t>(delay_m + 2), model.trim);
    }
  }
  const auto line_at = [&](long i) -> const typename P::Applied& {
    if constexpr (kDelayable) {
      if (i < 0) return model.trim;
    }
    return line[static_cast<std::size_t>(i % static_cast<long>(line.size()))];
  };

  // Sensor stage: the controller sees a measured copy of the output (metrics and
  // traces keep the true one).
  constexpr bool kSensed =
      requires(const typename P::Model& md, const typename P::Output& yo) {
    P::measure(md, yo, 0L);
    md.sensed;
  };
  bool sensed = false;
  if constexpr (kSensed) sensed = model.sensed;
  [[maybe_unused]] typename P::Output measured{};

  typename C::Output u{};
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (!qm::all_finite(x)) {
      res.fail(Status::kNonfinite, t,
               failure_message("non-finite plant state at t = %.6g s", t));
      break;
    }
    const typename P::Output y = P::output(model, x, t);
    if (P::check(model, y, t, res)) break;  // diverged, overturned
    const typename P::Output* seen = &y;
    if constexpr (kSensed) {
      if (sensed) {
        measured = P::measure(model, y, k);
        seen = &measured;
      }
    }
    if (k == 0) C::start(params, cs, *seen);
    C::command(params, cs, *seen, u);
    if (u.singular) {
      res.fail(Status::kSingular, t, u.singular);
      break;
    }
    const typename P::Applied computed = P::actuate(model, u.command);
    if (!P::finite(computed)) {
      res.fail(Status::kNonfinite, t,
               failure_message("non-finite command at t = %.6g s", t));
      break;
    }
    // With a delay: `after` acts from t + delay_r to t + dt, `a` (acting now) before.
    if (delayed)
      line[static_cast<std::size_t>(k % static_cast<long>(line.size()))] = computed;
    const typename P::Applied& after = delayed ? line_at(k - delay_m) : computed;
    const typename P::Applied& a =
        delayed && delay_r > 0.0 ? line_at(k - delay_m - 1) : after;

    StepObservation ob;
    ob.t = t;
    ob.interval_s = k < n ? dt : 0.0;
    P::observe(model, y, a, ob);
    C::observe(params, cs, *seen, u, ob);
    acc.observe(ob);
    if (trace && (k % trace->stride == 0 || k == n)) {
      trace->put(c_t, t);
      P::record(*trace, pcols, model, y, a, t);
      C::record(*trace, ccols, params, cs, *seen, u);
    }
    if (k == n) break;

    // Controller states advance once per control period; the plant integrates with the
    // command held (zero-order hold), inputs at the RK4 stage times.
    C::update(params, cs, *seen, u);
    for (int j = 0; j < sub; ++j) {
      const double t0 = t + j * h;
      const typename P::Applied* held = &after;
      if (delayed && delay_r > 0.0) {
        const double local = delay_r - j * h;  // the switching instant, from t0
        if (local >= h) {
          held = &a;
        } else if (local > 0.0) {
          if constexpr (kDelayable) {  // split the step at the switching instant
            for (int part = 0; part < 2; ++part) {
              const double hh = part == 0 ? local : h - local;
              const auto in = P::stage_inputs_span(model, part == 0 ? a : after,
                                                   part == 0 ? t0 : t0 + local, hh);
              const auto f = [&](int stage, const typename P::State& s) {
                return P::derivative(model, s, in[stage]);
              };
              x = rk4_step_staged(f, x, hh);
              P::project(x);
            }
          }
          continue;
        }
      }
      const auto in = P::stage_inputs(model, *held, t0);
      const auto f = [&](int stage, const typename P::State& s) {
        return P::derivative(model, s, in[stage]);
      };
      x = rk4_step_staged(f, x, h);
      P::project(x);
    }
    ++res.steps;
  }
  res.simulated_s = static_cast<double>(res.steps) * dt;
  res.metrics = acc.finish(res.status, res.fail_time_s);
  return res;
}

}  // namespace quadmc
