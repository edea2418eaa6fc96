// The renderer's OpenImageIO plugin (render/src/image_plugin.h): every image
// format other than PNG. A shared module, loaded on first use, so that
// programs that never touch such a file do not pay for OpenImageIO's start-up.
#include <OpenImageIO/imageio.h>

#include "image_plugin.h"

namespace {

using beeview::render::detail::ImagePlugin;

std::string read(const std::string& path, double max_pixels, int* width, int* height, int* channels,
                 std::vector<std::uint8_t>* bytes) {
  // Colours as stored, as for PNG and JPEG: no premultiplication by alpha.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) {
    const std::string why = OIIO::geterror();
    return why.empty() ? std::string("not a readable image") : why;
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1) return "no pixels";
  if (static_cast<double>(spec.width) * spec.height > max_pixels) return "too large";
  bytes->resize(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, bytes->data())) {
    const std::string why = in->geterror();
    return "cannot decode: " + (why.empty() ? std::string("unknown error") : why);
  }
  *width = spec.width;
  *height = spec.height;
  *channels = spec.nchannels;
  return {};
}

std::pair<int, int> size(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    OIIO::geterror();  // clear
    return {0, 0};
  }
  return {in->spec().width, in->spec().height};
}

bool can_write(const std::string& extension) {
  const bool ok = !extension.empty() && OIIO::ImageOutput::create(extension) != nullptr;
  if (!ok) OIIO::geterror();  // clear
  return ok;
}

std::string write(const std::string& path, const std::string& extension, int width, int height,
                  const std::uint8_t* rgb) {
  // The path is a temporary that hides the extension: the format is named.
  auto out = OIIO::ImageOutput::create(extension);
  if (!out) return "no image writer for this extension: " + OIIO::geterror();
  const OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgb) || !out->close())
    return "writing failed: " + out->geterror();
  return {};
}

std::string write_tiff_pages(const std::string& path, int pages,
                             const std::function<std::string(int, int*, int*, std::vector<std::uint8_t>*)>& page) {
  auto out = OIIO::ImageOutput::create("tif");
  if (!out || !out->supports("multiimage")) return "no multi-page TIFF writer";
  std::vector<std::uint8_t> rgb;
  for (int i = 0; i < pages; ++i) {
    int w = 0, h = 0;
    if (std::string why = page(i, &w, &h, &rgb); !why.empty()) return why;
    OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("compression", "zip");
    const auto mode = i == 0 ? OIIO::ImageOutput::Create : OIIO::ImageOutput::AppendSubimage;
    if (!out->open(path, spec, mode) || !out->write_image(OIIO::TypeDesc::UINT8, rgb.data()))
      return "writing page " + std::to_string(i) + " failed: " + out->geterror();
  }
  if (!out->close()) return "writing failed: " + out->geterror();
  return {};
}

std::string write_float(const std::string& path, const std::string& extension, int width, int height,
                        const std::vector<std::string>& channel_names, const float* pixels) {
  auto out = OIIO::ImageOutput::create(extension);
  if (!out) return "no image writer for this extension: " + OIIO::geterror();
  OIIO::ImageSpec spec(width, height, static_cast<int>(channel_names.size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = channel_names;
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, pixels) || !out->close())
    return "writing failed: " + out->geterror();
  return {};
}

const ImagePlugin kPlugin{beeview::render::detail::kImagePluginAbi, read, size, can_write, write, write_tiff_pages,
                          write_float};

}  // namespace

extern "C" __attribute__((visibility("default"))) const ImagePlugin* beeview_image_plugin_v1() { return &kPlugin; }
