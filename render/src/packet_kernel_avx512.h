// The AVX-512 kernels' fused packet steps (Avx512Isa, kernels.h), which
// PacketShader (packet_kernel.h) calls in place of the general ones:
// the skydome step and the hits on textured meshes, in registers. Only for
// render_kernels_avx512.cpp, where the target is AVX-512.
#pragma once

#include "avx512_packet.h"
#include "kernel_deps.h"

namespace beeview::render::kernels {

// Skydome::shade16's AVX-512 step (same colours) for a skydome without a
// sky image: returns its lane masks.
BEEVIEW_KERNEL_INLINE unsigned fused_sky(Avx512Isa, const detail::SkyPacketParams& p, const float* dx, const float* dy,
                                         const float* dz, const float* w, const detail::SkyLevel& l0,
                                         const detail::SkyLevel& l1, float f, float* acc_r, float* acc_g,
                                         float* acc_b) {
  alignas(64) float w_sky[16];
  return avx512::sky_regs(p, false, dx, dy, dz, w, l0, l1, f, w_sky, acc_r, acc_g, acc_b);
}

// The hit lanes in todo on fully textured meshes, mesh by mesh: uv and
// texels in registers, the same arithmetic as Scene::accumulate16, so the
// same colours. Stops at the first mesh without a texture; returns the lanes
// left (that mesh's and the rest) for the general loop.
BEEVIEW_KERNEL_INLINE unsigned fused_textured_hits(Avx512Isa, const Scene& scene, const RTCRayHit16& rh,
                                                   const float* w, unsigned todo, float* acc_r, float* acc_g,
                                                   float* acc_b) {
  const unsigned* gid = rh.hit.geomID;
  const __m512i gids = _mm512_loadu_si512(gid);
  const bool bilinear = scene.filter() != TextureFilter::Nearest;
  while (todo) {
    const unsigned g0 = gid[__builtin_ctz(todo)];
    TextureWrap wrap;
    const Texture* tex = detail::SceneKernels(scene).packet_texture(g0, wrap);
    if (!tex) break;
    const __mmask16 on = _mm512_mask_cmpeq_epi32_mask(static_cast<__mmask16>(todo), gids,
                                                      _mm512_set1_epi32(static_cast<int>(g0)));
    todo &= ~static_cast<unsigned>(on);
    const __m512 ww = _mm512_maskz_loadu_ps(on, w);
    __m512 u, v;
    avx512::hit_uv_regs(detail::SceneKernels(scene).triangle_uv(g0), detail::SceneKernels(scene).uv_plane(g0), rh, ww,
                        u, v);
    avx512::lookup_regs(*tex, bilinear, wrap == TextureWrap::Repeat, u, v, ww, acc_r, acc_g, acc_b);
  }
  return todo;
}

}  // namespace beeview::render::kernels
