// beeview._core: the compiled part of the beeview Python package.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdio>
#include <string>

#include "beeview/core/input_error.h"
#include "beeview/render/demo_scene.h"
#include "beeview/render/image.h"
#include "bindings.h"
#include "beeview/session/demo_cache.h"
#include "numpy_util.h"

namespace beeview::python {

std::string demo_triangles_range() {
  return "must be in [" + std::to_string(render::kMinDemoTriangles) + ", " + std::to_string(render::kMaxDemoTriangles) + "]";
}

session::MessageSink stderr_messages() {
  return [](const std::string& line) { std::fprintf(stderr, "beeview: %s\n", line.c_str()); };
}


PYBIND11_MODULE(_core, m) {
  m.doc() = "beeview: see through an insect's compound eyes (C++ core)";
  m.attr("__version__") = BEEVIEW_VERSION;
  // The demo terrain's size: the default and the accepted range (render/demo_scene.h).
  m.attr("DEFAULT_DEMO_TRIANGLES") = render::kDefaultDemoTriangles;
  m.attr("MIN_DEMO_TRIANGLES") = render::kMinDemoTriangles;
  m.attr("MAX_DEMO_TRIANGLES") = render::kMaxDemoTriangles;

  // Bad input -> beeview.InputError (a ValueError) with the C++ message and
  // its parts (file, line, field, reason) as attributes.
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object err = py::handle(input_error.ptr())(e.what());
      err.attr("file") = e.file();
      err.attr("line") = e.line();
      err.attr("field") = e.field();
      err.attr("reason") = e.reason();
      PyErr_SetObject(input_error.ptr(), err.ptr());
    }
  });

  bind_renderer(m);
  py::module_ eye = m.def_submodule("eye", "the eye model: zone routine, species, borders");
  bind_eye(eye);
  py::module_ geo = m.def_submodule("geo", "georeferencing: WGS84, UTM, radar");
  bind_geo(geo);
  py::module_ season = m.def_submodule("season", "seasons: many flights, sharded (docs/seasons.md)");
  bind_season(season);

  m.def(
      "demo_scene",
      [](long triangles) {
        if (triangles < render::kMinDemoTriangles || triangles > render::kMaxDemoTriangles)
          throw py::value_error("triangles: " + demo_triangles_range());
        py::gil_scoped_release nogil;
        return session::ensure_demo_scene(triangles, stderr_messages());
      },
      py::arg("triangles") = render::kDefaultDemoTriangles,
      "path of the cached demo terrain's OBJ (georeferenced), generated on first use (progress on stderr)");
  m.def(
      "read_image",
      [](const std::string& path) {
        render::Image image;
        {
          py::gil_scoped_release nogil;
          image = render::read_image(path);
        }
        return image_uint8(image);
      },
      py::arg("path"), "an 8-bit RGB image file as a (H, W, 3) uint8 array");
  m.def(
      "write_image",
      [](const py::array& array, const std::string& path) {
        render::check_image_path(path);
        const render::Image image = image_from_array(array);
        py::gil_scoped_release nogil;
        render::write_image(image, path);
      },
      py::arg("image"), py::arg("path"),
      "writes a (H, W, 3) uint8 or float [0, 1] array as an 8-bit image (format from the extension), atomically");
}

}  // namespace beeview::python
