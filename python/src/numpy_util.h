// Conversions between numpy / Python values and the C++ types, with errors
// that name the argument (ValueError / TypeError through pybind11).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "beeview/render/image.h"
#include "beeview/render/texture.h"

namespace beeview::python {
namespace py = pybind11;

// Three finite numbers from any sequence or array (ValueError naming `name`).
Eigen::Vector3d vec3_arg(const py::handle& value, const char* name);
// A finite number (ValueError naming `name` for NaN / inf).
double finite_arg(double value, const char* name);
// A new float64 array of shape (3,).
py::array_t<double> to_numpy(const Eigen::Vector3d& v);

// Moves `values` into a numpy array of `shape` (C order) without copying:
// the array owns the vector.
template <class T>
py::array_t<T> adopt(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(values));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, owned->data(), owner);
}
// The colours as an (N, 3) float32 array that owns them (no copy).
py::array_t<float> adopt_colours(std::vector<render::Rgb>&& colours);
// Image -> (H, W, 3) float32 (no copy) or uint8 (the bytes write_image writes).
py::array_t<float> image_float32(render::Image&& image);
py::array_t<std::uint8_t> image_uint8(const render::Image& image);
// (H, W, 3) uint8 or float array in [0, 1] -> Image (ValueError on a wrong shape).
render::Image image_from_array(const py::array& array);

// An (N, 2) float64 array of (azimuth_deg, elevation_deg) rows -> pairs.
std::vector<std::array<double, 2>> pairs_arg(const py::handle& value, const char* name);

// Marks an array read-only (arrays a renderer hands out more than once).
template <class A>
A read_only(A array) {
  array.attr("setflags")(py::arg("write") = false);
  return array;
}

}  // namespace beeview::python
