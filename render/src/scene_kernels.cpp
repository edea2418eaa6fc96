// What the ray kernels read of a scene (scene_kernels.h): texture
// coordinates of 16 hits and their colours, in the forms each CPU runs.
#include "scene_kernels.h"

#include <cmath>

#include "sky_packet.h"

namespace beeview::render {

#if defined(__x86_64__)
void shade_packet16_filtered_avx512(const float* triangle_uv, const float* plane, const float* log2_density,
                                    const RTCRayHit16& rh, const float* log2_fp, const float* w,
                                    const detail::SkyLevel* levels, int level_count, bool repeat, float* acc_r,
                                    float* acc_g, float* acc_b);
#endif
#if defined(__x86_64__)
void interpolate_uv16_avx2(const float* triangle_uv, const unsigned* prim_id, const float* bu, const float* bv,
                           const float* w, float* su, float* sv);
void hit_uv16_avx512(const float* triangle_uv, const float* plane, const RTCRayHit16& rh, const float* w, float* su,
                     float* sv);
void plane_uv16_avx2(const float* plane, const float* const org[3], const float* const dir[3], const float* tfar,
                     const float* w, float* su, float* sv);
void shade_packet16_avx512(const float* triangle_uv, const float* plane, const RTCRayHit16& rh, const float* w,
                           const Texture& tex, bool bilinear, bool repeat, float* acc_r, float* acc_g, float* acc_b);
#endif

// Planar-mapped uv of 16 hits in plain C++: the same fused multiply-adds, in
// the same order, as plane_uv16_avx2 and plane_uv_regs, so the same values
// (UvPlane.ScalarAvx2AndAvx512FormsGiveTheSameBits).
void plane_uv16_scalar(const float* plane, const float* const org[3], const float* const dir[3], const float* tfar,
                       const float* w, float* su, float* sv) {
  for (int l = 0; l < 16; ++l) {
    const float px = std::fma(tfar[l], dir[0][l], org[0][l] - plane[8]);
    const float py = std::fma(tfar[l], dir[1][l], org[1][l] - plane[9]);
    const float pz = std::fma(tfar[l], dir[2][l], org[2][l] - plane[10]);
    const float u = std::fma(plane[2], pz, std::fma(plane[1], py, std::fma(plane[0], px, plane[3])));
    const float v = std::fma(plane[6], pz, std::fma(plane[5], py, std::fma(plane[4], px, plane[7])));
    su[l] = w[l] > 0 ? u : 0.0f;
    sv[l] = w[l] > 0 ? v : 0.0f;
  }
}

namespace detail {

void SceneKernels::accumulate16_filtered(unsigned geom_id, const RTCRayHit16& hits, const float* log2_footprint_m,
                                  const float* w, float* acc_r, float* acc_g, float* acc_b) const {
  TextureWrap wrap;
  const Texture* tex = packet_texture(geom_id, wrap);
  const Scene::Mesh& m = scene_.meshes_[geom_id];
#if defined(__x86_64__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  const int t = scene_.materials_[m.material].texture;
  if (avx512 && static_cast<std::size_t>(t) < scene_.mip_views_.size() && !scene_.mip_views_[t].empty())
    return shade_packet16_filtered_avx512(m.triangle_uv.data(), uv_plane(geom_id), m.log2_density.data(), hits,
                                          log2_footprint_m, w, scene_.mip_views_[t].data(),
                                          static_cast<int>(scene_.mip_views_[t].size()), wrap == TextureWrap::Repeat,
                                          acc_r, acc_g, acc_b);
#endif
  alignas(64) float su[16], sv[16], lod[16];
  hit_uv16(geom_id, hits, w, su, sv);
  for (int l = 0; l < 16; ++l) lod[l] = w[l] > 0 ? log2_footprint_m[l] + m.log2_density[hits.hit.primID[l]] : 0.0f;
  tex->accumulate16_lod(su, sv, lod, w, wrap, acc_r, acc_g, acc_b);
}

void SceneKernels::accumulate16(unsigned geom_id, const RTCRayHit16& hits, const float* w, float* acc_r, float* acc_g,
                         float* acc_b) const {
  TextureWrap wrap;
  const Texture* tex = packet_texture(geom_id, wrap);
#if defined(__x86_64__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (avx512)
    return shade_packet16_avx512(scene_.meshes_[geom_id].triangle_uv.data(), uv_plane(geom_id), hits, w, *tex,
                                 scene_.filter_ != TextureFilter::Nearest, wrap == TextureWrap::Repeat, acc_r, acc_g,
                                 acc_b);
#endif
  alignas(64) float su[16], sv[16];
  hit_uv16(geom_id, hits, w, su, sv);
  tex->accumulate16(su, sv, w, scene_.filter_, wrap, acc_r, acc_g, acc_b);
}

void SceneKernels::hit_uv16(unsigned geom_id, const RTCRayHit16& hits, const float* w, float* su, float* sv) const {
  const Scene::Mesh& m = scene_.meshes_[geom_id];
  const float* plane = uv_plane(geom_id);
#if defined(__x86_64__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (avx512) return hit_uv16_avx512(m.triangle_uv.data(), plane, hits, w, su, sv);
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#endif
  if (plane) {
    const RTCRay16& r = hits.ray;
    const float* org[3] = {r.org_x, r.org_y, r.org_z};
    const float* dir[3] = {r.dir_x, r.dir_y, r.dir_z};
#if defined(__x86_64__)
    if (avx2) return plane_uv16_avx2(plane, org, dir, r.tfar, w, su, sv);
#endif
    return plane_uv16_scalar(plane, org, dir, r.tfar, w, su, sv);
  }
#if defined(__x86_64__)
  if (avx2) return interpolate_uv16_avx2(m.triangle_uv.data(), hits.hit.primID, hits.hit.u, hits.hit.v, w, su, sv);
#endif
  for (int l = 0; l < 16; ++l) {
    su[l] = sv[l] = 0.0f;
    if (!(w[l] > 0)) continue;
    const float* t = &m.triangle_uv[6 * static_cast<std::size_t>(hits.hit.primID[l])];
    su[l] = t[0] + hits.hit.u[l] * t[2] + hits.hit.v[l] * t[4];
    sv[l] = t[1] + hits.hit.u[l] * t[3] + hits.hit.v[l] * t[5];
  }
}

}  // namespace detail
}  // namespace beeview::render
