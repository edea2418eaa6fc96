// JPEG files through libjpeg-turbo, for the renderer's textures and images
// (the demo scene's ground is a JPEG; so are most orthophotos). For why not
// OpenImageIO, see png_file.h.
//
// Decoding uses libjpeg's defaults (integer DCT, fancy upsampling), as
// OpenImageIO does, so the pixels are the same. Grey JPEGs give one channel;
// CMYK and other colour spaces are left to the OpenImageIO plugin.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>

#include "png_file.h"

namespace beeview::render::detail {

// Reads a grey or colour (YCbCr, RGB) JPEG as 1 or 3 channels; returns false,
// reading nothing, for other colour spaces (CMYK, YCCK). Throws
// InputError(path, 0, "", ...) like read_png.
bool read_jpeg(const std::string& path, const std::string& what, double max_pixels, Pixels* out);

// read_jpeg from an open stream, from its current position; `path` names it in errors.
bool read_jpeg_stream(std::FILE* fp, const std::string& path, const std::string& what, double max_pixels,
                      Pixels* out);

// Width and height from the JPEG header; {0, 0} if not a readable JPEG.
std::pair<int, int> jpeg_size(const std::string& path);

// Writes 8-bit RGB as a baseline JPEG of quality 98 (OpenImageIO's default),
// 4:2:0, at `path` (not atomically). Throws std::runtime_error naming `shown_path`.
void write_jpeg(const std::string& path, const std::string& shown_path, int width, int height,
                const std::uint8_t* rgb);

}  // namespace beeview::render::detail
