// AVX-512 packet steps in registers: texture lookups, uv of hits, the
// skydome's packet step. For code compiled for AVX-512 only: kernels_avx512.cpp
// (-mavx512f) and the AVX-512 render kernels (render_kernels_avx512.cpp,
// x86-64-v4), which include it where that target is on. The functions are
// static, so each of those translation units has its own copy, compiled for
// its own target.
#pragma once

#include <immintrin.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include <embree3/rtcore_ray.h>

#include "sky_packet.h"

namespace beeview::render::avx512 {

// kPacked: `tiles` holds 3 bytes per texel (Texture::packed_texels), read
// with byte-offset gathers; else RGBA words.
template <bool kBilinear, bool kRepeat, bool kPacked = false>
static inline void accumulate_regs(const void* tiles, int width, int height, int tiles_x, __m512 uu, __m512 vv,
                                   __m512 ww, float* acc_r, float* acc_g, float* acc_b) {
  const __m512 one = _mm512_set1_ps(1.0f), half = _mm512_set1_ps(kBilinear ? 0.5f : 0.0f);
  const __m512i iw = _mm512_set1_epi32(width), ih = _mm512_set1_epi32(height);
  const __m512i iw1 = _mm512_set1_epi32(width - 1), ih1 = _mm512_set1_epi32(height - 1);
  const __m512i zero = _mm512_setzero_si512(), m255 = _mm512_set1_epi32(0xFF), three = _mm512_set1_epi32(3);
  auto wrap = [&](__m512i i, __m512i n, __m512i n1) {
    if (kRepeat) {
      i = _mm512_mask_add_epi32(i, _mm512_cmplt_epi32_mask(i, zero), i, n);
      return _mm512_mask_sub_epi32(i, _mm512_cmpgt_epi32_mask(i, n1), i, n);
    }
    return _mm512_min_epi32(_mm512_max_epi32(i, zero), n1);
  };
  auto index = [&](__m512i i, __m512i j) {
    const __m512i tile = _mm512_add_epi32(_mm512_mullo_epi32(_mm512_srai_epi32(j, 2), _mm512_set1_epi32(tiles_x)),
                                          _mm512_srai_epi32(i, 2));
    const __m512i in = _mm512_or_si512(_mm512_slli_epi32(_mm512_and_si512(j, three), 2), _mm512_and_si512(i, three));
    return _mm512_add_epi32(_mm512_slli_epi32(tile, 4), in);
  };
  auto gather = [&](__m512i idx) {
    // (Packed: the word at byte 3 idx; its 4th byte, the next texel's red, is never read.)
    if constexpr (kPacked) return _mm512_i32gather_epi32(_mm512_mullo_epi32(idx, three), tiles, 1);
    return _mm512_i32gather_epi32(idx, tiles, 4);
  };
  auto channel = [&](__m512i t, int shift) {
    return _mm512_cvtepi32_ps(_mm512_and_si512(_mm512_srli_epi32(t, shift), m255));
  };
  uu = _mm512_maskz_mov_ps(_mm512_cmp_ps_mask(uu, uu, _CMP_ORD_Q), uu);  // NaN -> 0: indices stay in range
  vv = _mm512_maskz_mov_ps(_mm512_cmp_ps_mask(vv, vv, _CMP_ORD_Q), vv);
  const __m512 k = _mm512_mul_ps(ww, _mm512_set1_ps(1.0f / 255));
  if (kRepeat) {
    uu = _mm512_sub_ps(uu, _mm512_roundscale_ps(uu, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC));
    vv = _mm512_sub_ps(vv, _mm512_roundscale_ps(vv, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC));
  } else {
    uu = _mm512_min_ps(_mm512_max_ps(uu, _mm512_set1_ps(-1.0f)), _mm512_set1_ps(2.0f));
    vv = _mm512_min_ps(_mm512_max_ps(vv, _mm512_set1_ps(-1.0f)), _mm512_set1_ps(2.0f));
  }
  const __m512 x = _mm512_sub_ps(_mm512_mul_ps(uu, _mm512_set1_ps(static_cast<float>(width))), half);
  const __m512 y = _mm512_sub_ps(_mm512_mul_ps(_mm512_sub_ps(one, vv), _mm512_set1_ps(static_cast<float>(height))), half);
  const __m512 fx = _mm512_roundscale_ps(x, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
  const __m512 fy = _mm512_roundscale_ps(y, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
  const __m512i x0 = _mm512_cvttps_epi32(fx), y0 = _mm512_cvttps_epi32(fy);
  __m512 r, g, b;
  if (kBilinear) {
    const __m512 tx = _mm512_sub_ps(x, fx), ty = _mm512_sub_ps(y, fy);
    const __m512 sx = _mm512_sub_ps(one, tx), sy = _mm512_sub_ps(one, ty);
    const __m512i i0 = wrap(x0, iw, iw1), i1 = wrap(_mm512_add_epi32(x0, _mm512_set1_epi32(1)), iw, iw1);
    const __m512i j0 = wrap(y0, ih, ih1), j1 = wrap(_mm512_add_epi32(y0, _mm512_set1_epi32(1)), ih, ih1);
    const __m512i ia = index(i0, j0), ib = index(i1, j0), ic = index(i0, j1), id = index(i1, j1);
    __m512i ta, tb, tc, td;
    // When every lane's 2 x 2 texels lie in one 4 x 4 tile (one cache line;
    // common for near surfaces), one load and four in-register permutes
    // replace the four gathers.
    const __m512i tile = _mm512_srli_epi32(ia, 4);
    const __m512i tile0 = _mm512_set1_epi32(_mm_cvtsi128_si32(_mm512_castsi512_si128(tile)));
    const __mmask16 same = _mm512_cmpeq_epi32_mask(tile, tile0) & _mm512_cmpeq_epi32_mask(_mm512_srli_epi32(id, 4), tile0) &
                           _mm512_cmpeq_epi32_mask(_mm512_srli_epi32(ib, 4), tile0) &
                           _mm512_cmpeq_epi32_mask(_mm512_srli_epi32(ic, 4), tile0);
    if (!kPacked && same == 0xFFFF) {
      const __m512i line = _mm512_loadu_si512(static_cast<const std::uint32_t*>(tiles) +
                                              (static_cast<std::size_t>(_mm_cvtsi128_si32(_mm512_castsi512_si128(tile))) << 4));
      const __m512i m15 = _mm512_set1_epi32(15);
      ta = _mm512_permutexvar_epi32(_mm512_and_si512(ia, m15), line);
      tb = _mm512_permutexvar_epi32(_mm512_and_si512(ib, m15), line);
      tc = _mm512_permutexvar_epi32(_mm512_and_si512(ic, m15), line);
      td = _mm512_permutexvar_epi32(_mm512_and_si512(id, m15), line);
    } else {
      ta = gather(ia), tb = gather(ib), tc = gather(ic), td = gather(id);
    }
    const __m512 w00 = _mm512_mul_ps(_mm512_mul_ps(sx, sy), k), w10 = _mm512_mul_ps(_mm512_mul_ps(tx, sy), k);
    const __m512 w01 = _mm512_mul_ps(_mm512_mul_ps(sx, ty), k), w11 = _mm512_mul_ps(_mm512_mul_ps(tx, ty), k);
    auto blend = [&](int shift) {
      __m512 c = _mm512_mul_ps(w00, channel(ta, shift));
      c = _mm512_fmadd_ps(w10, channel(tb, shift), c);
      c = _mm512_fmadd_ps(w01, channel(tc, shift), c);
      return _mm512_fmadd_ps(w11, channel(td, shift), c);
    };
    r = blend(0), g = blend(8), b = blend(16);
  } else {
    const __m512i t = gather(index(wrap(x0, iw, iw1), wrap(y0, ih, ih1)));
    r = _mm512_mul_ps(k, channel(t, 0)), g = _mm512_mul_ps(k, channel(t, 8)), b = _mm512_mul_ps(k, channel(t, 16));
  }
  _mm512_storeu_ps(acc_r, _mm512_add_ps(_mm512_loadu_ps(acc_r), r));
  _mm512_storeu_ps(acc_g, _mm512_add_ps(_mm512_loadu_ps(acc_g), g));
  _mm512_storeu_ps(acc_b, _mm512_add_ps(_mm512_loadu_ps(acc_b), b));
}

// accumulate_regs for a run-time filter (bilinear or nearest) and wrap.
template <bool kPacked = false>
static inline void lookup_regs(const void* tiles, int width, int height, int tiles_x, bool bilinear,
                               bool repeat, __m512 u, __m512 v, __m512 w, float* acc_r, float* acc_g, float* acc_b) {
  if (bilinear && repeat)
    return accumulate_regs<true, true, kPacked>(tiles, width, height, tiles_x, u, v, w, acc_r, acc_g, acc_b);
  if (bilinear) return accumulate_regs<true, false, kPacked>(tiles, width, height, tiles_x, u, v, w, acc_r, acc_g, acc_b);
  if (repeat) return accumulate_regs<false, true, kPacked>(tiles, width, height, tiles_x, u, v, w, acc_r, acc_g, acc_b);
  return accumulate_regs<false, false, kPacked>(tiles, width, height, tiles_x, u, v, w, acc_r, acc_g, acc_b);
}

// lookup_regs for a texture of either storage.
static inline void lookup_regs(const Texture& tex, bool bilinear, bool repeat, __m512 u, __m512 v, __m512 w,
                               float* acc_r, float* acc_g, float* acc_b) {
  if (tex.packed())
    return lookup_regs<true>(tex.packed_texels(), tex.width(), tex.height(), tex.tiles_x(), bilinear, repeat, u, v, w,
                             acc_r, acc_g, acc_b);
  lookup_regs<false>(tex.tiles(), tex.width(), tex.height(), tex.tiles_x(), bilinear, repeat, u, v, w, acc_r, acc_g,
                     acc_b);
}

// Interpolated uv of 16 hits (lanes with w <= 0 give 0, without loading).
static inline void uv_regs(const float* triangle_uv, const unsigned* prim_id, const float* bu, const float* bv,
                           __m512 ww, __m512& u, __m512& v) {
  const __mmask16 on = _mm512_cmp_ps_mask(ww, _mm512_setzero_ps(), _CMP_GT_OQ);
  const __m512i prim = _mm512_loadu_si512(prim_id);
  const __m512 b1 = _mm512_loadu_ps(bu), b2 = _mm512_loadu_ps(bv);
  // All live lanes on one triangle (common): broadcast its uv instead of six gathers.
  const unsigned first = on ? prim_id[__builtin_ctz(on)] : 0u;
  if ((_mm512_cmpeq_epi32_mask(prim, _mm512_set1_epi32(static_cast<int>(first))) & on) == on) {
    const float* t = triangle_uv + 6 * static_cast<std::size_t>(first);
    auto bc = [](float x) { return _mm512_set1_ps(x); };
    u = _mm512_maskz_mov_ps(on, _mm512_fmadd_ps(b2, bc(t[4]), _mm512_fmadd_ps(b1, bc(t[2]), bc(t[0]))));
    v = _mm512_maskz_mov_ps(on, _mm512_fmadd_ps(b2, bc(t[5]), _mm512_fmadd_ps(b1, bc(t[3]), bc(t[1]))));
    return;
  }
  // Each (u, v) pair of a triangle is one 64-bit element: three pairs, two
  // 8-lane gathers each (half the elements of six 16-lane gathers), then split
  // into u and v. Lanes that are off read triangle 0 (always present) and are zeroed.
  const __m512i base = _mm512_mullo_epi32(_mm512_maskz_mov_epi32(on, prim), _mm512_set1_epi32(6));
  const __m256i lo = _mm512_castsi512_si256(base), hi = _mm512_extracti64x4_epi64(base, 1);
  const __m512i even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  const __m512i odd = _mm512_add_epi32(even, _mm512_set1_epi32(1));
  __m512 pu[3], pv[3];
  for (int k = 0; k < 3; ++k) {
    const long long* pairs = reinterpret_cast<const long long*>(triangle_uv + 2 * k);
    const __m512i a = _mm512_i32gather_epi64(lo, pairs, 4), b = _mm512_i32gather_epi64(hi, pairs, 4);
    pu[k] = _mm512_castsi512_ps(_mm512_permutex2var_epi32(a, even, b));
    pv[k] = _mm512_castsi512_ps(_mm512_permutex2var_epi32(a, odd, b));
  }
  u = _mm512_maskz_mov_ps(on, _mm512_fmadd_ps(b2, pu[2], _mm512_fmadd_ps(b1, pu[1], pu[0])));
  v = _mm512_maskz_mov_ps(on, _mm512_fmadd_ps(b2, pv[2], _mm512_fmadd_ps(b1, pv[1], pv[0])));
}

// Texture coordinates of 16 hits on a planar-mapped mesh, from the hit points
// relative to the mesh's anchor c: p = (org - c) + tfar dir (metres), then
// u = a_u . p + u_c, v = a_v . p + v_c (plane as Scene::uv_plane). Lanes not
// in `on` give 0.
static inline void plane_uv_regs(const float* plane, const RTCRay16& ray, __mmask16 on, __m512& u, __m512& v) {
  const __m512 t = _mm512_loadu_ps(ray.tfar);
  auto rel = [&](const float* org, const float* dir, float c) {
    return _mm512_fmadd_ps(t, _mm512_loadu_ps(dir), _mm512_sub_ps(_mm512_loadu_ps(org), _mm512_set1_ps(c)));
  };
  const __m512 px = rel(ray.org_x, ray.dir_x, plane[8]);
  const __m512 py = rel(ray.org_y, ray.dir_y, plane[9]);
  const __m512 pz = rel(ray.org_z, ray.dir_z, plane[10]);
  auto affine = [&](const float* a) {
    const __m512 r = _mm512_fmadd_ps(_mm512_set1_ps(a[2]), pz,
                                     _mm512_fmadd_ps(_mm512_set1_ps(a[1]), py,
                                                     _mm512_fmadd_ps(_mm512_set1_ps(a[0]), px, _mm512_set1_ps(a[3]))));
    return _mm512_maskz_mov_ps(on, r);
  };
  u = affine(plane), v = affine(plane + 4);
}

// Texture coordinates of 16 hits (Scene::hit_uv16): from the plane when the
// mesh has one (plane != nullptr), else interpolated from triangle_uv.
static inline void hit_uv_regs(const float* triangle_uv, const float* plane, const RTCRayHit16& rh, __m512 ww,
                               __m512& u, __m512& v) {
  if (plane) return plane_uv_regs(plane, rh.ray, _mm512_cmp_ps_mask(ww, _mm512_setzero_ps(), _CMP_GT_OQ), u, v);
  uv_regs(triangle_uv, rh.hit.primID, rh.hit.u, rh.hit.v, ww, u, v);
}

// The skydome's packet step (detail::sky_packet16, in AVX-512 registers) and
// the bilinear panorama lookup of its wall lanes.
// Trilinear when f > 0: level l0 weighted 1 - f, level l1 weighted f. Returns
// the wall lanes (bits 0-15) and the ground lanes (bits 16-31).
static inline unsigned sky_regs(const detail::SkyPacketParams& p, bool sky_image, const float* dx, const float* dy,
                                const float* dz, const float* w, const detail::SkyLevel& l0,
                                const detail::SkyLevel& l1, float f, float* w_sky, float* acc_r, float* acc_g,
                                float* acc_b) {
  auto bc = [](float x) { return _mm512_set1_ps(x); };
  const __m512 zero = _mm512_setzero_ps(), one = bc(1.0f);
  const __m512 x = _mm512_loadu_ps(dx), y = _mm512_loadu_ps(dy), z = _mm512_loadu_ps(dz), ww = _mm512_loadu_ps(w);
  auto dot = [&](const float* a) { return _mm512_fmadd_ps(bc(a[2]), z, _mm512_fmadd_ps(bc(a[1]), y, _mm512_mul_ps(bc(a[0]), x))); };
  const __m512 du = dot(p.up), dn = dot(p.north), de = dot(p.east);
  const __m512 a = _mm512_fmadd_ps(de, de, _mm512_mul_ps(dn, dn));
  const __m512 b = _mm512_fmadd_ps(bc(p.oe), de, _mm512_mul_ps(bc(p.on), dn));
  const __m512 disc = _mm512_fmsub_ps(b, b, _mm512_mul_ps(a, bc(p.c)));
  const __m512 t_raw = _mm512_div_ps(_mm512_add_ps(_mm512_sub_ps(zero, b), _mm512_sqrt_ps(_mm512_max_ps(disc, zero))),
                                     _mm512_max_ps(a, bc(1e-30f)));
  const __mmask16 meets = _mm512_cmp_ps_mask(disc, zero, _CMP_GE_OQ) &
                          _mm512_cmp_ps_mask(a, _mm512_mul_ps(bc(1e-12f), _mm512_fmadd_ps(du, du, a)), _CMP_GT_OQ);
  const __m512 t = _mm512_mask_mov_ps(bc(-1.0f), meets, t_raw);
  const __m512 h = _mm512_fmadd_ps(t, du, bc(p.ou));
  const __mmask16 live = _mm512_cmp_ps_mask(ww, zero, _CMP_GT_OQ);
  const __mmask16 ahead = _mm512_cmp_ps_mask(t, zero, _CMP_GT_OQ);
  const __mmask16 wall = live & ahead & _mm512_cmp_ps_mask(h, bc(p.top), _CMP_LE_OQ) &
                         _mm512_cmp_ps_mask(h, bc(p.bottom), _CMP_GE_OQ);
  const __mmask16 above = static_cast<__mmask16>(~ahead) | _mm512_cmp_ps_mask(h, bc(p.top), _CMP_GT_OQ);
  const __mmask16 sky = live & static_cast<__mmask16>(~wall) & above & _mm512_cmp_ps_mask(du, zero, _CMP_GT_OQ);
  const __mmask16 ground = live & static_cast<__mmask16>(~wall) & static_cast<__mmask16>(~sky);
  // Gradient sky (linear in sin(elevation)) and ground colours.
  const __m512 len2 = _mm512_fmadd_ps(du, du, a);
  const __m512 s = _mm512_max_ps(zero, _mm512_div_ps(du, _mm512_sqrt_ps(_mm512_max_ps(len2, bc(1e-30f)))));
  const __mmask16 gradient = sky_image ? 0 : sky;
  _mm512_storeu_ps(w_sky, _mm512_maskz_mov_ps(sky_image ? sky : 0, ww));
  float* acc[3] = {acc_r, acc_g, acc_b};
  for (int k = 0; k < 3; ++k) {
    const __m512 grad = _mm512_fmadd_ps(bc(p.zenith[k] - p.horizon[k]), s, bc(p.horizon[k]));
    __m512 c = _mm512_mask_mov_ps(zero, gradient, grad);
    c = _mm512_mask_mov_ps(c, ground, bc(p.ground[k]));
    _mm512_storeu_ps(acc[k], _mm512_fmadd_ps(ww, c, _mm512_loadu_ps(acc[k])));
  }
  const unsigned masks = static_cast<unsigned>(wall) | (static_cast<unsigned>(ground) << 16);
  if (!wall) return masks;
  // Heading of the wall point: atan2(east, north) without libm (~1e-5 rad).
  const __m512 pe = _mm512_fmadd_ps(t, de, bc(p.oe)), pn = _mm512_fmadd_ps(t, dn, bc(p.on));
  const __m512 ae = _mm512_abs_ps(pe), an = _mm512_abs_ps(pn);
  const __m512 mx = _mm512_max_ps(ae, an), mn = _mm512_min_ps(ae, an);
  const __m512 q = _mm512_div_ps(mn, _mm512_max_ps(mx, bc(1e-30f))), q2 = _mm512_mul_ps(q, q);
  __m512 r = _mm512_fmadd_ps(bc(-0.0464964749f), q2, bc(0.15931422f));
  r = _mm512_fmsub_ps(r, q2, bc(0.327622764f));
  r = _mm512_fmadd_ps(_mm512_mul_ps(r, q2), q, q);
  r = _mm512_mask_sub_ps(r, _mm512_cmp_ps_mask(ae, an, _CMP_GT_OQ), bc(1.57079632679f), r);
  r = _mm512_mask_sub_ps(r, _mm512_cmp_ps_mask(pn, zero, _CMP_LT_OQ), bc(3.14159265359f), r);
  r = _mm512_mask_sub_ps(r, _mm512_cmp_ps_mask(pe, zero, _CMP_LT_OQ), zero, r);
  const __m512 u = _mm512_sub_ps(_mm512_mul_ps(r, bc(1.0f / 6.28318530717958647692f)), bc(p.heading0_turns));
  const __m512 v = _mm512_min_ps(_mm512_max_ps(_mm512_mul_ps(_mm512_sub_ps(h, bc(p.bottom)), bc(p.inv_height)),
                                               bc(p.v_min)), bc(p.v_max));
  const __m512 uw = _mm512_maskz_mov_ps(wall, u), vw = _mm512_maskz_mov_ps(wall, v);
  const __m512 w_wall = _mm512_maskz_mov_ps(wall, ww);
  accumulate_regs<true, true>(l0.tiles, l0.width, l0.height, l0.tiles_x, uw, vw,
                              _mm512_mul_ps(w_wall, _mm512_sub_ps(one, bc(f))), acc_r, acc_g, acc_b);
  if (f > 0)
    accumulate_regs<true, true>(l1.tiles, l1.width, l1.height, l1.tiles_x, uw, vw, _mm512_mul_ps(w_wall, bc(f)),
                                acc_r, acc_g, acc_b);
  return masks;
}

}  // namespace beeview::render::avx512
