// The AVX2 + FMA shading kernels (this file alone is compiled with -mavx2 -mfma;
// they are called only on CPUs that have both).
#include <immintrin.h>

#include <cstdint>


namespace beeview::render {
namespace {

// 2 x 8 lanes of Texture::accumulate16, texel loads as gathers.
template <bool kBilinear, bool kRepeat>
void accumulate_avx2(const std::uint32_t* tiles, int width, int height,
                                                          int tiles_x, const float* u, const float* v, const float* w,
                                                          float* acc_r, float* acc_g, float* acc_b) {
  const __m256 fw = _mm256_set1_ps(static_cast<float>(width)), fh = _mm256_set1_ps(static_cast<float>(height));
  const __m256 one = _mm256_set1_ps(1.0f), half = _mm256_set1_ps(kBilinear ? 0.5f : 0.0f);
  const __m256i iw = _mm256_set1_epi32(width), ih = _mm256_set1_epi32(height);
  const __m256i iw1 = _mm256_set1_epi32(width - 1), ih1 = _mm256_set1_epi32(height - 1);
  const __m256i zero = _mm256_setzero_si256(), m255 = _mm256_set1_epi32(0xFF), three = _mm256_set1_epi32(3);
  const __m256i vtx = _mm256_set1_epi32(tiles_x);
  auto wrap = [&](__m256i i, __m256i n, __m256i n1) {
    if (kRepeat) {
      i = _mm256_add_epi32(i, _mm256_and_si256(n, _mm256_cmpgt_epi32(zero, i)));
      return _mm256_sub_epi32(i, _mm256_and_si256(n, _mm256_cmpgt_epi32(i, n1)));
    }
    return _mm256_min_epi32(_mm256_max_epi32(i, zero), n1);
  };
  auto index = [&](__m256i i, __m256i j) {
    const __m256i tile = _mm256_add_epi32(_mm256_mullo_epi32(_mm256_srai_epi32(j, 2), vtx), _mm256_srai_epi32(i, 2));
    const __m256i in = _mm256_or_si256(_mm256_slli_epi32(_mm256_and_si256(j, three), 2), _mm256_and_si256(i, three));
    return _mm256_add_epi32(_mm256_slli_epi32(tile, 4), in);
  };
  auto gather = [&](__m256i idx) { return _mm256_i32gather_epi32(reinterpret_cast<const int*>(tiles), idx, 4); };
  auto channel = [&](__m256i t, int shift) {
    return _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(t, shift), m255));
  };
  for (int o = 0; o < 16; o += 8) {
    __m256 uu = _mm256_loadu_ps(u + o), vv = _mm256_loadu_ps(v + o);
    uu = _mm256_and_ps(uu, _mm256_cmp_ps(uu, uu, _CMP_ORD_Q));  // NaN -> 0: indices stay in range
    vv = _mm256_and_ps(vv, _mm256_cmp_ps(vv, vv, _CMP_ORD_Q));
    const __m256 k = _mm256_mul_ps(_mm256_loadu_ps(w + o), _mm256_set1_ps(1.0f / 255));
    if (kRepeat) {
      uu = _mm256_sub_ps(uu, _mm256_floor_ps(uu));
      vv = _mm256_sub_ps(vv, _mm256_floor_ps(vv));
    } else {
      uu = _mm256_min_ps(_mm256_max_ps(uu, _mm256_set1_ps(-1.0f)), _mm256_set1_ps(2.0f));
      vv = _mm256_min_ps(_mm256_max_ps(vv, _mm256_set1_ps(-1.0f)), _mm256_set1_ps(2.0f));
    }
    const __m256 x = _mm256_sub_ps(_mm256_mul_ps(uu, fw), half);
    const __m256 y = _mm256_sub_ps(_mm256_mul_ps(_mm256_sub_ps(one, vv), fh), half);
    const __m256 fx = _mm256_floor_ps(x), fy = _mm256_floor_ps(y);
    const __m256i x0 = _mm256_cvttps_epi32(fx), y0 = _mm256_cvttps_epi32(fy);
    __m256 r, g, b;
    if (kBilinear) {
      const __m256 tx = _mm256_sub_ps(x, fx), ty = _mm256_sub_ps(y, fy);
      const __m256 sx = _mm256_sub_ps(one, tx), sy = _mm256_sub_ps(one, ty);
      const __m256i i0 = wrap(x0, iw, iw1), i1 = wrap(_mm256_add_epi32(x0, _mm256_set1_epi32(1)), iw, iw1);
      const __m256i j0 = wrap(y0, ih, ih1), j1 = wrap(_mm256_add_epi32(y0, _mm256_set1_epi32(1)), ih, ih1);
      const __m256i ta = gather(index(i0, j0)), tb = gather(index(i1, j0));
      const __m256i tc = gather(index(i0, j1)), td = gather(index(i1, j1));
      const __m256 w00 = _mm256_mul_ps(_mm256_mul_ps(sx, sy), k), w10 = _mm256_mul_ps(_mm256_mul_ps(tx, sy), k);
      const __m256 w01 = _mm256_mul_ps(_mm256_mul_ps(sx, ty), k), w11 = _mm256_mul_ps(_mm256_mul_ps(tx, ty), k);
      auto blend = [&](int shift) {
        __m256 c = _mm256_mul_ps(w00, channel(ta, shift));
        c = _mm256_fmadd_ps(w10, channel(tb, shift), c);
        c = _mm256_fmadd_ps(w01, channel(tc, shift), c);
        return _mm256_fmadd_ps(w11, channel(td, shift), c);
      };
      r = blend(0), g = blend(8), b = blend(16);
    } else {
      const __m256i t = gather(index(wrap(x0, iw, iw1), wrap(y0, ih, ih1)));
      r = _mm256_mul_ps(k, channel(t, 0)), g = _mm256_mul_ps(k, channel(t, 8)), b = _mm256_mul_ps(k, channel(t, 16));
    }
    _mm256_storeu_ps(acc_r + o, _mm256_add_ps(_mm256_loadu_ps(acc_r + o), r));
    _mm256_storeu_ps(acc_g + o, _mm256_add_ps(_mm256_loadu_ps(acc_g + o), g));
    _mm256_storeu_ps(acc_b + o, _mm256_add_ps(_mm256_loadu_ps(acc_b + o), b));
  }
}

}  // namespace

void interpolate_uv16_avx2(const float* triangle_uv, const unsigned* prim_id, const float* bu, const float* bv,
                           const float* w, float* su, float* sv) {
  for (int o = 0; o < 16; o += 8) {
    const __m256 ww = _mm256_loadu_ps(w + o);
    const __m256i on = _mm256_castps_si256(_mm256_cmp_ps(ww, _mm256_setzero_ps(), _CMP_GT_OQ));
    // Lanes that are off may hold stale primitive ids: use triangle 0 there.
    const __m256i p = _mm256_and_si256(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(prim_id + o)), on);
    const __m256i base = _mm256_mullo_epi32(p, _mm256_set1_epi32(6));
    auto get = [&](int k) { return _mm256_i32gather_ps(triangle_uv + k, base, 4); };
    const __m256 b1 = _mm256_loadu_ps(bu + o), b2 = _mm256_loadu_ps(bv + o);
    const __m256 mask = _mm256_castsi256_ps(on);
    const __m256 u = _mm256_fmadd_ps(b2, get(4), _mm256_fmadd_ps(b1, get(2), get(0)));
    const __m256 v = _mm256_fmadd_ps(b2, get(5), _mm256_fmadd_ps(b1, get(3), get(1)));
    _mm256_storeu_ps(su + o, _mm256_and_ps(u, mask));
    _mm256_storeu_ps(sv + o, _mm256_and_ps(v, mask));
  }
}

// Planar-mapped uv of 16 hits (Scene::hit_uv16): the same fused multiply-adds,
// in the same order, as plane_uv_regs and the scalar form, so the same values.
void plane_uv16_avx2(const float* plane, const float* const org[3], const float* const dir[3], const float* tfar,
                     const float* w, float* su, float* sv) {
  for (int o = 0; o < 16; o += 8) {
    const __m256 t = _mm256_loadu_ps(tfar + o);
    auto rel = [&](int k) {
      return _mm256_fmadd_ps(t, _mm256_loadu_ps(dir[k] + o),
                             _mm256_sub_ps(_mm256_loadu_ps(org[k] + o), _mm256_set1_ps(plane[8 + k])));
    };
    const __m256 px = rel(0), py = rel(1), pz = rel(2);
    const __m256 on = _mm256_cmp_ps(_mm256_loadu_ps(w + o), _mm256_setzero_ps(), _CMP_GT_OQ);
    auto affine = [&](const float* a) {
      const __m256 r = _mm256_fmadd_ps(_mm256_set1_ps(a[2]), pz,
                                       _mm256_fmadd_ps(_mm256_set1_ps(a[1]), py,
                                                       _mm256_fmadd_ps(_mm256_set1_ps(a[0]), px, _mm256_set1_ps(a[3]))));
      return _mm256_and_ps(r, on);
    };
    _mm256_storeu_ps(su + o, affine(plane));
    _mm256_storeu_ps(sv + o, affine(plane + 4));
  }
}

void accumulate16_avx2(const std::uint32_t* t, int width, int height, int tiles_x, bool bilinear, bool repeat,
                       const float* u, const float* v, const float* w, float* acc_r, float* acc_g, float* acc_b) {
  if (bilinear && repeat) return accumulate_avx2<true, true>(t, width, height, tiles_x, u, v, w, acc_r, acc_g, acc_b);
  if (bilinear) return accumulate_avx2<true, false>(t, width, height, tiles_x, u, v, w, acc_r, acc_g, acc_b);
  if (repeat) return accumulate_avx2<false, true>(t, width, height, tiles_x, u, v, w, acc_r, acc_g, acc_b);
  return accumulate_avx2<false, false>(t, width, height, tiles_x, u, v, w, acc_r, acc_g, acc_b);
}

}  // namespace beeview::render
