// Image formats other than PNG, through OpenImageIO in a plugin that is
// loaded on first use (png_file.h says why): libbeeview_oiio.so, built from
// render/oiio_plugin/ against the same headers as the renderer.
//
// The plugin is looked for, in order: $BEEVIEW_OIIO_PLUGIN (a file); next to
// the program or Python module that contains the renderer; in ../lib/beeview
// from there (an installed bin/beeview); in the build tree it was built in.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace beeview::render::detail {

// The plugin's function table. Every function returns "" on success or the
// reason it failed (OpenImageIO's words); none throws.
struct ImagePlugin {
  int abi;  // kImagePluginAbi of the plugin's build
  // Reads every channel of the first subimage as 8 bits (other types are
  // converted; float data clamped to [0, 1]); refuses more than max_pixels.
  std::string (*read)(const std::string& path, double max_pixels, int* width, int* height, int* channels,
                      std::vector<std::uint8_t>* bytes);
  // Width and height without decoding; {0, 0} if unreadable.
  std::pair<int, int> (*size)(const std::string& path);
  // True if some writer takes this extension (without the dot).
  bool (*can_write)(const std::string& extension);
  // Writes 8-bit RGB to `path` in the format of `extension`.
  std::string (*write)(const std::string& path, const std::string& extension, int width, int height,
                       const std::uint8_t* rgb);
  // Writes `pages` RGB pages as one zip-compressed multi-page TIFF at `path`;
  // page(i, &w, &h, &rgb) fills page i, or returns the reason it cannot.
  std::string (*write_tiff_pages)(
      const std::string& path, int pages,
      const std::function<std::string(int, int*, int*, std::vector<std::uint8_t>*)>& page);
  // Writes 32-bit float pixels (channel_names.size() channels, interleaved)
  // in the format of `extension`, naming the channels (OpenEXR keeps the
  // names; TIFF keeps the values).
  std::string (*write_float)(const std::string& path, const std::string& extension, int width, int height,
                             const std::vector<std::string>& channel_names, const float* pixels);
};

// Changes whenever ImagePlugin changes: a plugin of another build is refused.
constexpr int kImagePluginAbi = 2;

// The entry point the plugin exports (extern "C", so dlsym finds it by name).
using ImagePluginEntry = const ImagePlugin* (*)();
constexpr const char* kImagePluginEntry = "beeview_image_plugin_v1";

// The loaded plugin (loaded once, thread-safe). Throws std::runtime_error
// naming `needed_for` and every place looked in if it cannot be loaded.
const ImagePlugin& image_plugin(const std::string& needed_for);

}  // namespace beeview::render::detail
