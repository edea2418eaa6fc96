// The AVX-512 shading kernels (this file alone is compiled with -mavx512f;
// they are called only on CPUs that have it): one packet = one register.
#include <immintrin.h>

#include <algorithm>
#include <cstdint>

#include <embree3/rtcore_ray.h>

#include "avx512_packet.h"
#include "sky_packet.h"

namespace beeview::render {

// uv interpolation and texture lookup of a packet in one pass.
void shade_packet16_avx512(const float* triangle_uv, const float* plane, const RTCRayHit16& rh, const float* w,
                           const Texture& tex, bool bilinear, bool repeat, float* acc_r, float* acc_g, float* acc_b) {
  const __m512 ww = _mm512_loadu_ps(w);
  __m512 u, v;
  avx512::hit_uv_regs(triangle_uv, plane, rh, ww, u, v);
  avx512::lookup_regs(tex, bilinear, repeat, u, v, ww, acc_r, acc_g, acc_b);
}

// Filtered (trilinear, mip-mapped) lookups of a packet in one pass: uv,
// level of detail = log2 footprint (m) + the triangle's log2 texels per metre,
// then one bilinear packet lookup per mip level that some lane reads (usually
// one or two: the rays of a packet have similar footprints).
void shade_packet16_filtered_avx512(const float* triangle_uv, const float* plane, const float* log2_density,
                                    const RTCRayHit16& rh, const float* log2_fp, const float* w,
                                    const detail::SkyLevel* levels, int level_count, bool repeat, float* acc_r,
                                    float* acc_g, float* acc_b) {
  const __m512 ww = _mm512_loadu_ps(w);
  const __mmask16 on = _mm512_cmp_ps_mask(ww, _mm512_setzero_ps(), _CMP_GT_OQ);
  if (!on) return;
  __m512 u, v;
  avx512::hit_uv_regs(triangle_uv, plane, rh, ww, u, v);
  const __m512i prim = _mm512_loadu_si512(rh.hit.primID);
  const __m512 density = _mm512_mask_i32gather_ps(_mm512_setzero_ps(), on, prim, log2_density, 4);
  const __m512 lod = _mm512_add_ps(_mm512_loadu_ps(log2_fp), density);
  // Level l0 = clamp(floor(lod), 0, top), weight 1 - f; level l0 + 1 weight f.
  const float top = static_cast<float>(level_count - 1);
  const __m512 clamped = _mm512_min_ps(_mm512_max_ps(lod, _mm512_setzero_ps()), _mm512_set1_ps(top));
  const __m512 fl = _mm512_roundscale_ps(clamped, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
  const __m512 f = _mm512_sub_ps(clamped, fl);
  const __m512i l0 = _mm512_cvttps_epi32(fl);
  const int lo = _mm512_mask_reduce_min_epi32(on, l0);
  const int hi = std::min(_mm512_mask_reduce_max_epi32(on, l0) + 1, level_count - 1);
  const __m512 w0 = _mm512_mul_ps(ww, _mm512_sub_ps(_mm512_set1_ps(1.0f), f)), w1 = _mm512_mul_ps(ww, f);
  for (int k = lo; k <= hi; ++k) {
    const __m512i kk = _mm512_set1_epi32(k);
    const __mmask16 at0 = on & _mm512_cmpeq_epi32_mask(l0, kk);
    const __mmask16 at1 = on & _mm512_cmpeq_epi32_mask(_mm512_add_epi32(l0, _mm512_set1_epi32(1)), kk);
    if (!(at0 | at1)) continue;
    const __m512 wk = _mm512_add_ps(_mm512_maskz_mov_ps(at0, w0), _mm512_maskz_mov_ps(at1, w1));
    if (!_mm512_cmp_ps_mask(wk, _mm512_setzero_ps(), _CMP_GT_OQ)) continue;
    const detail::SkyLevel& L = levels[k];
    if (L.packed && repeat)
      avx512::accumulate_regs<true, true, true>(L.packed, L.width, L.height, L.tiles_x, u, v, wk, acc_r, acc_g, acc_b);
    else if (L.packed)
      avx512::accumulate_regs<true, false, true>(L.packed, L.width, L.height, L.tiles_x, u, v, wk, acc_r, acc_g, acc_b);
    else if (repeat)
      avx512::accumulate_regs<true, true>(L.tiles, L.width, L.height, L.tiles_x, u, v, wk, acc_r, acc_g, acc_b);
    else
      avx512::accumulate_regs<true, false>(L.tiles, L.width, L.height, L.tiles_x, u, v, wk, acc_r, acc_g, acc_b);
  }
}

void hit_uv16_avx512(const float* triangle_uv, const float* plane, const RTCRayHit16& rh, const float* w, float* su,
                     float* sv) {
  __m512 u, v;
  avx512::hit_uv_regs(triangle_uv, plane, rh, _mm512_loadu_ps(w), u, v);
  _mm512_storeu_ps(su, u);
  _mm512_storeu_ps(sv, v);
}

void accumulate16_avx512(const std::uint32_t* t, const std::uint8_t* packed, int width, int height, int tiles_x,
                         bool bilinear, bool repeat, const float* u, const float* v, const float* w, float* acc_r,
                         float* acc_g, float* acc_b) {
  if (packed)
    return avx512::lookup_regs<true>(packed, width, height, tiles_x, bilinear, repeat, _mm512_loadu_ps(u),
                                     _mm512_loadu_ps(v), _mm512_loadu_ps(w), acc_r, acc_g, acc_b);
  avx512::lookup_regs<false>(t, width, height, tiles_x, bilinear, repeat, _mm512_loadu_ps(u), _mm512_loadu_ps(v),
                             _mm512_loadu_ps(w), acc_r, acc_g, acc_b);
}

// The skydome's packet step (avx512::sky_regs in avx512_packet.h).
unsigned sky_shade16_avx512(const detail::SkyPacketParams& p, bool sky_image, const float* dx, const float* dy,
                            const float* dz, const float* w, const detail::SkyLevel& l0, const detail::SkyLevel& l1,
                            float f, float* w_sky, float* acc_r, float* acc_g, float* acc_b) {
  return avx512::sky_regs(p, sky_image, dx, dy, dz, w, l0, l1, f, w_sky, acc_r, acc_g, acc_b);
}

}  // namespace beeview::render
