// Textures: 8-bit RGB images sampled with (u, v) texture coordinates.
//
// Convention (Wavefront OBJ): u = 0 is the left edge of the image, u = 1 the
// right; v = 0 is the BOTTOM row, v = 1 the top. Texel centres sit at
// ((i + 0.5)/W, 1 - (j + 0.5)/H) for column i and row j (row 0 = top).
// Colours are returned as stored (no gamma conversion), in [0, 1].
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "beeview/render/buffer.h"

namespace beeview::render {

// Nearest and Bilinear read level 0. Filtered (ray-cone filtering): the eye
// renderer reads a mip-mapped, trilinear lookup whose footprint matches each
// ray's share of the acceptance cone (other lookups are bilinear).
enum class TextureFilter { Nearest, Bilinear, Filtered };
std::string to_string(TextureFilter filter);
// "nearest" / "bilinear" / "filtered"; throws std::invalid_argument otherwise.
TextureFilter parse_texture_filter(const std::string& name);
// Wrap: coordinates repeat (u = 1.25 reads like 0.25). Clamp: coordinates
// outside [0, 1] read the edge texels (MTL "-clamp on").
enum class TextureWrap { Repeat, Clamp };

struct Rgb {
  float r, g, b;
};

class Texture {
 public:
  // width, height >= 1; texels row-major from the top row, RGB bytes.
  Texture(int width, int height, std::vector<std::uint8_t> rgb);
  // A black width x height texture (>= 1 each) to be filled row by row with
  // set_row: for images too large to hold twice (an orthophoto read in strips).
  Texture(int width, int height);
  // The same, packed: 3 bytes per texel instead of 4 (for the largest
  // textures, such as orthophotos; the same colours, read with byte-offset
  // gathers), at most kMaxPackedTexels texels (rounded up to 4 x 4 tiles).
  enum class Storage { Packed };
  Texture(Storage storage, int width, int height);
  // The most texels a packed texture holds: its byte offsets fit the
  // 32-bit gather indices.
  static constexpr std::size_t kMaxPackedTexels = 715'000'000;
  // Row j (0 = top, < height) from width RGB byte triples; before build_mipmaps.
  void set_row(int j, const std::uint8_t* rgb);
  // Reads PNG and JPEG (libpng, libjpeg-turbo) and any image OpenImageIO can
  // read (TIFF, EXR, PPM, ...); texel values as stored: grey images are
  // expanded, alpha dropped (not composited), float images clamped to [0, 1].
  // Throws InputError(path, 0, "", ...) if it cannot be read.
  static Texture load(const std::string& path);
  // The same for an image file's bytes held in memory (size bytes; e.g. an
  // image embedded in a glTF file); `label` names it in errors:
  // InputError(label, 0, "", ...).
  static Texture decode(const std::uint8_t* bytes, std::size_t size, const std::string& label);

  int width() const { return width_; }
  // Memory held by the texels (bytes).
  std::size_t bytes() const { return tiles_.size() * sizeof(std::uint32_t) + packed_.size(); }
  // Whether the texels are packed (3 bytes each; packed_texels()) rather than
  // RGBA words (tiles()).
  bool packed() const { return !packed_.empty(); }
  int height() const { return height_; }
  // Texel (i, j), j = 0 top row; unchecked.
  Rgb texel(int i, int j) const {
    const std::uint32_t t = raw_texel(tile_index(i, j));
    return {(t & 0xFF) * (1.0f / 255), ((t >> 8) & 0xFF) * (1.0f / 255), ((t >> 16) & 0xFF) * (1.0f / 255)};
  }
  // Colour at (u, v). Non-finite coordinates give black. Inline: this is the
  // renderer's innermost shading step.
  Rgb sample(float u, float v, TextureFilter filter, TextureWrap wrap) const {
    if (!std::isfinite(u) || !std::isfinite(v)) return {0, 0, 0};
    if (wrap == TextureWrap::Repeat) {
      u -= std::fabs(u) < 1e6f ? static_cast<float>(fast_floor(u)) : std::floor(u);
      v -= std::fabs(v) < 1e6f ? static_cast<float>(fast_floor(v)) : std::floor(v);
    } else {
      u = std::clamp(u, -1.0f, 2.0f);
      v = std::clamp(v, -1.0f, 2.0f);
    }
    // Continuous texel coordinates: x in [0, W] left to right, y in [0, H] top to bottom.
    const float x = u * width_, y = (1.0f - v) * height_;
    if (filter == TextureFilter::Nearest)
      return texel(wrap_index(fast_floor(x), width_, wrap), wrap_index(fast_floor(y), height_, wrap));
    // Bilinear between the four nearest texel centres.
    const float fx = x - 0.5f, fy = y - 0.5f;
    const int x0 = fast_floor(fx), y0 = fast_floor(fy);
    const float tx = fx - x0, ty = fy - y0;
    const int i0 = wrap_index(x0, width_, wrap), i1 = wrap_index(x0 + 1, width_, wrap);
    const int j0 = wrap_index(y0, height_, wrap), j1 = wrap_index(y0 + 1, height_, wrap);
    const Rgb a = texel(i0, j0), b = texel(i1, j0), c = texel(i0, j1), d = texel(i1, j1);
    const float w00 = (1 - tx) * (1 - ty), w10 = tx * (1 - ty), w01 = (1 - tx) * ty, w11 = tx * ty;
    return {w00 * a.r + w10 * b.r + w01 * c.r + w11 * d.r, w00 * a.g + w10 * b.g + w01 * c.g + w11 * d.g,
            w00 * a.b + w10 * b.b + w01 * c.b + w11 * d.b};
  }
  // The renderer's packet kernel: for 16 lanes, acc[c][l] += w[l] * colour(u[l], v[l]).
  // Lanes to skip carry w = 0 (their u, v must still be finite). Compiled for
  // AVX-512, AVX2 and baseline x86-64 and chosen at run time, so the 16 lanes
  // are shaded with vector gathers where the CPU has them.
  void accumulate16(const float* u, const float* v, const float* w, TextureFilter filter, TextureWrap wrap,
                    float* acc_r, float* acc_g, float* acc_b) const;
  // Mip-map chain for Filtered lookups: levels 1, 2, ... of 2 x 2 box
  // averages (sides halved, rounded down; the last texel of an odd side joins
  // the last box, so every texel counts) down to 1 x 1 (memory +1/3). Idempotent.
  void build_mipmaps();
  // Number of levels (1 without mip-maps).
  int levels() const { return 1 + static_cast<int>(mips_.size()); }
  // Level k (0 = this texture); 0 <= k < levels().
  const Texture& level(int k) const { return k == 0 ? *this : mips_[static_cast<std::size_t>(k - 1)]; }
  // Trilinear colour at (u, v) for a footprint of 2^lod level-0 texels
  // (lod <= 0: bilinear on level 0; above the last level: its bilinear colour).
  Rgb sample_lod(float u, float v, float lod, TextureWrap wrap) const;
  // Packet form: acc[c][l] += w[l] * sample_lod(u[l], v[l], lod[l]) (lanes with
  // w = 0 skipped; their u, v, lod must be finite).
  void accumulate16_lod(const float* u, const float* v, const float* lod, const float* w, TextureWrap wrap,
                        float* acc_r, float* acc_g, float* acc_b) const;
  // Raw tiled texels for the fused packet kernel of Scene: RGBA words
  // (null when packed), or 3 bytes per texel in the same tile order, padded
  // by one byte (null unless packed).
  const std::uint32_t* tiles() const { return packed() ? nullptr : tiles_.data(); }
  const std::uint8_t* packed_texels() const { return packed() ? packed_.data() : nullptr; }
  // Texel k in tile order as r | g << 8 | b << 16.
  std::uint32_t raw_texel(std::size_t k) const {
    if (packed_.empty()) return tiles_[k];
    std::uint32_t t;
    std::memcpy(&t, &packed_[3 * k], 4);
    return t & 0xFFFFFFu;
  }
  int tiles_x() const { return static_cast<int>(tiles_x_); }

 private:
  void allocate(bool packed);  // black texels of width_ x height_ (the blank constructors)
  // floor for |x| < 2^31 without a libm call (baseline x86-64 has no roundss).
  static int fast_floor(float x) {
    const int i = static_cast<int>(x);
    return i - (x < static_cast<float>(i));
  }
  // Index of texel i under the wrap mode; i is within one texel of [0, n)
  // (coordinates are reduced first), so no division is needed.
  static int wrap_index(int i, int n, TextureWrap wrap) {
    if (wrap == TextureWrap::Clamp) return std::clamp(i, 0, n - 1);
    return i < 0 ? i + n : (i >= n ? i - n : i);
  }

  // Texels are stored in 4 x 4 tiles of RGBA8 (64 bytes, one cache line), so
  // that a bilinear lookup usually touches a single cache line.
  std::size_t tile_index(int i, int j) const {
    return ((static_cast<std::size_t>(j >> 2) * tiles_x_ + static_cast<std::size_t>(i >> 2)) << 4) +
           static_cast<std::size_t>(((j & 3) << 2) | (i & 3));
  }
  int width_, height_;
  std::size_t tiles_x_;
  Buffer<std::uint32_t> tiles_;
  Buffer<std::uint8_t> packed_;  // packed textures: 3 bytes per texel (+1), tiles_ empty
  std::vector<Texture> mips_;  // levels 1 ... (empty until build_mipmaps)
};

}  // namespace beeview::render
