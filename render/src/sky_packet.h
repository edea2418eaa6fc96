// The skydome's 16-lane packet step, written branch-free so that the compiler
// vectorises it; included by skydome.cpp (baseline x86-64) and by the AVX2 /
// AVX-512 kernel files (compiled there for those instruction sets).
#pragma once

#include <cmath>
#include <cstdint>

#include "beeview/render/texture.h"

namespace beeview::render::detail {

// Everything the packet step needs, in float, for one ray origin.
struct SkyPacketParams {
  float up[3], north[3], east[3];
  float ou, on, oe;   // origin relative to the centre, along up / north / east
  float c;            // on² + oe² - radius²
  float top, bottom;  // wall heights (m, relative to the centre)
  float inv_height;   // 1 / (top - bottom)
  float v_min, v_max;  // v kept half a texel inside the panorama
  float heading0_turns;  // heading of column 0 / 360
  float horizon[3], zenith[3], ground[3];
};

// One mip level (of the panorama or a scene texture) for the vector
// kernels: RGBA words (tiles) or packed texels (packed; tiles null). The
// skydome's panoramas are never packed.
struct SkyLevel {
  const std::uint32_t* tiles;
  int width, height, tiles_x;
  const std::uint8_t* packed;
};
inline SkyLevel level_view(const Texture& t) {
  return {t.tiles(), t.width(), t.height(), t.tiles_x(), t.packed_texels()};
}

// atan2 to ~1e-5 rad without a libm call and without branches.
inline float atan2_branchfree(float y, float x) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float mx = std::fmax(ax, ay), mn = std::fmin(ax, ay);
  const float a = mn / std::fmax(mx, 1e-30f), s = a * a;
  float r = ((-0.0464964749f * s + 0.15931422f) * s - 0.327622764f) * s * a + a;
  r = ay > ax ? 1.57079632679f - r : r;
  r = x < 0 ? 3.14159265359f - r : r;
  return y < 0 ? -r : r;
}

// For the 16 lanes with w > 0: lanes that see the panorama wall get (u, v) and
// w_wall = w; the others get w_wall = 0 and add w x (gradient sky or ground
// colour) to acc_r/g/b. With `sky_image`, sky lanes are not shaded here:
// their weight goes to w_sky (the caller shades them), else w_sky = 0.
// is_ground: 1 for lanes that see the ground below the wall, else 0.
inline void sky_packet16(const SkyPacketParams& params, bool sky_image, const float* __restrict dx,
                         const float* __restrict dy, const float* __restrict dz, const float* __restrict w,
                         float* __restrict u, float* __restrict v, float* __restrict w_wall,
                         float* __restrict w_sky, float* __restrict is_ground, float* __restrict acc_r,
                         float* __restrict acc_g, float* __restrict acc_b) {
  const SkyPacketParams p = params;  // a local copy: no aliasing with the outputs
  // Lane states are 0/1 floats (not bools), so that the loop vectorises.
  const float image = sky_image ? 1.0f : 0.0f;
  for (int l = 0; l < 16; ++l) {
    const float du = p.up[0] * dx[l] + p.up[1] * dy[l] + p.up[2] * dz[l];
    const float dn = p.north[0] * dx[l] + p.north[1] * dy[l] + p.north[2] * dz[l];
    const float de = p.east[0] * dx[l] + p.east[1] * dy[l] + p.east[2] * dz[l];
    const float a = dn * dn + de * de, b = p.on * dn + p.oe * de, disc = b * b - a * p.c;
    const float t_raw = (-b + std::sqrt(std::fmax(disc, 0.0f))) / std::fmax(a, 1e-30f);
    float t = disc >= 0 ? t_raw : -1.0f;
    t = a > 1e-12f * (a + du * du) ? t : -1.0f;
    const float h = p.ou + t * du;
    const float live = w[l] > 0 ? 1.0f : 0.0f;
    float wall = t > 0 ? live : 0.0f;
    wall = h <= p.top ? wall : 0.0f;
    wall = h >= p.bottom ? wall : 0.0f;
    const float above = t <= 0 ? 1.0f : (h > p.top ? 1.0f : 0.0f);
    const float sky = (du > 0 ? above : 0.0f) * live * (1.0f - wall);
    const float ground = live * (1.0f - wall) * (1.0f - sky);
    const float heading = atan2_branchfree(p.oe + t * de, p.on + t * dn) * (1.0f / 6.28318530717958647692f);
    u[l] = wall * (heading - p.heading0_turns);
    v[l] = wall * std::fmin(std::fmax((h - p.bottom) * p.inv_height, p.v_min), p.v_max);
    w_wall[l] = wall * w[l];
    // Gradient sky: linear in sin(elevation) = du / |d|.
    const float len2 = du * du + dn * dn + de * de;
    const float s = std::fmax(0.0f, du / std::sqrt(std::fmax(len2, 1e-30f)));
    const float ws = sky * (1.0f - image) * w[l], wg = ground * w[l];
    w_sky[l] = sky * image * w[l];
    is_ground[l] = ground;
    acc_r[l] += ws * (p.horizon[0] + (p.zenith[0] - p.horizon[0]) * s) + wg * p.ground[0];
    acc_g[l] += ws * (p.horizon[1] + (p.zenith[1] - p.horizon[1]) * s) + wg * p.ground[1];
    acc_b[l] += ws * (p.horizon[2] + (p.zenith[2] - p.horizon[2]) * s) + wg * p.ground[2];
  }
}

}  // namespace beeview::render::detail
