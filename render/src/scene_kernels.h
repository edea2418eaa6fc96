// The scene as the ray kernels see it (packet_kernel.h, the packet
// shaders): Embree's BVH, the per-triangle texture coordinates, the planar
// mappings and the 16-lane texture lookups. Internal to the renderer: the
// public Scene (beeview/render/scene.h) names no Embree type.
#pragma once

#include <embree3/rtcore.h>

#include "beeview/render/scene.h"
#include "scene_impl.h"

namespace beeview::render {

// Planar-mapped uv of 16 hits: plain C++ (scene_kernels.cpp) and AVX2
// (kernels_avx2.cpp, only where the CPU has AVX2 and FMA). The same fused
// multiply-adds in the same order, so the same bits.
void plane_uv16_scalar(const float* plane, const float* const org[3], const float* const dir[3], const float* tfar,
                       const float* w, float* su, float* sv);
#if defined(__x86_64__)
void plane_uv16_avx2(const float* plane, const float* const org[3], const float* const dir[3], const float* tfar,
                     const float* w, float* su, float* sv);
#endif

namespace detail {

class SceneKernels {
 public:
  explicit SceneKernels(const Scene& scene) : scene_(scene) {}

  // (The accessors are inline: the kernels call them for every packet.)
  RTCScene embree() const { return scene_.impl_->scene; }
  // The texture of mesh geom_id if every one of its triangles has texture
  // coordinates (wrap set too), else nullptr.
  const Texture* packet_texture(unsigned geom_id, TextureWrap& wrap) const {
    const Scene::Mesh& m = scene_.meshes_[geom_id];
    const Material& mat = scene_.materials_[m.material];
    wrap = mat.wrap;
    return (m.full_uv && mat.texture >= 0) ? &scene_.textures_[mat.texture] : nullptr;
  }
  // The material index of mesh geom_id.
  int material_of(unsigned geom_id) const { return scene_.meshes_[geom_id].material; }
  // Per-triangle texture coordinates of mesh geom_id (u0, v0, u1 - u0, v1 - v0,
  // u2 - u0, v2 - v0 per triangle; empty unless the mesh has a packet_texture).
  const float* triangle_uv(unsigned geom_id) const { return scene_.meshes_[geom_id].triangle_uv.data(); }
  // The planar mapping of mesh geom_id, or nullptr: 12 floats a_u[3], u_c,
  // a_v[3], v_c, c[3], 0, with u = a_u . (p - c) + u_c and v likewise, p a
  // point on the mesh in scene-local metres, c the mesh's centroid there,
  // a_u, a_v in uv per metre. Exact to 1/256 texel (of the larger side of
  // level 0) at every corner, evaluated in float as the kernels do.
  const float* uv_plane(unsigned geom_id) const {
    const Scene::Mesh& m = scene_.meshes_[geom_id];
    return m.uv_plane ? m.uv_plane->data() : nullptr;
  }
  // Texture coordinates of 16 hits on mesh geom_id (which must have a
  // packet_texture): from the hit point (org + tfar dir) on planar-mapped
  // meshes (uv_plane), else interpolated from the triangle's corners with
  // Embree's barycentrics. Lanes with w > 0 must be hits on geom_id, with
  // org, dir (any length), tfar, primID, u, v as rtcIntersect16 left them;
  // lanes with w <= 0 are ignored (their output is 0). Not clamped to the
  // triangle: planar uv of a hit just outside an edge (float) extrapolate.
  void hit_uv16(unsigned geom_id, const RTCRayHit16& hits, const float* w, float* su, float* sv) const;
  // acc[c][l] += w[l] * colour of hit l, for 16 hits on mesh geom_id (which
  // must have a packet_texture); lanes with w <= 0 are ignored.
  void accumulate16(unsigned geom_id, const RTCRayHit16& hits, const float* w, float* acc_r, float* acc_g,
                    float* acc_b) const;
  // Filtered form of accumulate16 (needs Scene::set_filter(Filtered)): each
  // hit's lookup covers 2^log2_footprint_m[l] metres on the surface
  // (trilinear, mip level from the triangle's texel density).
  void accumulate16_filtered(unsigned geom_id, const RTCRayHit16& hits, const float* log2_footprint_m, const float* w,
                             float* acc_r, float* acc_g, float* acc_b) const;

 private:
  const Scene& scene_;
};

}  // namespace detail
}  // namespace beeview::render
