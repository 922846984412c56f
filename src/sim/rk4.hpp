#pragma once
/// @file
/// Classical fourth-order Runge-Kutta step for fixed-size Eigen state vectors.

namespace quadmc {

/// Advances x from t by h with x' = f(t, x). f must return a value of the state type.
/// Allocation free for fixed-size states; the call is inlined into the closed loop.
template <class State, class F>
inline State rk4_step(const F& f, double t, const State& x, double h) {
  const State k1 = f(t, x);
  const State k2 = f(t + 0.5 * h, State(x + (0.5 * h) * k1));
  const State k3 = f(t + 0.5 * h, State(x + (0.5 * h) * k2));
  const State k4 = f(t + h, State(x + h * k3));
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// RK4 step whose right-hand side depends on time only through inputs known at the three
/// distinct stage times: f(stage, x) with stage 0 (t), 1 (t + h/2, used twice), 2 (t +
/// h). Same arithmetic as rk4_step otherwise. Four calls, not a loop over the stages: the
/// rolled loop halved the batched engine's speed (measured), for bit for bit the same
/// values.
template <class State, class F>
inline State rk4_step_staged(const F& f, const State& x, double h) {
  const State k1 = f(0, x);
  const State k2 = f(1, State(x + (0.5 * h) * k1));
  const State k3 = f(1, State(x + (0.5 * h) * k2));
  const State k4 = f(2, State(x + h * k3));
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace quadmc
