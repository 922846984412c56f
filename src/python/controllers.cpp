// Controller plug-ins from Python (docs/plugins.md): load_plugin (a shared object), and
// controllers written in Python, registered as plug-in tables (quadmc/study/plugins.hpp)
// so that they run wherever a plug-in runs:
//   register_cfunc      a numba @cfunc (any C function) with the ABI's compute (and
//                       init) signature: called directly, GIL released, on every thread;
//   register_controller a factory of Python objects with compute(obs, ref): one fresh
//                       object per run (its state), called with the GIL held per step.

#include "controllers.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <array>
#include <cstdio>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadmc/plugin.h"
#include "quadmc/study/parameters.hpp"
#include "quadmc/study/plugins.hpp"
#include "study/sha256.hpp"

namespace py = pybind11;

namespace quadmc {
namespace {

/// A table made from Python, with the storage its pointers point into (never moves:
/// kept in a deque for the process's life, as a shared object's table would be).
struct PythonTable {
  std::string name, description;
  std::deque<std::string> strings;
  std::vector<quadmc_param> params;
  quadmc_controller table{};
};

std::deque<PythonTable>& tables() {
  static std::deque<PythonTable> t;
  return t;
}

/// (name, default, min, max, unit, doc) tuples -> the table's params.
void fill_params(PythonTable& t, const std::vector<py::tuple>& params) {
  for (const py::tuple& p : params) {
    if (p.size() < 4)
      throw ConfigError("parameter " + py::repr(p).cast<std::string>() +
                        ": expected (name, default, min, max[, unit[, doc]])");
    quadmc_param q{};
    q.name = t.strings.emplace_back(p[0].cast<std::string>()).c_str();
    q.default_value = p[1].cast<double>();
    q.min_value = p[2].cast<double>();
    q.max_value = p[3].cast<double>();
    q.unit = t.strings.emplace_back(p.size() > 4 ? p[4].cast<std::string>() : "1").c_str();
    q.doc = t.strings.emplace_back(p.size() > 5 ? p[5].cast<std::string>() : "").c_str();
    t.params.push_back(q);
  }
}

PythonTable& new_table(const std::string& name, const std::string& description,
                       const std::vector<py::tuple>& params) {
  PythonTable& t = tables().emplace_back();
  t.name = name;
  t.description = description;
  fill_params(t, params);
  t.table.abi_version = QUADMC_PLUGIN_ABI_VERSION;
  t.table.name = t.name.c_str();
  t.table.description = t.description.c_str();
  t.table.param_count = static_cast<std::uint32_t>(t.params.size());
  t.table.params = t.params.empty() ? nullptr : t.params.data();
  return t;
}

py::dict describe(const PluginInfo& p) {
  py::dict d;
  d["name"] = p.name;
  d["path"] = p.path;
  d["sha256"] = p.sha256;
  d["abi"] = p.abi_version;
  d["description"] = p.description;
  return d;
}

// --- Python objects -----------------------------------------------------------------

/// Factories of the registered Python controllers, by slot: init has no context, so each
/// slot has an init of its own (kSlots controllers per process).
constexpr int kSlots = 16;
std::array<py::object*, kSlots> g_factories{};
std::array<std::size_t, kSlots> g_param_counts{};
int g_used = 0;

/// The registration of a label already registered, if any.
const PluginInfo* registered(const std::string& path) {
  for (const PluginInfo* p : registered_plugins())
    if (p->path == path) return p;
  return nullptr;
}

/// The run's object lives in the state block (a new reference; finish drops it).
struct ObjectState {
  PyObject* object;
};

std::string python_error(py::error_already_set& e) {
  std::string m = e.what();
  e.restore();
  PyErr_Clear();
  return m;
}

void copy_message(char* to, const std::string& m) {
  std::snprintf(to, QUADMC_PLUGIN_MESSAGE_SIZE, "%s", m.c_str());
}

template <int N>
int object_init(void* state, const double* params, const quadmc_setup* s, char* message) {
  const py::gil_scoped_acquire gil;
  try {
    py::array_t<double> k(static_cast<py::ssize_t>(g_param_counts[N]), params);
    py::dict setup;
    setup["mass_kg"] = s->mass_kg;
    setup["inertia_kgm2"] =
        py::array_t<double>(3, s->inertia_kgm2);
    setup["gravity_m_s2"] = s->gravity_m_s2;
    setup["dt_s"] = s->dt_s;
    py::object obj = (*g_factories[N])(setup, k);
    if (!py::hasattr(obj, "compute")) {
      copy_message(message, "the factory's object has no compute(obs, ref) method");
      return 1;
    }
    static_cast<ObjectState*>(state)->object = obj.release().ptr();
    return 0;
  } catch (py::error_already_set& e) {
    copy_message(message, python_error(e));
    return 1;
  }
}

void object_finish(void* state) {
  PyObject* o = static_cast<ObjectState*>(state)->object;
  if (o == nullptr) return;
  const py::gil_scoped_acquire gil;
  Py_DECREF(o);
}

int object_compute(void* state, const double*, const quadmc_observation* o,
                   quadmc_command* u) {
  const py::gil_scoped_acquire gil;
  try {
    py::handle obj(static_cast<ObjectState*>(state)->object);
    // obs: t, p (3), v (3), R_IB row-major (9), w (3); ref: p, v, a, j, s (3 each), yaw,
    // yaw rate, yaw acceleration (layout of quadmc_observation).
    py::array_t<double> obs(19, &o->t_s);
    py::array_t<double> ref(18, o->ref_position_m);
    const py::object r = obj.attr("compute")(obs, ref);
    const py::array_t<double, py::array::c_style | py::array::forcecast> c(r);
    if (c.size() != 4) {
      copy_message(u->message, "compute returned " + std::to_string(c.size()) +
                                   " values; expected 4 (thrust, torque x, y, z)");
      return 1;
    }
    u->thrust_n = c.at(0);
    for (int i = 0; i < 3; ++i) u->torque_nm[i] = c.at(i + 1);
    return 0;
  } catch (py::error_already_set& e) {
    copy_message(u->message, python_error(e));
    return 1;
  } catch (const std::exception& e) {
    copy_message(u->message, e.what());
    return 1;
  }
}

template <int... I>
constexpr std::array<int (*)(void*, const double*, const quadmc_setup*, char*), kSlots>
init_slots(std::integer_sequence<int, I...>) {
  return {&object_init<I>...};
}
constexpr auto kInits = init_slots(std::make_integer_sequence<int, kSlots>{});

}  // namespace

void bind_controllers(py::module_& m) {
  m.def(
      "load_plugin",
      [](const std::string& path) {
        return describe(load_plugin(path, "quadmc.load_plugin"));
      },
      py::arg("path"));
  m.def(
      "register_cfunc",
      [](const std::string& name, std::uintptr_t compute, std::uintptr_t init,
         std::size_t state_size, const std::vector<py::tuple>& params,
         const std::string& description, const std::string& identity) {
        if (compute == 0) throw ConfigError("register_cfunc: no compute address");
        const std::string path = "python:cfunc:" + name;
        if (const PluginInfo* p = registered(path)) return describe(*p);
        PythonTable& t = new_table(name, description, params);
        t.table.state_size = state_size;
        t.table.compute = reinterpret_cast<decltype(t.table.compute)>(compute);
        t.table.init = init == 0 ? nullptr : reinterpret_cast<decltype(t.table.init)>(init);
        return describe(register_plugin_table(&t.table, path,
                                              sha256_hex(identity.data(), identity.size()),
                                              "'" + path + "' (quadmc.register_cfunc)"));
      },
      py::arg("name"), py::arg("compute"), py::arg("init"), py::arg("state_size"),
      py::arg("params"), py::arg("description"), py::arg("identity"));
  m.def(
      "register_controller",
      [](const std::string& name, py::object factory, const std::vector<py::tuple>& params,
         const std::string& description, const std::string& identity) {
        static std::mutex mu;
        const std::lock_guard<std::mutex> lock(mu);
        const std::string path = "python:object:" + name;
        if (const PluginInfo* p = registered(path)) return describe(*p);
        if (g_used >= kSlots)
          throw ConfigError("register_controller: at most " + std::to_string(kSlots) +
                            " Python controllers per process");
        PythonTable& t = new_table(name, description, params);
        t.table.state_size = sizeof(ObjectState);
        t.table.init = kInits[static_cast<std::size_t>(g_used)];
        t.table.compute = &object_compute;
        t.table.finish = &object_finish;
        g_param_counts[static_cast<std::size_t>(g_used)] = params.size();
        const PluginInfo& info = register_plugin_table(
            &t.table, path, sha256_hex(identity.data(), identity.size()),
            "'" + path + "' (quadmc.register_controller)");
        g_factories[static_cast<std::size_t>(g_used++)] = new py::object(factory);
        return describe(info);
      },
      py::arg("name"), py::arg("factory"), py::arg("params"), py::arg("description"),
      py::arg("identity"));
}

}  // namespace quadmc
