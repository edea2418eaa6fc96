// PNG files through libpng, for the renderer's images and textures.
//
// Why not OpenImageIO, which reads and writes every other format here
// (image_plugin.h): Debian's OpenImageIO links 261 shared libraries, and
// loading them costs 0.33 s of every process start (1.2 s under ASan), 73 % of
// a fast render on the demo scene. PNG and JPEG (jpeg_file.h) are the default
// output and the formats of the demo's and most field textures, so they go
// through libpng and libjpeg-turbo (three libraries), and OpenImageIO is
// loaded only for the rest (image_io.h, docs/architecture.md).
//
// Pixels are read as stored: no gamma, ICC or alpha conversion. Palette and
// low-bit-depth images are expanded to 8 bits, 16-bit samples are scaled to 8
// bits (round(v * 255 / 65535)); alpha is kept (image_io.h drops it).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace beeview::render::detail {

// 8-bit pixels of an image file.
struct Pixels {
  int width = 0, height = 0;
  int channels = 0;  // 1 grey, 2 grey + alpha, 3 RGB, 4 RGB + alpha
  std::vector<std::uint8_t> bytes;  // row-major from the top row, `channels` per pixel
};

// Reads a PNG file. Throws InputError(path, 0, "", what + ": " + libpng's
// reason) if it cannot be read or decoded, or has more than max_pixels pixels.
Pixels read_png(const std::string& path, const std::string& what, double max_pixels);

// read_png from an open stream (e.g. fmemopen over bytes in memory), read
// from its current position; `path` names it in errors.
Pixels read_png_stream(std::FILE* fp, const std::string& path, const std::string& what, double max_pixels);

// Width and height from the PNG header; {0, 0} if the file is not a readable PNG.
std::pair<int, int> png_size(const std::string& path);

// Writes 8-bit RGB pixels (width * height * 3 bytes, top row first) as a PNG
// file at `path` (not atomically: the caller writes to a temporary). zlib level
// 6 with the default strategy, libpng's adaptive row filters and an oFFs chunk
// of (0, 0) pixels: the bytes OpenImageIO 2.4 wrote for the same pixels. Throws std::runtime_error
// naming `shown_path`.
void write_png(const std::string& path, const std::string& shown_path, int width, int height,
               const std::uint8_t* rgb);

}  // namespace beeview::render::detail
