// Registered controller plug-ins (quadmc/sim/plugin.hpp): their descriptions, their
// parameters' place in Scenario, and the closed loop under a plug-in's controller (one
// instantiation of the scalar engine for every plug-in; the entry's context selects it).

#include "quadmc/sim/plugin.hpp"

#include <cmath>
#include <deque>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "closed_loop.hpp"
#include "controllers/plugin.hpp"
#include "plants/quadrotor.hpp"
#include "quadmc/sim/scenario.hpp"
#include "variant_entry.hpp"

namespace quadmc {

namespace {

std::mutex& plugins_mutex() {
  static std::mutex m;
  return m;
}
/// A deque: registered descriptions never move (the entries keep pointers to them).
std::deque<PluginInfo>& plugins() {
  static std::deque<PluginInfo> p;
  return p;
}

/// The loop's cold parts as functions of their own (as the variant units').
struct PluginOutline {
  template <class F>
  [[gnu::noinline]] static void call(const F& f) {
    f();
  }
};

QUADMC_FLATTEN void run_plugin(const void* context, const Scenario& sc, Trace* trace,
                               SimulationResult& out) {
  Lanes<double> in(sc, trace, out);
  in.context = context;
  run_closed_loop<QuadrotorPlant, PluginController, double, PluginOutline>(in);
}

}  // namespace

const PluginInfo& register_plugin(PluginInfo info) {
  const std::lock_guard<std::mutex> lock(plugins_mutex());
  std::size_t offset = 0;
  for (const PluginInfo& p : plugins()) offset += p.params.size();
  info.param_offset = offset;
  PluginInfo& stored = plugins().emplace_back(std::move(info));
  VariantEntry e = make_variant_entry<QuadrotorPlant, PluginController>(nullptr, {});
  e.name = stored.name;
  e.run_with = &run_plugin;
  e.context = &stored;
  try {
    register_variant(e);
  } catch (...) {
    plugins().pop_back();
    throw;
  }
  return stored;
}

std::vector<const PluginInfo*> registered_plugins() {
  const std::lock_guard<std::mutex> lock(plugins_mutex());
  std::vector<const PluginInfo*> out;
  for (const PluginInfo& p : plugins()) out.push_back(&p);
  return out;
}

std::vector<double> plugin_param_defaults() {
  const std::lock_guard<std::mutex> lock(plugins_mutex());
  std::vector<double> v;
  for (const PluginInfo& p : plugins())
    for (const PluginParam& q : p.params) v.push_back(q.default_value);
  return v;
}

double plugin_param(const Scenario& sc, std::size_t i) {
  if (i < sc.plugin_params.size()) return sc.plugin_params[i];
  return plugin_param_defaults().at(i);
}

void validate_plugin_params(const Scenario& sc) {
  for (const PluginInfo* p : registered_plugins()) {
    for (std::size_t i = 0; i < p->params.size(); ++i) {
      const PluginParam& q = p->params[i];
      const double v = plugin_param(sc, p->param_offset + i);
      if (std::isfinite(v) && v >= q.min_value && v <= q.max_value) continue;
      std::ostringstream os;
      os.precision(17);
      os << "gains." << p->name << "." << q.name << " = " << v
         << " violates the declared range [" << q.min_value << ", " << q.max_value
         << "] of plug-in " << p->path;
      throw std::invalid_argument(os.str());
    }
  }
}

}  // namespace quadmc
