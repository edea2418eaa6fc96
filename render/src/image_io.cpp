#include "image_io.h"

#include <stdlib.h>
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "beeview/core/input_error.h"
#include "image_plugin.h"
#include "jpeg_file.h"

namespace beeview::render::detail {
namespace {

// The file name's extension without the dot ("" if none: "dir.png/file" has none).
std::string extension_of(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  return path.substr(dot + 1);
}

// The formats libpng and libjpeg-turbo write, by extension (any case).
enum class Kind { Png, Jpeg, Other };
Kind kind_of_name(const std::string& path) {
  std::string ext = extension_of(path);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == "png" ? Kind::Png : (ext == "jpg" || ext == "jpeg") ? Kind::Jpeg : Kind::Other;
}

// Grey + alpha and RGB + alpha: the colour channels, as stored.
Pixels without_alpha(Pixels px) {
  const int keep = px.channels >= 3 ? 3 : 1;
  if (keep == px.channels) return px;
  const std::size_t n = static_cast<std::size_t>(px.width) * px.height;
  std::vector<std::uint8_t> bytes(n * keep);
  for (std::size_t p = 0; p < n; ++p)
    for (int c = 0; c < keep; ++c) bytes[p * keep + c] = px.bytes[p * px.channels + c];
  px.bytes = std::move(bytes);
  px.channels = keep;
  return px;
}

// What the file's first bytes say it is: libpng and libjpeg take their own
// formats whatever the name; anything else (and a file that cannot be opened)
// goes to the plugin, whose readers try every format.
Kind kind_of(const std::string& path) {
  unsigned char head[8] = {};
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return kind_of_name(path);  // their messages
  const std::size_t n = std::fread(head, 1, sizeof head, f);
  std::fclose(f);
  static const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (n == 8 && std::memcmp(head, png, 8) == 0) return Kind::Png;
  if (n >= 3 && head[0] == 0xFF && head[1] == 0xD8 && head[2] == 0xFF) return Kind::Jpeg;
  return Kind::Other;
}

}  // namespace

Pixels read_pixels(const std::string& path, const std::string& what, double max_pixels) {
  const Kind kind = kind_of(path);
  if (kind == Kind::Png) return without_alpha(read_png(path, what, max_pixels));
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
  return without_alpha(std::move(raw));
}

Pixels read_pixels_from_memory(const std::uint8_t* bytes, std::size_t size, const std::string& label,
                               const std::string& what, double max_pixels) {
  if (size == 0) throw InputError(label, 0, "", "cannot read " + what + ": no bytes");
  static const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  const bool is_png = size >= 8 && std::memcmp(bytes, png, 8) == 0;
  const bool is_jpeg = size >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF;
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  if (is_png || is_jpeg) {
    // fmemopen only reads the buffer (mode "rb").
    std::unique_ptr<std::FILE, Closer> fp(fmemopen(const_cast<std::uint8_t*>(bytes), size, "rb"));
    if (!fp) throw std::runtime_error(label + ": fmemopen failed");
    if (is_png) return without_alpha(read_png_stream(fp.get(), label, what, max_pixels));
    if (Pixels px; read_jpeg_stream(fp.get(), label, what, max_pixels, &px)) return px;
  }
  // Other formats (and CMYK JPEGs): OpenImageIO reads files, so a private temporary one.
  std::string tmp = (std::filesystem::temp_directory_path() / "beeview-image-XXXXXX").string();
  const int fd = mkstemp(tmp.data());
  if (fd < 0) throw std::runtime_error(label + ": cannot create a temporary file for the image");
  struct Remove {
    std::string path;
    ~Remove() { std::remove(path.c_str()); }
  } remove{tmp};
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, bytes + done, size - done);
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  if (done != size) throw std::runtime_error(label + ": cannot write a temporary file for the image");
  try {
    return read_pixels(tmp, what, max_pixels);
  } catch (const InputError& e) {
    throw InputError(label, 0, "", e.reason());  // named after the image, not the temporary file
  }
}

std::vector<std::uint8_t> rgb_bytes(const Pixels& px) {
  if (px.channels == 3) return px.bytes;
  std::vector<std::uint8_t> rgb(px.bytes.size() * 3);
  for (std::size_t k = 0; k < rgb.size(); ++k) rgb[k] = px.bytes[k / 3];
  return rgb;
}

std::pair<int, int> pixel_size(const std::string& path) {
  const Kind kind = kind_of(path);
  if (kind == Kind::Png) return png_size(path);
  if (kind == Kind::Jpeg) return jpeg_size(path);
  return image_plugin(path).size(path);
}

std::string float_format(const std::string& path) {
  std::string ext = extension_of(path);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == "exr" || ext == "tif" || ext == "tiff" ? ext : std::string();
}

bool can_write_image(const std::string& path) {
  if (kind_of_name(path) != Kind::Other) return true;
  const std::string ext = extension_of(path);
  return !ext.empty() && image_plugin(path).can_write(ext);
}

void write_pixels(const std::string& tmp_path, const std::string& path, int width, int height,
                  const std::uint8_t* rgb) {
  const Kind kind = kind_of_name(path);
  if (kind == Kind::Png) return write_png(tmp_path, path, width, height, rgb);
  if (kind == Kind::Jpeg) return write_jpeg(tmp_path, path, width, height, rgb);
  const std::string why = image_plugin(path).write(tmp_path, extension_of(path), width, height, rgb);
  if (!why.empty()) throw std::runtime_error(path + ": " + why);
}

}  // namespace beeview::render::detail
