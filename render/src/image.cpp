#include "beeview/render/image.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "beeview/core/atomic_file.h"
#include "beeview/core/input_error.h"
#include "image_io.h"
#include "image_plugin.h"

namespace beeview::render {

Image::Image(int width, int height, float fill)
    : width_(width), height_(height),
      data_(static_cast<std::size_t>(std::max(0, width)) * std::max(0, height) * 3, fill) {
  if (width < 0 || height < 0) throw std::invalid_argument("Image: negative size");
}

unsigned char to_byte(float c) {
  if (!(c > 0)) return 0;  // also NaN
  if (c >= 1) return 255;
  return static_cast<unsigned char>(std::lround(c * 255.0f));
}

Image read_image(const std::string& path) {
  // Grey images are spread to r = g = b; alpha is dropped.
  const detail::Pixels px = detail::read_pixels(path, "image", 1e8);
  const std::vector<std::uint8_t> rgb = detail::rgb_bytes(px);
  Image img(px.width, px.height);
  for (std::size_t i = 0; i < img.data().size(); ++i) img.data()[i] = rgb[i] / 255.0f;
  return img;
}

std::pair<int, int> image_size(const std::string& path) { return detail::pixel_size(path); }

void write_multipage_tiff(const std::vector<std::string>& paths, const std::string& path) {
  if (paths.empty()) throw std::runtime_error(path + ": no pages to write");
  const detail::ImagePlugin& oiio = detail::image_plugin(path);
  write_via_temporary(path, [&](const std::string& tmp) {
    const std::string why = oiio.write_tiff_pages(
        tmp, static_cast<int>(paths.size()),
        [&](int i, int* w, int* h, std::vector<std::uint8_t>* rgb) -> std::string {
          try {
            const detail::Pixels px = detail::read_pixels(paths[i], "frame", 1e8);
            *w = px.width;
            *h = px.height;
            *rgb = detail::rgb_bytes(px);
            return {};
          } catch (const std::exception& e) {
            return e.what();
          }
        });
    if (!why.empty()) throw std::runtime_error(path + ": " + why);
  });
}

void check_image_path(const std::string& path) {
  if (!detail::can_write_image(path))
    throw InputError(path, 0, "", "no image writer for this file name (use .png, .jpg, .tif, .exr, .ppm, ...)");
}

bool is_float_image_path(const std::string& path) { return !detail::float_format(path).empty(); }

void write_float_image(const Image& image, const std::string& path, const std::vector<std::string>& channel_names) {
  const std::string ext = detail::float_format(path);
  if (ext.empty()) throw InputError(path, 0, "", "float images are written as OpenEXR (.exr) or TIFF (.tif, .tiff)");
  if (image.width() <= 0 || image.height() <= 0) throw std::runtime_error(path + ": cannot write an empty image");
  if (channel_names.size() != 3) throw std::invalid_argument("write_float_image: 3 channel names expected");
  write_via_temporary(path, [&](const std::string& tmp) {
    const std::string why =
        detail::image_plugin(path).write_float(tmp, ext, image.width(), image.height(), channel_names, image.data().data());
    if (!why.empty()) throw std::runtime_error(path + ": " + why);
  });
}

void write_image(const Image& image, const std::string& path) {
  if (image.width() <= 0 || image.height() <= 0)
    throw std::runtime_error(path + ": cannot write an empty image");
  std::vector<unsigned char> bytes(image.data().size());
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = to_byte(image.data()[i]);
  write_via_temporary(path, [&](const std::string& tmp) {
    detail::write_pixels(tmp, path, image.width(), image.height(), bytes.data());
  });
}

}  // namespace beeview::render
