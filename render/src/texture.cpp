#include "beeview/render/texture.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "beeview/core/input_error.h"
#include "image_io.h"

namespace beeview::render {

#if defined(__x86_64__)
// kernels_avx2.cpp (compiled with -mavx2 -mfma; called only where the CPU has them).
void accumulate16_avx2(const std::uint32_t* tiles, int width, int height, int tiles_x, bool bilinear, bool repeat,
                       const float* u, const float* v, const float* w, float* acc_r, float* acc_g, float* acc_b);
// kernels_avx512.cpp (-mavx512f): RGBA words (tiles) or packed texels (packed, tiles null).
void accumulate16_avx512(const std::uint32_t* tiles, const std::uint8_t* packed, int width, int height, int tiles_x,
                         bool bilinear, bool repeat, const float* u, const float* v, const float* w, float* acc_r,
                         float* acc_g, float* acc_b);
#endif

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

Texture::Texture(int width, int height) : width_(width), height_(height) { allocate(false); }
Texture::Texture(Storage, int width, int height) : width_(width), height_(height) { allocate(true); }

void Texture::allocate(bool packed) {
  if (width_ < 1 || height_ < 1) throw std::invalid_argument("Texture: size must be at least 1 x 1");
  tiles_x_ = (static_cast<std::size_t>(width_) + 3) / 4;
  const std::size_t texels = tiles_x_ * ((static_cast<std::size_t>(height_) + 3) / 4) * 16;
  if (!packed) {
    tiles_.assign(texels, 0u);
    return;
  }
  if (texels > kMaxPackedTexels) throw std::invalid_argument("Texture: too many texels for a packed texture");
  packed_.assign(3 * texels + 1, 0u);  // +1: the last texel is read as a 4-byte word
}

void Texture::set_row(int j, const std::uint8_t* rgb) {
  if (j < 0 || j >= height_) throw std::invalid_argument("Texture::set_row: row out of range");
  if (packed()) {
    for (int i = 0; i < width_; ++i) std::memcpy(&packed_[3 * tile_index(i, j)], rgb + 3 * static_cast<std::size_t>(i), 3);
    return;
  }
  for (int i = 0; i < width_; ++i) {
    const std::uint8_t* p = rgb + 3 * static_cast<std::size_t>(i);
    tiles_[tile_index(i, j)] = p[0] | (p[1] << 8) | (static_cast<std::uint32_t>(p[2]) << 16);
  }
}

Texture Texture::load(const std::string& path) {
  // A folder, FIFO or device (/dev/zero) is no image, and reading one may never end.
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw InputError(path, 0, "", "cannot read texture image: not a regular file");
  // Other types are converted to 8 bits (float data clamped to [0, 1]).
  const detail::Pixels px = detail::read_pixels(path, "texture image", 1.0e9);
  return Texture(px.width, px.height, detail::rgb_bytes(px));
}

Texture Texture::decode(const std::uint8_t* bytes, std::size_t size, const std::string& label) {
  const detail::Pixels px = detail::read_pixels_from_memory(bytes, size, label, "texture image", 1.0e9);
  return Texture(px.width, px.height, detail::rgb_bytes(px));
}

namespace {

// One 16-lane pass, written branch-free so that the compiler vectorises it
// (gathers for the texel loads). Coordinates must be finite, |u|, |v| < 1e6.
template <bool kBilinear, bool kRepeat, bool kPacked>
inline void accumulate_lanes(const void* data, int width, int height, int tiles_x, const float* u,
                             const float* v, const float* w, float* acc_r, float* acc_g, float* acc_b) {
  // Texel k in tile order: an RGBA word, or 3 packed bytes (read as a word, the 4th byte ignored).
  auto texel = [data](int k) {
    if constexpr (kPacked) {
      std::uint32_t t;
      std::memcpy(&t, static_cast<const std::uint8_t*>(data) + 3 * static_cast<std::size_t>(k), 4);
      return t;
    } else {
      return static_cast<const std::uint32_t*>(data)[k];
    }
  };
  const float fw = static_cast<float>(width), fh = static_cast<float>(height);
  for (int l = 0; l < 16; ++l) {
    float uu = u[l], vv = v[l];
    // Arithmetic instead of branches throughout, so the loop if-converts.
    if (kRepeat) {
      const int iu = static_cast<int>(uu), iv = static_cast<int>(vv);
      uu -= static_cast<float>(iu - static_cast<int>(uu < static_cast<float>(iu)));
      vv -= static_cast<float>(iv - static_cast<int>(vv < static_cast<float>(iv)));
    } else {
      uu = std::min(std::max(uu, -1.0f), 2.0f);
      vv = std::min(std::max(vv, -1.0f), 2.0f);
    }
    const float x = uu * fw - (kBilinear ? 0.5f : 0.0f);
    const float y = (1.0f - vv) * fh - (kBilinear ? 0.5f : 0.0f);
    const int xi = static_cast<int>(x), yi = static_cast<int>(y);
    const int x0 = xi - static_cast<int>(x < static_cast<float>(xi));
    const int y0 = yi - static_cast<int>(y < static_cast<float>(yi));
    // Indices are within one texel of [0, n): one conditional add/subtract wraps them.
    auto wrap_x = [&](int i) {
      return kRepeat ? i + width * (static_cast<int>(i < 0) - static_cast<int>(i >= width))
                     : std::min(std::max(i, 0), width - 1);
    };
    auto wrap_y = [&](int j) {
      return kRepeat ? j + height * (static_cast<int>(j < 0) - static_cast<int>(j >= height))
                     : std::min(std::max(j, 0), height - 1);
    };
    auto index = [&](int i, int j) { return (((j >> 2) * tiles_x + (i >> 2)) << 4) + (((j & 3) << 2) | (i & 3)); };
    auto red = [](std::uint32_t t) { return static_cast<float>(static_cast<int>(t & 0xFFu)); };
    auto green = [](std::uint32_t t) { return static_cast<float>(static_cast<int>((t >> 8) & 0xFFu)); };
    auto blue = [](std::uint32_t t) { return static_cast<float>(static_cast<int>((t >> 16) & 0xFFu)); };
    const float k = w[l] * (1.0f / 255);
    if (kBilinear) {
      const float tx = x - static_cast<float>(x0), ty = y - static_cast<float>(y0);
      const int i0 = wrap_x(x0), i1 = wrap_x(x0 + 1), j0 = wrap_y(y0), j1 = wrap_y(y0 + 1);
      const std::uint32_t a = texel(index(i0, j0)), b = texel(index(i1, j0));
      const std::uint32_t c = texel(index(i0, j1)), d = texel(index(i1, j1));
      const float w00 = (1 - tx) * (1 - ty) * k, w10 = tx * (1 - ty) * k, w01 = (1 - tx) * ty * k, w11 = tx * ty * k;
      acc_r[l] += w00 * red(a) + w10 * red(b) + w01 * red(c) + w11 * red(d);
      acc_g[l] += w00 * green(a) + w10 * green(b) + w01 * green(c) + w11 * green(d);
      acc_b[l] += w00 * blue(a) + w10 * blue(b) + w01 * blue(c) + w11 * blue(d);
    } else {
      const std::uint32_t a = texel(index(wrap_x(x0), wrap_y(y0)));
      acc_r[l] += k * red(a);
      acc_g[l] += k * green(a);
      acc_b[l] += k * blue(a);
    }
  }
}


}  // namespace

void Texture::accumulate16(const float* u, const float* v, const float* w, TextureFilter filter, TextureWrap wrap,
                           float* acc_r, float* acc_g, float* acc_b) const {
  const int tx = static_cast<int>(tiles_x_);
  const bool bilinear = filter != TextureFilter::Nearest, repeat = wrap == TextureWrap::Repeat;
#if defined(__x86_64__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (avx512)
    return accumulate16_avx512(tiles(), packed_texels(), width_, height_, tx, bilinear, repeat, u, v, w, acc_r, acc_g,
                               acc_b);
  if (avx2 && !packed())
    return accumulate16_avx2(tiles_.data(), width_, height_, tx, bilinear, repeat, u, v, w, acc_r, acc_g, acc_b);
#endif
  if (packed()) {
    const void* t = packed_.data();
    if (bilinear && repeat) return accumulate_lanes<true, true, true>(t, width_, height_, tx, u, v, w, acc_r, acc_g, acc_b);
    if (bilinear) return accumulate_lanes<true, false, true>(t, width_, height_, tx, u, v, w, acc_r, acc_g, acc_b);
    if (repeat) return accumulate_lanes<false, true, true>(t, width_, height_, tx, u, v, w, acc_r, acc_g, acc_b);
    return accumulate_lanes<false, false, true>(t, width_, height_, tx, u, v, w, acc_r, acc_g, acc_b);
  }
  const void* t = tiles_.data();
  if (bilinear && repeat) return accumulate_lanes<true, true, false>(t, width_, height_, tx, u, v, w, acc_r, acc_g, acc_b);
  if (bilinear) return accumulate_lanes<true, false, false>(t, width_, height_, tx, u, v, w, acc_r, acc_g, acc_b);
  if (repeat) return accumulate_lanes<false, true, false>(t, width_, height_, tx, u, v, w, acc_r, acc_g, acc_b);
  return accumulate_lanes<false, false, false>(t, width_, height_, tx, u, v, w, acc_r, acc_g, acc_b);
}

std::string to_string(TextureFilter filter) {
  switch (filter) {
    case TextureFilter::Nearest: return "nearest";
    case TextureFilter::Bilinear: return "bilinear";
    case TextureFilter::Filtered: return "filtered";
  }
  return "?";
}

TextureFilter parse_texture_filter(const std::string& name) {
  if (name == "nearest") return TextureFilter::Nearest;
  if (name == "bilinear") return TextureFilter::Bilinear;
  if (name == "filtered") return TextureFilter::Filtered;
  throw std::invalid_argument("unknown texture filter '" + name + "' (nearest, bilinear or filtered)");
}

void Texture::build_mipmaps() {
  if (!mips_.empty() || (width_ == 1 && height_ == 1)) return;
  const Texture* src = this;
  while (src->width_ > 1 || src->height_ > 1) {
    const int w = std::max(1, src->width_ / 2), h = std::max(1, src->height_ / 2);
    std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3);
    // Source texels of output texel k along a side of n source texels: 2k and
    // 2k + 1; the last output texel of an odd side also takes the last source
    // texel (a 3-texel box), so no texel is dropped; a side of 1 stays 1.
    auto range = [](int k, int out, int n, int& a, int& b) {
      a = std::min(2 * k, n - 1);
      b = (k == out - 1) ? n - 1 : std::min(2 * k + 1, n - 1);
    };
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        int i0, i1, j0, j1;
        range(i, w, src->width_, i0, i1);
        range(j, h, src->height_, j0, j1);
        unsigned sum[3] = {0, 0, 0}, count = 0;
        for (int y = j0; y <= j1; ++y)
          for (int x = i0; x <= i1; ++x) {
            const std::uint32_t t = src->raw_texel(src->tile_index(x, y));
            for (int c = 0; c < 3; ++c) sum[c] += (t >> (8 * c)) & 0xFFu;
            ++count;
          }
        for (int c = 0; c < 3; ++c)
          rgb[(static_cast<std::size_t>(j) * w + i) * 3 + c] = static_cast<std::uint8_t>((sum[c] + count / 2) / count);
      }
    mips_.emplace_back(w, h, std::move(rgb));
    src = &mips_.back();
  }
}

namespace {
// Level weights of a trilinear lookup: level l0 gets 1 - f, level l0 + 1 gets f.
inline void lod_levels(float lod, int levels, int& l0, float& f) {
  if (!(lod > 0)) {
    l0 = 0, f = 0;
    return;
  }
  const float top = static_cast<float>(levels - 1);
  if (lod >= top) {
    l0 = levels - 1, f = 0;
    return;
  }
  l0 = static_cast<int>(lod);
  f = lod - static_cast<float>(l0);
}
}  // namespace

Rgb Texture::sample_lod(float u, float v, float lod, TextureWrap wrap) const {
  int l0;
  float f;
  lod_levels(lod, levels(), l0, f);
  const Rgb a = level(l0).sample(u, v, TextureFilter::Bilinear, wrap);
  if (f == 0) return a;
  const Rgb b = level(l0 + 1).sample(u, v, TextureFilter::Bilinear, wrap);
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

void Texture::accumulate16_lod(const float* u, const float* v, const float* lod, const float* w, TextureWrap wrap,
                               float* acc_r, float* acc_g, float* acc_b) const {
  const int n = levels();
  int l0[16];
  float f[16];
  int lo = n, hi = -1;
  for (int l = 0; l < 16; ++l) {
    lod_levels(lod[l], n, l0[l], f[l]);
    if (w[l] > 0) {
      lo = std::min(lo, l0[l]);
      hi = std::max(hi, f[l] > 0 ? l0[l] + 1 : l0[l]);
    }
  }
  // One bilinear packet lookup per level that some lane reads (usually 2 or 3).
  alignas(64) float wl[16];
  for (int k = lo; k <= hi; ++k) {
    bool any = false;
    for (int l = 0; l < 16; ++l) {
      wl[l] = (l0[l] == k ? w[l] * (1 - f[l]) : 0.0f) + (l0[l] + 1 == k ? w[l] * f[l] : 0.0f);
      any |= wl[l] > 0;
    }
    if (any) level(k).accumulate16(u, v, wl, TextureFilter::Bilinear, wrap, acc_r, acc_g, acc_b);
  }
}

}  // namespace beeview::render
