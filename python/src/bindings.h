// The parts of the _core module (one file each).
#pragma once

#include <pybind11/pybind11.h>

#include <string>

#include "beeview/session/messages.h"

namespace beeview::python {
namespace py = pybind11;

void bind_renderer(py::module_& m);
void bind_eye(py::module_& m);  // the beeview.eye functions, in submodule m
void bind_geo(py::module_& m);  // the beeview.geo functions, in submodule m
void bind_season(py::module_& m);  // beeview.season: shards of a season, in submodule m

// The session library's messages (the demo scene's generation) on stderr as
// "beeview: LINE", where a Python user sees them in the terminal or notebook log.
session::MessageSink stderr_messages();
// "must be in [10000, 50000000]": the demo terrain's accepted sizes, for messages.
std::string demo_triangles_range();

}  // namespace beeview::python
