// The parts of the _core module (one file each).
#pragma once

#include <pybind11/pybind11.h>

namespace beeview::python {
namespace py = pybind11;

void bind_renderer(py::module_& m);
void bind_eye(py::module_& m);  // the beeview.eye functions, in submodule m
void bind_geo(py::module_& m);  // the beeview.geo functions, in submodule m
void bind_season(py::module_& m);  // beeview.season: shards of a season, in submodule m

}  // namespace beeview::python
