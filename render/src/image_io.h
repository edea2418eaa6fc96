// Reading and writing image files, by format: PNG through libpng
// (png_file.h), JPEG through libjpeg-turbo (jpeg_file.h), everything else
// through the OpenImageIO plugin (image_plugin.h). The one place that chooses
// between them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "png_file.h"

namespace beeview::render::detail {

// Reads an image as 8-bit grey (channels 1) or RGB (channels 3): alpha and
// further channels are dropped. Throws InputError(path, 0, "", ...) with
// "cannot read <what>: ..." or "cannot decode <what>: ..."; more than
// max_pixels pixels is an error too.
Pixels read_pixels(const std::string& path, const std::string& what, double max_pixels);

// read_pixels for an image file's bytes held in memory (an image embedded in
// a glTF file). PNG and JPEG are decoded from memory (fmemopen: libpng and
// libjpeg read a stream); other formats go through the OpenImageIO plugin,
// which reads files only, by way of a temporary file that is removed again.
// `label` names the image in errors: InputError(label, 0, "", ...).
Pixels read_pixels_from_memory(const std::uint8_t* bytes, std::size_t size, const std::string& label,
                               const std::string& what, double max_pixels);

// The pixels as 8-bit RGB: grey spread to r = g = b.
std::vector<std::uint8_t> rgb_bytes(const Pixels& pixels);

// Width and height without decoding; {0, 0} if the file is not a readable image.
std::pair<int, int> pixel_size(const std::string& path);

// The float format of the file name: "exr", "tif" or "tiff" for those
// extensions in any case (lower-cased), else "".
std::string float_format(const std::string& path);
// True if an image can be written with this file name's extension.
bool can_write_image(const std::string& path);

// Writes 8-bit RGB to `tmp_path` in the format of `path`'s extension (the
// caller renames it into place). Throws std::runtime_error naming `path`.
void write_pixels(const std::string& tmp_path, const std::string& path, int width, int height,
                  const std::uint8_t* rgb);

}  // namespace beeview::render::detail
