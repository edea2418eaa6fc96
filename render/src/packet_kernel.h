// The 16-ray packets of the render kernels and their shading, shared by the
// bee-view and the camera kernels (eye_kernel.h, camera_kernel.h). Every
// template here takes the instruction-set tag Isa (kernels.h).
#pragma once

#include "kernel_deps.h"

namespace beeview::render::kernels {

// The effects a kernel is specialised for: kSky, misses see the skydome;
// kFiltered, ray-cone filtered texture lookups; kSun, Lambert shading with
// shadow rays; kHaze, distance haze; kReceptors, every colour mapped to
// receptor signals (ReceptorMaps) before it is weighted. An effect whose
// flag is false is not in the instantiated code at all.
template <bool Sky, bool Filtered, bool Sun, bool Haze, bool Receptors = false>
struct EffectSet {
  static constexpr bool kSky = Sky, kFiltered = Filtered, kSun = Sun, kHaze = Haze, kReceptors = Receptors;
  static constexpr bool kPerLane = Sun || Haze || Receptors;  // effects that need each hit's own colour
};

// out = map (r, g, b, 1), the three rows of a ReceptorMap, of the colour
// decoded from sRGB to linear first (IEC 61966-2-1): textures, vertex
// colours and Kd hold display values, the spectral model linear reflectance.
inline float srgb_to_linear(float c) {
  return c <= 0.04045f ? c * (1.0f / 12.92f) : std::pow((c + 0.055f) * (1.0f / 1.055f), 2.4f);
}
inline void apply_receptor_map(const float* m, float r, float g, float b, float& o0, float& o1, float& o2) {
  r = srgb_to_linear(r), g = srgb_to_linear(g), b = srgb_to_linear(b);
  o0 = m[0] * r + m[1] * g + m[2] * b + m[3];
  o1 = m[4] * r + m[5] * g + m[6] * b + m[7];
  o2 = m[8] * r + m[9] * g + m[10] * b + m[11];
}

// One thread's tracing state: flush-to-zero and denormals-are-zero set
// (denormals slow Embree's traversal; one MXCSR write per task) and a
// coherent intersection context. The thread's floating-point mode is given
// back when the task ends: the caller's thread (a Python interpreter, an
// agent's own arithmetic) must not be left flushing its denormals to zero.
template <class Isa>
struct TraceContext {
  RTCIntersectContext ctx;
  TraceContext() : saved_csr_(_mm_getcsr()) {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  }
  ~TraceContext() { _mm_setcsr(saved_csr_); }
  TraceContext(const TraceContext&) = delete;
  TraceContext& operator=(const TraceContext&) = delete;

 private:
  unsigned int saved_csr_;
};

// A 16-wide packet. Fields Embree does not write (origin, tnear, time, mask,
// flags) are set once per ommatidium / tile; per packet only the directions
// and the fields Embree overwrites (tfar, hit ids) are reset, in loops the
// compiler vectorises.
template <class Isa>
struct Packet {
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[16];

  void set_origin(float ox, float oy, float oz) {
    for (int l = 0; l < 16; ++l) {
      rh.ray.org_x[l] = ox;
      rh.ray.org_y[l] = oy;
      rh.ray.org_z[l] = oz;
      rh.ray.tnear[l] = 0.0f;
      rh.ray.time[l] = 0.0f;
      rh.ray.mask[l] = 0xFFFFFFFFu;
      rh.ray.id[l] = static_cast<unsigned>(l);
      rh.ray.flags[l] = 0;
    }
  }
  // Resets the per-packet fields; lanes >= used are switched off.
  void reset(int used) {
    for (int l = 0; l < 16; ++l) {
      rh.ray.tfar[l] = std::numeric_limits<float>::infinity();
      rh.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][l] = RTC_INVALID_GEOMETRY_ID;
      valid[l] = l < used ? -1 : 0;
    }
  }
  void set_dir(int l, float dx, float dy, float dz) {
    rh.ray.dir_x[l] = dx;
    rh.ray.dir_y[l] = dy;
    rh.ray.dir_z[l] = dz;
  }
  void intersect(const Scene& scene, TraceContext<Isa>& t) {
    rtcIntersect16(valid, detail::SceneKernels(scene).embree(), &t.ctx, &rh);
  }
};

// The skydome as the miss rays of one origin see it (null skydome: misses
// add their weight to the per-lane `miss` sums, which become the background).
template <class Isa>
struct Miss {
  const Skydome* skydome;
  Skydome::PacketParams params{};
  detail::SkyPacketParams unpacked{};  // the same parameters, for the fused AVX-512 step
  Miss(const Skydome* sky, const Eigen::Vector3d& origin_world) : skydome(sky) {
    if (!sky) return;
    const Eigen::Vector3d o = origin_world - sky->centre();
    const float o_rel[3] = {static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z())};
    params = sky->packet_params(o_rel);
    static_assert(sizeof(unpacked) <= sizeof(params.data), "SkyPacketParams must fit Skydome::PacketParams");
    std::memcpy(&unpacked, params.data, sizeof unpacked);
  }
};

// Per-lane sums of one ommatidium (or pixel) and the colour they make.
template <class Isa>
struct Sums {
  alignas(64) float r[16] = {}, g[16] = {}, b[16] = {}, miss[16] = {};
  void clear() {
    for (int l = 0; l < 16; ++l) r[l] = g[l] = b[l] = miss[l] = 0;
  }
  Rgb colour(const Rgb& background) const {
    double cr = 0, cg = 0, cb = 0, m = 0;
    for (int l = 0; l < 16; ++l) cr += r[l], cg += g[l], cb += b[l], m += miss[l];
    return {static_cast<float>(cr + m * background.r), static_cast<float>(cg + m * background.g),
            static_cast<float>(cb + m * background.b)};
  }
};

// Per-packet shading inputs that do not change between the packets of an
// ommatidium (or a camera tile).
template <class Isa>
struct ShadeContext {
  const Scene* scene;
  const Miss<Isa>* miss;
  float sun[3];          // unit, towards the sun (BVH frame = scene axes)
  float ambient;         // sun: light in shadow
  bool shadows;          // sun: trace shadow rays
  float haze_inv_m;      // 1 / haze distance
  Rgb haze_colour;
  float spread_rad;      // filtered lookups: width of one ray's share of the cone
  float sky_lod;         // wall lookup lod (0 unless filtered); set by set_sky_lod with ...
  detail::SkyLevel sky_l0, sky_l1;  // ... the panorama levels it reads
  float sky_f;                      // ... and the weight of sky_l1
  const ReceptorMap* material_maps;  // receptors: one map per scene material
  const float* wall_map;             // receptors: the skydome's wall and the ground below it
  const float* sky_map;              // receptors: the sky (and the haze colour, mapped in make)

  static ShadeContext make(const Scene& scene, const Miss<Isa>& miss, const Effects& fx) {
    ShadeContext c{};
    c.scene = &scene;
    c.miss = &miss;
    if (fx.receptors) {
      c.material_maps = fx.receptors->materials.data();
      c.wall_map = fx.receptors->wall.m.data();
      c.sky_map = fx.receptors->sky.m.data();
    }
    if (fx.sun) {
      const Eigen::Vector3d s = fx.sun->direction.normalized();
      for (int k = 0; k < 3; ++k) c.sun[k] = static_cast<float>(s[k]);
      c.ambient = static_cast<float>(fx.sun->ambient);
      c.shadows = fx.sun->shadows;
    }
    if (fx.haze) {
      c.haze_inv_m = static_cast<float>(1.0 / fx.haze->distance_m);
      c.haze_colour = fx.haze->colour;
      if (fx.receptors) {  // haze is airlight: mapped as the sky is
        const Rgb h = c.haze_colour;
        apply_receptor_map(c.sky_map, h.r, h.g, h.b, c.haze_colour.r, c.haze_colour.g, c.haze_colour.b);
      }
    }
    if (miss.skydome) c.set_sky_lod(0.0f);
    return c;
  }
  // The wall's lookup level of detail and the panorama levels it reads.
  void set_sky_lod(float lod) {
    sky_lod = lod;
    const Skydome& sky = *miss->skydome;
    int k0, k1;
    sky.wall_levels(lod, k0, k1, sky_f);
    sky_l0 = detail::level_view(sky.panorama().level(k0));
    sky_l1 = detail::level_view(sky.panorama().level(k1));
  }
};

// log2(x) for x > 0 to ~0.01 (exponent bits plus a quadratic on the
// mantissa): enough to choose a mip level, without a libm call.
template <class Isa>
inline float fast_log2(float x) {
  std::uint32_t b;
  std::memcpy(&b, &x, 4);
  const float e = static_cast<float>(static_cast<int>(b >> 23) - 127);
  b = (b & 0x7FFFFFu) | 0x3F800000u;
  float m;
  std::memcpy(&m, &b, 4);
  const float t = m - 1.0f;
  return e + t * (1.3465557f - 0.3465557f * t);
}

// Ray-cone footprint: a filtered lookup covers the ray's share of the
// acceptance cone (spread_rad wide) where it meets the surface.
constexpr float kFootprintScale = 1.0f;

// The shading of one 16-ray packet for the effect set Fx.
template <class Isa, class Fx>
class PacketShader {
 public:
  struct Result {
    unsigned sky_masks = 0;  // skydome lanes: wall (bits 0-15), ground below it (bits 16-31)
    int shadow_rays = 0;     // shadow rays traced
  };

  // The lanes of one packet shaded into per-lane accumulators acc_*[l] +=
  // w[l] * colour(l); misses without skydome add their weight to miss[l].
  static Result shade(const ShadeContext<Isa>& c, RTCRayHit16& rh, const float* w, int used, float* acc_r,
                      float* acc_g, float* acc_b, float* miss, RTCIntersectContext* ctx) {
    Result res;
    res.sky_masks = shade_misses(c, rh, w, acc_r, acc_g, acc_b, miss);
    // Hits, one mesh at a time (usually one per packet).
    const unsigned* gid = rh.hit.geomID;
    unsigned todo = 0;
    for (int l = 0; l < used; ++l) todo |= static_cast<unsigned>(gid[l] != RTC_INVALID_GEOMETRY_ID) << l;
    if (!todo) return res;
    if constexpr (Isa::kAvx512 && !Fx::kFiltered && !Fx::kPerLane) {
      // Hits on fully textured meshes (nearly all packets: usually one mesh):
      // uv and texels in registers, mesh by mesh; the same arithmetic as
      // Scene::accumulate16, so the same colours. A mesh without a texture
      // leaves its lanes (and the rest) to the general loop below.
      todo = fused_textured_hits(Isa{}, *c.scene, rh, w, todo, acc_r, acc_g, acc_b);
      if (!todo) return res;
    }
    alignas(64) float log2_fp[16];
    if constexpr (Fx::kFiltered) footprints(c, rh, log2_fp);
    // Per-lane colours (effects) or weighted sums (no effects).
    if constexpr (Fx::kPerLane) {
      alignas(64) float cr[16] = {}, cg[16] = {}, cb[16] = {};
      shade_meshes(*c.scene, rh, w, todo, log2_fp, cr, cg, cb);
      if constexpr (Fx::kReceptors) map_hits(c, rh, todo, cr, cg, cb);
      res.shadow_rays = apply_effects(c, rh, w, used, cr, cg, cb, acc_r, acc_g, acc_b, ctx);
    } else {
      shade_meshes(*c.scene, rh, w, todo, log2_fp, acc_r, acc_g, acc_b);
    }
    return res;
  }

 private:
  // Misses: the skydome (kSky) or the per-lane miss weights. Returns the
  // skydome's lane masks.
  static BEEVIEW_KERNEL_INLINE unsigned shade_misses(const ShadeContext<Isa>& c, RTCRayHit16& rh, const float* w,
                                                     float* acc_r, float* acc_g, float* acc_b, float* miss) {
    const unsigned* gid = rh.hit.geomID;
    alignas(64) float mw[16];
    bool any_miss = false;
    for (int l = 0; l < 16; ++l) {
      mw[l] = gid[l] == RTC_INVALID_GEOMETRY_ID ? w[l] : 0.0f;
      any_miss |= mw[l] > 0;
    }
    if (!any_miss) return 0;
    if constexpr (Fx::kReceptors) {
      if constexpr (Fx::kSky) return receptor_misses(c, rh, w, mw, acc_r, acc_g, acc_b);
      for (int l = 0; l < 16; ++l) miss[l] += mw[l];  // the background: mapped by the kernel's caller
      return 0;
    } else if constexpr (Fx::kSky) {
      const Skydome& sky = *c.miss->skydome;
      if constexpr (Isa::kAvx512) {
        // Skydome::shade16's AVX-512 step, inlined (same colours).
        if (!sky.has_sky_image())
          return fused_sky(Isa{}, c.miss->unpacked, rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z, mw, c.sky_l0,
                           c.sky_l1, c.sky_f, acc_r, acc_g, acc_b);
      }
      return sky.shade16(c.miss->params, rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z, mw, acc_r, acc_g, acc_b,
                         c.sky_lod);
    } else {
      for (int l = 0; l < 16; ++l) miss[l] += mw[l];
      return 0;
    }
  }

  // Receptors: the skydome's colour of every miss lane (weight 1), mapped
  // with the wall's map (wall and the ground below it) or the sky's, then
  // weighted into acc_*. Returns the skydome's lane masks.
  static BEEVIEW_KERNEL_INLINE unsigned receptor_misses(const ShadeContext<Isa>& c, RTCRayHit16& rh, const float* w,
                                                        const float* mw, float* acc_r, float* acc_g, float* acc_b) {
    alignas(64) float one[16], sr[16] = {}, sg[16] = {}, sb[16] = {};
    for (int l = 0; l < 16; ++l) one[l] = mw[l] > 0 ? 1.0f : 0.0f;
    const Skydome& sky = *c.miss->skydome;
    const unsigned masks =
        sky.shade16(c.miss->params, rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z, one, sr, sg, sb, c.sky_lod);
    for (int l = 0; l < 16; ++l) {
      if (!(mw[l] > 0)) continue;
      const bool wall = ((masks >> l) & 1u) || ((masks >> (16 + l)) & 1u);
      float o0, o1, o2;
      apply_receptor_map(wall ? c.wall_map : c.sky_map, sr[l], sg[l], sb[l], o0, o1, o2);
      acc_r[l] += w[l] * o0, acc_g[l] += w[l] * o1, acc_b[l] += w[l] * o2;
    }
    return masks;
  }

  // Receptors: the per-lane colours of the hits in todo through their
  // material's map, in place.
  static BEEVIEW_KERNEL_INLINE void map_hits(const ShadeContext<Isa>& c, const RTCRayHit16& rh, unsigned todo, float* cr,
                                             float* cg, float* cb) {
    const detail::SceneKernels sk(*c.scene);
    for (int l = 0; l < 16; ++l) {
      if (!((todo >> l) & 1u)) continue;
      const float* m = c.material_maps[sk.material_of(rh.hit.geomID[l])].m.data();
      apply_receptor_map(m, cr[l], cg[l], cb[l], cr[l], cg[l], cb[l]);
    }
  }

  // Filtered lookups: log2 of each hit's footprint (m) = spread x t /
  // sqrt(|cos incidence|), cos from the geometric normal.
  static BEEVIEW_KERNEL_INLINE void footprints(const ShadeContext<Isa>& c, const RTCRayHit16& rh, float* log2_fp) {
    for (int l = 0; l < 16; ++l) {
      const float nx = rh.hit.Ng_x[l], ny = rh.hit.Ng_y[l], nz = rh.hit.Ng_z[l];
      const float dn = nx * rh.ray.dir_x[l] + ny * rh.ray.dir_y[l] + nz * rh.ray.dir_z[l];
      const float n2 = nx * nx + ny * ny + nz * nz;
      const float cos2 = std::fmax(dn * dn / std::fmax(n2, 1e-30f), 1e-4f);  // |d| = 1
      const float t = std::fmax(rh.ray.tfar[l], 1e-6f);
      log2_fp[l] = fast_log2<Isa>(kFootprintScale * c.spread_rad * t) - 0.25f * fast_log2<Isa>(cos2);
    }
  }

  // The hit lanes in todo, mesh by mesh: out_*[l] += weight x texture (or
  // material) colour, the weight w[l], or 1 with per-lane effects.
  static BEEVIEW_KERNEL_INLINE void shade_meshes(const Scene& scene, RTCRayHit16& rh, const float* w, unsigned todo,
                                                 const float* log2_fp, float* out_r, float* out_g, float* out_b) {
    const unsigned* gid = rh.hit.geomID;
    alignas(64) float gw[16];
    while (todo) {
      const unsigned g = gid[__builtin_ctz(todo)];
      unsigned mask = 0;
      for (int l = 0; l < 16; ++l) mask |= static_cast<unsigned>(((todo >> l) & 1u) && gid[l] == g) << l;
      todo &= ~mask;
      for (int l = 0; l < 16; ++l) gw[l] = (mask >> l) & 1u ? (Fx::kPerLane ? 1.0f : w[l]) : 0.0f;
      TextureWrap wrap;
      if (detail::SceneKernels(scene).packet_texture(g, wrap)) {
        if constexpr (Fx::kFiltered)
          detail::SceneKernels(scene).accumulate16_filtered(g, rh, log2_fp, gw, out_r, out_g, out_b);
        else
          detail::SceneKernels(scene).accumulate16(g, rh, gw, out_r, out_g, out_b);
      } else {
        for (int l = 0; l < 16; ++l)
          if ((mask >> l) & 1u) {
            const Rgb col = scene.shade(g, rh.hit.primID[l], rh.hit.u[l], rh.hit.v[l]);
            out_r[l] += gw[l] * col.r, out_g[l] += gw[l] * col.g, out_b[l] += gw[l] * col.b;
          }
      }
    }
  }

  // Sun and haze on the per-lane colours c*, into acc_*. Branch-free lane
  // loops (they vectorise); hit = 1 for lanes that hit. Returns the shadow
  // rays traced.
  static BEEVIEW_KERNEL_INLINE int apply_effects(const ShadeContext<Isa>& c, RTCRayHit16& rh, const float* w, int used,
                                                 const float* cr, const float* cg, const float* cb, float* acc_r,
                                                 float* acc_g, float* acc_b, RTCIntersectContext* ctx) {
    const unsigned* gid = rh.hit.geomID;
    int shadow_rays = 0;
    alignas(64) float hit[16], light[16];
    for (int l = 0; l < 16; ++l) {
      hit[l] = (l < used && gid[l] != RTC_INVALID_GEOMETRY_ID) ? 1.0f : 0.0f;
      light[l] = 1.0f;
    }
    if constexpr (Fx::kSun) shadow_rays = sun_light(c, rh, hit, light, ctx);
    for (int l = 0; l < 16; ++l) {
      const float k = w[l] * hit[l] * light[l];
      if constexpr (Fx::kHaze) {
        const float tr = std::exp(std::fmax(-rh.ray.tfar[l] * c.haze_inv_m, -80.0f)), kh = w[l] * hit[l] * (1 - tr);
        acc_r[l] += k * tr * cr[l] + kh * c.haze_colour.r;
        acc_g[l] += k * tr * cg[l] + kh * c.haze_colour.g;
        acc_b[l] += k * tr * cb[l] + kh * c.haze_colour.b;
      } else {
        acc_r[l] += k * cr[l], acc_g[l] += k * cg[l], acc_b[l] += k * cb[l];
      }
    }
    return shadow_rays;
  }

  // Lambert, two-sided (the normal turned towards the viewer), and one
  // shadow ray per lit hit, from just above the surface towards the sun.
  // Returns the shadow rays traced.
  static BEEVIEW_KERNEL_INLINE int sun_light(const ShadeContext<Isa>& c, const RTCRayHit16& rh, const float* hit,
                                             float* light, RTCIntersectContext* ctx) {
    int shadow_rays = 0;
    alignas(64) float nx[16], ny[16], nz[16];
    for (int l = 0; l < 16; ++l) {
      const float gx = rh.hit.Ng_x[l], gy = rh.hit.Ng_y[l], gz = rh.hit.Ng_z[l];
      const float facing = gx * rh.ray.dir_x[l] + gy * rh.ray.dir_y[l] + gz * rh.ray.dir_z[l];
      const float inv = (facing > 0 ? -1.0f : 1.0f) / std::sqrt(std::fmax(gx * gx + gy * gy + gz * gz, 1e-30f));
      nx[l] = gx * inv, ny[l] = gy * inv, nz[l] = gz * inv;
      const float lambert = std::fmax(0.0f, nx[l] * c.sun[0] + ny[l] * c.sun[1] + nz[l] * c.sun[2]);
      light[l] = c.ambient + (1 - c.ambient) * lambert;
    }
    if (!c.shadows) return 0;
    alignas(64) RTCRay16 shadow;
    alignas(64) int valid[16];
    int any_lit = 0;
    for (int l = 0; l < 16; ++l) {
      valid[l] = (hit[l] > 0 && light[l] > c.ambient) ? -1 : 0;
      any_lit |= valid[l];
      const float t = rh.ray.tfar[l];
      const float eps = 1e-4f * std::fmax(1.0f, t);
      shadow.org_x[l] = rh.ray.org_x[l] + t * rh.ray.dir_x[l] + eps * nx[l];
      shadow.org_y[l] = rh.ray.org_y[l] + t * rh.ray.dir_y[l] + eps * ny[l];
      shadow.org_z[l] = rh.ray.org_z[l] + t * rh.ray.dir_z[l] + eps * nz[l];
      shadow.dir_x[l] = c.sun[0], shadow.dir_y[l] = c.sun[1], shadow.dir_z[l] = c.sun[2];
      shadow.tnear[l] = 0.0f;
      shadow.tfar[l] = std::numeric_limits<float>::infinity();
      shadow.time[l] = 0.0f;
      shadow.mask[l] = 0xFFFFFFFFu;
      shadow.id[l] = static_cast<unsigned>(l);
      shadow.flags[l] = 0;
    }
    if (any_lit) {
      for (int l = 0; l < 16; ++l) shadow_rays += valid[l] != 0;
      rtcOccluded16(valid, detail::SceneKernels(*c.scene).embree(), ctx, &shadow);
      // Occluded: tfar = -inf.
      for (int l = 0; l < 16; ++l) light[l] = (valid[l] && shadow.tfar[l] < 0) ? c.ambient : light[l];
    }
    return shadow_rays;
  }
};

}  // namespace beeview::render::kernels
