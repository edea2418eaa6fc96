// Textures sampled from a function, for tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "beeview/render/texture.h"

namespace beeview::test {

// A w x h texture holding f(u, v) at the texel centres (v = 1 at the top row,
// the OBJ convention), rounded to 8 bits.
template <class F>
render::Texture texture_from(int w, int h, F f) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const render::Rgb c = f((i + 0.5) / w, 1 - (j + 0.5) / h);
      std::uint8_t* p = &rgb[(static_cast<std::size_t>(j) * w + i) * 3];
      p[0] = static_cast<std::uint8_t>(std::lround(c.r * 255));
      p[1] = static_cast<std::uint8_t>(std::lround(c.g * 255));
      p[2] = static_cast<std::uint8_t>(std::lround(c.b * 255));
    }
  return render::Texture(w, h, std::move(rgb));
}

}  // namespace beeview::test
