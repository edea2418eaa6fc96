#include "image_io.h"

#include <stdexcept>

#include "beeview/core/input_error.h"
#include "image_plugin.h"
#include "jpeg_file.h"

namespace beeview::render::detail {
namespace {

std::string extension_of(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  return path.substr(dot + 1);
}

}  // namespace

Pixels read_pixels(const std::string& path, const std::string& what, double max_pixels) {
  if (is_png_path(path)) return read_png(path, what, max_pixels);
  if (Pixels px; is_jpeg_path(path) && read_jpeg(path, what, max_pixels, &px)) return px;
  const ImagePlugin& oiio = image_plugin(path);
  Pixels raw;
  const std::string why = oiio.read(path, max_pixels, &raw.width, &raw.height, &raw.channels, &raw.bytes);
  if (why == "no pixels") throw InputError(path, 0, "", what + " has no pixels");
  if (why == "too large") throw InputError(path, 0, "", what + " too large");
  if (!why.empty()) throw InputError(path, 0, "", "cannot read " + what + ": " + why);
  // Grey + alpha and RGB + alpha: the colour channels, as stored.
  Pixels out;
  out.width = raw.width;
  out.height = raw.height;
  out.channels = raw.channels >= 3 ? 3 : 1;
  if (out.channels == raw.channels) return raw;
  const std::size_t n = static_cast<std::size_t>(raw.width) * raw.height;
  out.bytes.resize(n * out.channels);
  for (std::size_t p = 0; p < n; ++p)
    for (int c = 0; c < out.channels; ++c) out.bytes[p * out.channels + c] = raw.bytes[p * raw.channels + c];
  return out;
}

std::pair<int, int> pixel_size(const std::string& path) {
  if (is_png_path(path)) return png_size(path);
  if (is_jpeg_path(path)) return jpeg_size(path);
  return image_plugin(path).size(path);
}

bool can_write_image(const std::string& path) {
  if (is_png_path(path) || is_jpeg_path(path)) return true;
  const std::string ext = extension_of(path);
  return !ext.empty() && image_plugin(path).can_write(ext);
}

void write_pixels(const std::string& tmp_path, const std::string& path, int width, int height,
                  const std::uint8_t* rgb) {
  if (is_png_path(path)) return write_png(tmp_path, path, width, height, rgb);
  if (is_jpeg_path(path)) return write_jpeg(tmp_path, path, width, height, rgb);
  const std::string why = image_plugin(path).write(tmp_path, extension_of(path), width, height, rgb);
  if (!why.empty()) throw std::runtime_error(path + ": " + why);
}

}  // namespace beeview::render::detail
