// Textures sampled from a function, for tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "beeview/core/angles.h"
#include "beeview/render/texture.h"

namespace beeview::test {

// A smooth colour function of texture coordinates (u, v), periodic with
// period 1 in both: every channel varies, none is flat.
inline render::Rgb smooth_rgb(double u, double v) {
  return {static_cast<float>(0.5 + 0.35 * std::sin(2 * kPi * u + 0.3)),
          static_cast<float>(0.5 + 0.35 * std::cos(2 * kPi * v)),
          static_cast<float>(0.5 + 0.2 * std::sin(2 * kPi * (u + v)))};
}

// A smooth panorama: periodic in u (it tiles around the horizon), linear
// and not periodic in v (height on the skydome's wall).
inline render::Rgb smooth_panorama(double u, double v) {
  return {static_cast<float>(0.5 + 0.4 * std::sin(2 * kPi * u)), static_cast<float>(0.5 + 0.4 * std::cos(4 * kPi * u) * v),
          static_cast<float>(0.2 + 0.6 * v)};
}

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
