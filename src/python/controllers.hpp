#pragma once
// Controller plug-ins from Python (src/python/controllers.cpp): load_plugin,
// register_cfunc and register_controller of the _quadmc module.

#include <pybind11/pybind11.h>

namespace quadmc {
void bind_controllers(pybind11::module_& m);
}  // namespace quadmc
