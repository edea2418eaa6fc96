// A linear RGB image of floats in [0, 1], row-major, row 0 at the top.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace beeview::render {

class Image {
 public:
  Image() = default;
  // width, height >= 0; pixels start as `fill` (black by default).
  Image(int width, int height, float fill = 0.0f);

  int width() const { return width_; }
  int height() const { return height_; }
  // Channel c (0 = R, 1 = G, 2 = B) of pixel (x, y); unchecked.
  float& at(int x, int y, int c) { return data_[(static_cast<std::size_t>(y) * width_ + x) * 3 + c]; }
  float at(int x, int y, int c) const {
    return data_[(static_cast<std::size_t>(y) * width_ + x) * 3 + c];
  }
  const std::vector<float>& data() const { return data_; }
  std::vector<float>& data() { return data_; }

 private:
  int width_ = 0, height_ = 0;
  std::vector<float> data_;
};

// 8-bit value of a channel: round(clamp(c, 0, 1) * 255); NaN maps to 0.
unsigned char to_byte(float c);

// Writes the image (8 bit per channel; format from the extension: .png, .jpg,
// .tif, .ppm, ...), atomically: PNG and JPEG through libpng and libjpeg-turbo,
// the rest through OpenImageIO (docs/architecture.md). Throws std::runtime_error
// naming the path on failure; an empty image is an error.
void write_image(const Image& image, const std::string& path);

// Writes the image's values as 32-bit floats, as they are (no clamping),
// with the channels named `channel_names` (3 names): OpenEXR (.exr) or TIFF
// (.tif, .tiff), through OpenImageIO; atomically. Throws InputError for
// another extension, std::runtime_error naming the path on failure.
void write_float_image(const Image& image, const std::string& path, const std::vector<std::string>& channel_names);
// True for the file names write_float_image takes (.exr, .tif, .tiff in any case).
bool is_float_image_path(const std::string& path);

// Reads an image file as 8-bit RGB (grey images give r = g = b; alpha is
// dropped); throws InputError for unreadable files and images over 100 MP.
Image read_image(const std::string& path);
// Width and height of an image file without decoding it; {0, 0} if it is not
// a readable image (used to check that a frame on disk is complete).
std::pair<int, int> image_size(const std::string& path);

// Writes the images as the pages (subimages) of one multi-page TIFF, atomically.
void write_multipage_tiff(const std::vector<std::string>& image_paths, const std::string& path);

// Checks before any work that `path` has an extension beeview can write
// (throws InputError(path, 0, "", ...) if not).
void check_image_path(const std::string& path);

}  // namespace beeview::render
