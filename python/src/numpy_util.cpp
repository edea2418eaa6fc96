#include "numpy_util.h"

#include <cmath>
#include <stdexcept>

namespace beeview::python {

Eigen::Vector3d vec3_arg(const py::handle& value, const char* name) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  } catch (const py::error_already_set&) {
    a = {};
  }
  if (!a || a.size() != 3 || a.ndim() != 1)
    throw py::value_error(std::string(name) + ": expects three numbers x, y, z");
  const double* d = a.data();
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(d[i])) throw py::value_error(std::string(name) + ": must be three finite numbers");
  return {d[0], d[1], d[2]};
}

double finite_arg(double value, const char* name) {
  if (!std::isfinite(value)) throw py::value_error(std::string(name) + ": must be a finite number");
  return value;
}

py::array_t<double> to_numpy(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  for (int i = 0; i < 3; ++i) a.mutable_data()[i] = v[i];
  return a;
}

py::array_t<float> adopt_colours(std::vector<render::Rgb>&& colours) {
  static_assert(sizeof(render::Rgb) == 3 * sizeof(float), "Rgb must be three packed floats");
  auto* owned = new std::vector<render::Rgb>(std::move(colours));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<render::Rgb>*>(p); });
  return py::array_t<float>({static_cast<py::ssize_t>(owned->size()), py::ssize_t{3}},
                            reinterpret_cast<const float*>(owned->data()), owner);
}

py::array_t<float> image_float32(render::Image&& image) {
  const py::ssize_t h = image.height(), w = image.width();
  return adopt(std::move(image.data()), {h, w, 3});
}

py::array_t<std::uint8_t> image_uint8(const render::Image& image) {
  py::array_t<std::uint8_t> out({static_cast<py::ssize_t>(image.height()), static_cast<py::ssize_t>(image.width()), py::ssize_t{3}});
  std::uint8_t* dst = out.mutable_data();
  const std::vector<float>& src = image.data();
  for (std::size_t i = 0; i < src.size(); ++i) dst[i] = render::to_byte(src[i]);
  return out;
}

render::Image image_from_array(const py::array& array) {
  if (array.ndim() != 3 || array.shape(2) != 3)
    throw py::value_error("image: expects an array of shape (height, width, 3)");
  if (static_cast<double>(array.shape(0)) * static_cast<double>(array.shape(1)) > 1e8)
    throw py::value_error("image: larger than 100 megapixels");
  const int h = static_cast<int>(array.shape(0)), w = static_cast<int>(array.shape(1));
  render::Image image(w, h);
  std::vector<float>& dst = image.data();
  if (array.dtype().is(py::dtype::of<std::uint8_t>())) {
    auto a = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(array);
    for (std::size_t i = 0; i < dst.size(); ++i) dst[i] = a.data()[i] / 255.0f;
  } else if (array.dtype().kind() == 'f') {
    auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(array);
    for (std::size_t i = 0; i < dst.size(); ++i) {
      const float c = a.data()[i];
      if (!std::isfinite(c)) throw py::value_error("image: contains NaN or infinity");
      dst[i] = c;
    }
  } else {
    throw py::value_error("image: dtype must be uint8 or float (values in [0, 1])");
  }
  return image;
}

std::vector<std::array<double, 2>> pairs_arg(const py::handle& value, const char* name) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  } catch (const py::error_already_set&) {
    a = {};
  }
  if (!a || a.ndim() != 2 || a.shape(1) != 2)
    throw py::value_error(std::string(name) + ": expects an array of shape (N, 2): azimuth_deg, elevation_deg");
  std::vector<std::array<double, 2>> out(static_cast<std::size_t>(a.shape(0)));
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = {a.data()[2 * i], a.data()[2 * i + 1]};
    if (!std::isfinite(out[i][0]) || !std::isfinite(out[i][1]))
      throw py::value_error(std::string(name) + ": row " + std::to_string(i) + " is not finite");
  }
  return out;
}

}  // namespace beeview::python
