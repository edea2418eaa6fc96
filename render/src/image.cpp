#include "beeview/render/image.h"

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <stdexcept>

#include "beeview/core/atomic_file.h"
#include "beeview/core/input_error.h"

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
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path, 0, "", "cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec spec = in->spec();
  if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1)
    throw InputError(path, 0, "", "image has no pixels");
  if (static_cast<double>(spec.width) * spec.height > 1e8) throw InputError(path, 0, "", "image larger than 100 megapixels");
  // Grey (and grey + alpha) images are spread to r = g = b; alpha is dropped.
  const int channels = spec.nchannels >= 3 ? 3 : 1;
  std::vector<unsigned char> px(static_cast<std::size_t>(spec.width) * spec.height * channels);
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, px.data()))
    throw InputError(path, 0, "", "cannot decode image: " + in->geterror());
  Image img(spec.width, spec.height);
  for (std::size_t i = 0; i < img.data().size(); ++i) img.data()[i] = px[channels == 3 ? i : i / 3] / 255.0f;
  return img;
}

std::pair<int, int> image_size(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    OIIO::geterror();  // clear
    return {0, 0};
  }
  return {in->spec().width, in->spec().height};
}

void write_multipage_tiff(const std::vector<std::string>& paths, const std::string& path) {
  if (paths.empty()) throw std::runtime_error(path + ": no pages to write");
  write_via_temporary(path, [&](const std::string& tmp) {
    auto out = OIIO::ImageOutput::create("tif");
    if (!out || !out->supports("multiimage")) throw std::runtime_error(path + ": no multi-page TIFF writer");
    for (std::size_t i = 0; i < paths.size(); ++i) {
      auto in = OIIO::ImageInput::open(paths[i]);
      if (!in) throw std::runtime_error(paths[i] + ": cannot read frame: " + OIIO::geterror());
      OIIO::ImageSpec spec(in->spec().width, in->spec().height, 3, OIIO::TypeDesc::UINT8);
      std::vector<unsigned char> px(static_cast<std::size_t>(spec.width) * spec.height * 3);
      if (!in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data()))
        throw std::runtime_error(paths[i] + ": cannot decode frame");
      spec.attribute("compression", "zip");
      const auto mode = i == 0 ? OIIO::ImageOutput::Create : OIIO::ImageOutput::AppendSubimage;
      if (!out->open(tmp, spec, mode) || !out->write_image(OIIO::TypeDesc::UINT8, px.data()))
        throw std::runtime_error(path + ": writing page " + std::to_string(i) + " failed: " + out->geterror());
    }
    if (!out->close()) throw std::runtime_error(path + ": writing failed: " + out->geterror());
  });
}

void check_image_path(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? std::string() : path.substr(dot + 1);
  if (ext.empty() || !OIIO::ImageOutput::create(ext))
    throw InputError(path, 0, "", "no image writer for this file name (use .png, .jpg, .tif, .exr, .ppm, ...)");
}

void write_image(const Image& image, const std::string& path) {
  if (image.width() <= 0 || image.height() <= 0)
    throw std::runtime_error(path + ": cannot write an empty image");
  std::vector<unsigned char> bytes(image.data().size());
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = to_byte(image.data()[i]);

  write_via_temporary(path, [&](const std::string& tmp) {
    // The temporary name hides the extension; tell OIIO the format explicitly.
    const auto dot = path.find_last_of('.');
    const std::string ext = dot == std::string::npos ? std::string() : path.substr(dot + 1);
    auto out = OIIO::ImageOutput::create(ext.empty() ? path : ext);
    if (!out) throw std::runtime_error(path + ": no image writer for this extension: " + OIIO::geterror());
    OIIO::ImageSpec spec(image.width(), image.height(), 3, OIIO::TypeDesc::UINT8);
    if (!out->open(tmp, spec) || !out->write_image(OIIO::TypeDesc::UINT8, bytes.data()) ||
        !out->close())
      throw std::runtime_error(path + ": writing failed: " + out->geterror());
  });
}

}  // namespace beeview::render
