#include "beeview/render/texture.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "beeview/input_error.h"

namespace beeview::render {

Texture::Texture(int width, int height, std::vector<std::uint8_t> rgb) : width_(width), height_(height) {
  if (width < 1 || height < 1 || rgb.size() != static_cast<std::size_t>(width) * height * 3)
    throw std::invalid_argument("Texture: size does not match the data");
  tiles_x_ = (static_cast<std::size_t>(width) + 3) / 4;
  tiles_.assign(tiles_x_ * ((static_cast<std::size_t>(height) + 3) / 4) * 16, 0u);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const std::uint8_t* p = &rgb[(static_cast<std::size_t>(j) * width + i) * 3];
      tiles_[tile_index(i, j)] = p[0] | (p[1] << 8) | (static_cast<std::uint32_t>(p[2]) << 16);
    }
}

Texture Texture::load(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path, 0, "", "cannot read texture image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  const int w = spec.width, h = spec.height, nc = spec.nchannels;
  if (w < 1 || h < 1 || nc < 1) throw InputError(path, 0, "", "texture image is empty");
  if (static_cast<double>(w) * h > 1.0e9) throw InputError(path, 0, "", "texture image too large");
  std::vector<std::uint8_t> src(static_cast<std::size_t>(w) * h * nc);
  // OIIO converts any stored type to UINT8 (clamping float data to [0, 1]).
  if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::UINT8, src.data()))
    throw InputError(path, 0, "", "cannot decode texture image: " + in->geterror());
  in->close();
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3);
  for (std::size_t p = 0; p < static_cast<std::size_t>(w) * h; ++p)
    for (int c = 0; c < 3; ++c) rgb[p * 3 + c] = src[p * nc + std::min(c, nc >= 3 ? c : 0)];
  return Texture(w, h, std::move(rgb));
}

}  // namespace beeview::render
