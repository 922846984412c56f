#pragma once
// A plug-in's controller (include/quadmc/plugin.h; docs/plugins.md) as a quadrotor
// controller of the closed loop (src/sim/closed_loop.hpp), scalar engine only: the
// plug-in's compute is C code behind a function pointer, one call per control period.
// Its PluginInfo comes as the lanes' context (the variant entry's, src/sim/plugin.cpp);
// its per-run state is a zeroed block of the declared size, allocated once per run.

#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include "../lanes.hpp"
#include "../plants/quadrotor.hpp"
#include "../trace_sink.hpp"
#include "quadmc/model/vehicle_params.hpp"
#include "quadmc/plugin.h"
#include "quadmc/sim/plugin.hpp"

namespace quadmc {

struct PluginController {
  using Plant = QuadrotorPlant;
  /// A C function behind a pointer: one sample at a time.
  static constexpr bool kBatched = false;
  static std::string name() { return "plugin"; }  // the entry takes the plug-in's name
  static const char* gain_unit() { return "1"; }
  static bool same_batch(const Scenario&, const Scenario&) { return true; }

  template <class S>
  struct On;
};

template <>
struct PluginController::On<double> {
  using PlantOut = Plant::On<double>::Output;
  using Command = Plant::On<double>::Command;

  struct Params {
    const quadmc_controller* table;
    std::vector<double> values;  ///< the plug-in's parameters, in its declared order
    quadmc_setup setup;
    explicit Params(const Lanes<double>& in)
        : Params(in, *static_cast<const PluginInfo*>(in.context)) {}
    Params(const Lanes<double>& in, const PluginInfo& info) : table(info.table), setup{} {
      const Scenario& sc = in[0];
      for (std::size_t i = 0; i < info.params.size(); ++i)
        values.push_back(plugin_param(sc, info.param_offset + i));
      setup.mass_kg = sc.nominal.mass_kg;
      for (int i = 0; i < 3; ++i) setup.inertia_kgm2[i] = sc.nominal.inertia_kgm2[i];
      setup.gravity_m_s2 = kGravity;
      setup.dt_s = sc.dt();
    }
  };
  /// The plug-in's state block (16-byte aligned, zeroed, state_size bytes); its finish
  /// (if any) runs when the run's state ends.
  struct Finish {
    void (*finish)(void*);
    void operator()(std::max_align_t* p) const {
      if (finish != nullptr) finish(p);
      delete[] p;
    }
  };
  struct State {
    std::unique_ptr<std::max_align_t[], Finish> block{nullptr, Finish{nullptr}};
    long k{0};  ///< control periods so far (t = k dt, as the loop's clock)
  };
  struct Output {
    Command command;
    quadmc_command raw;
    int code{0};  ///< compute's return (non-zero: the sample fails with status error)
  };
  struct Columns {};

  static State initial_state(const Params& p, const Lanes<double>&) {
    State s;
    const std::size_t n = (p.table->state_size + sizeof(std::max_align_t) - 1) /
                          sizeof(std::max_align_t);
    std::unique_ptr<std::max_align_t[]> block(new std::max_align_t[n == 0 ? 1 : n]());
    char message[QUADMC_PLUGIN_MESSAGE_SIZE] = {};
    if (p.table->init != nullptr &&
        p.table->init(block.get(), p.values.data(), &p.setup, message) != 0) {
      message[QUADMC_PLUGIN_MESSAGE_SIZE - 1] = '\0';
      throw std::runtime_error(std::string("plug-in ") + p.table->name +
                               ": init failed: " + message);
    }
    s.block = std::unique_ptr<std::max_align_t[], Finish>(block.release(),
                                                          Finish{p.table->finish});
    return s;
  }
  static void start(const Params&, State&, const PlantOut&) {}
  static void command(const Params& p, const State& s, const PlantOut& y, Output& out) {
    quadmc_observation ob;
    ob.t_s = static_cast<double>(s.k) * p.setup.dt_s;
    for (int i = 0; i < 3; ++i) {
      ob.position_m[i] = y.p[i];
      ob.velocity_m_s[i] = y.v[i];
      ob.rate_rad_s[i] = y.w[i];
      ob.ref_position_m[i] = y.ref.p[i];
      ob.ref_velocity_m_s[i] = y.ref.v[i];
      ob.ref_acceleration_m_s2[i] = y.ref.a[i];
      ob.ref_jerk_m_s3[i] = y.ref.j[i];
      ob.ref_snap_m_s4[i] = y.ref.s[i];
      for (int j = 0; j < 3; ++j) ob.rotation[3 * i + j] = y.R(i, j);
    }
    ob.ref_yaw_rad = y.ref.yaw;
    ob.ref_yaw_rate_rad_s = y.ref.yaw_rate;
    ob.ref_yaw_acc_rad_s2 = y.ref.yaw_acc;
    quadmc_command& c = out.raw;
    c.thrust_n = NAN;
    c.torque_nm[0] = c.torque_nm[1] = c.torque_nm[2] = NAN;
    c.attitude_error = NAN;
    c.gain[0] = c.gain[1] = c.gain[2] = NAN;
    c.message[0] = '\0';
    out.code = p.table->compute(s.block.get(), p.values.data(), &ob, &c);
    out.command = {c.thrust_n, Vec3<double>(c.torque_nm[0], c.torque_nm[1], c.torque_nm[2])};
  }
  /// A non-zero return fails the sample with status `error` and the plug-in's message.
  template <class F>
  static void singular(Output& out, F&& fail) {
    if (out.code == 0) return;
    out.raw.message[QUADMC_PLUGIN_MESSAGE_SIZE - 1] = '\0';
    fail(true, out.raw.message[0] != '\0' ? out.raw.message : "compute returned an error",
         Status::kError);
  }
  static void observe(const Params&, const State&, const PlantOut& y, const Output& out,
                      StepObservationT<double>& ob) {
    ob.yaw_error = y.yaw_error();
    ob.att_error = out.raw.attitude_error;
    ob.gain = Vec3<double>(out.raw.gain[0], out.raw.gain[1], out.raw.gain[2]);
    ob.nu_saturated = false;
  }
  static void update(const Params&, State& s, const PlantOut&, const Output&) { ++s.k; }
  static void declare(TraceSink<double>&, const Params&, Columns&) {}
  static void record(TraceSink<double>&, const Columns&, const Params&, const State&,
                     const PlantOut&, const Output&) {}
};

}  // namespace quadmc
