#include "image_io.h"

#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "beeview/core/input_error.h"
#include "image_plugin.h"
#include "jpeg_file.h"

namespace beeview::render::detail {
namespace {

// What the file's first bytes say it is: libpng and libjpeg take their own
// formats whatever the name; anything else (and a file that cannot be opened)
// goes to the plugin, whose readers try every format.
enum class Kind { Png, Jpeg, Other };
Kind kind_of(const std::string& path) {
  unsigned char head[8] = {};
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return is_png_path(path) ? Kind::Png : is_jpeg_path(path) ? Kind::Jpeg : Kind::Other;  // their messages
  const std::size_t n = std::fread(head, 1, sizeof head, f);
  std::fclose(f);
  static const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (n == 8 && std::memcmp(head, png, 8) == 0) return Kind::Png;
  if (n >= 3 && head[0] == 0xFF && head[1] == 0xD8 && head[2] == 0xFF) return Kind::Jpeg;
  return Kind::Other;
}

std::string extension_of(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  return path.substr(dot + 1);
}

}  // namespace

Pixels read_pixels(const std::string& path, const std::string& what, double max_pixels) {
  const Kind kind = kind_of(path);
  if (kind == Kind::Png) return read_png(path, what, max_pixels);
  if (Pixels px; kind == Kind::Jpeg && read_jpeg(path, what, max_pixels, &px)) return px;
  const ImagePlugin& oiio = image_plugin(path);
  Pixels raw;
  const std::string why = oiio.read(path, max_pixels, &raw.width, &raw.height, &raw.channels, &raw.bytes);
  if (why.empty() && (raw.width < 1 || raw.height < 1)) throw InputError(path, 0, "", "cannot read " + what);
  if (why == "no pixels") throw InputError(path, 0, "", what + " has no pixels");
  if (why == "too large") throw InputError(path, 0, "", what + " too large");
  if (const std::string tag = "cannot decode: "; why.rfind(tag, 0) == 0)
    throw InputError(path, 0, "", "cannot decode " + what + ": " + why.substr(tag.size()));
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
  const Kind kind = kind_of(path);
  if (kind == Kind::Png) return png_size(path);
  if (kind == Kind::Jpeg) return jpeg_size(path);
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
