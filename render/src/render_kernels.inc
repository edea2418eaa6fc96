// The bee-view and camera kernels of renderer.cpp. This file is included
// twice by renderer.cpp, into two namespaces: once compiled for any x86-64
// (or other) CPU, once for AVX-512 CPUs; Renderer picks one at run time.
// Everything here has internal linkage, so the two copies never mix.
// (No include guard: it is meant to be included more than once.)


// Denormals slow Embree's traversal; set flush-to-zero / denormals-are-zero
// in every thread that traces (cheap: one MXCSR write per task).
inline void set_ftz_daz() {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

inline RTCIntersectContext coherent_context() {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  return ctx;
}

// A 16-wide packet. Fields Embree does not write (origin, tnear, time, mask,
// flags) are set once per ommatidium / tile; per packet only the directions
// and the fields Embree overwrites (tfar, hit ids) are reset, in loops the
// compiler vectorises.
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
};

// The skydome as the miss rays of one origin see it (null skydome: misses
// add their weight to the per-lane `miss` sums, which become the background).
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

// Ray origin of ommatidium i of eye e relative to the scene's local origin,
// in double precision: CompoundEye::ray_origin_m minus the scene origin,
// computed without passing through world coordinates of UTM magnitude.
inline Eigen::Vector3d local_origin(const CompoundEye& eye, int e, std::size_t i, const Pose& pose,
                                    const Eigen::Vector3d& scene_origin) {
  return (pose.position() - scene_origin) + pose.rotation() * (eye.offset_m(e) + eye.ommatidia(e)[i].origin_m);
}

// World-frame (local BVH frame) axis and tangent vectors of an ommatidium.
struct OmmatidiumFrame {
  float d[3], ea[3], ee[3];
};
inline OmmatidiumFrame world_frame(const EyeOmmatidium& o, const Eigen::Matrix3d& r) {
  Eigen::Vector3d d, ea, ee;
  tangent_frame(o.azimuth_deg, o.elevation_deg, d, ea, ee);
  const Eigen::Vector3d wd = r * d, wa = r * ea, we = r * ee;
  OmmatidiumFrame f;
  for (int k = 0; k < 3; ++k) {
    f.d[k] = static_cast<float>(wd[k]);
    f.ea[k] = static_cast<float>(wa[k]);
    f.ee[k] = static_cast<float>(we[k]);
  }
  return f;
}


// ---- Shading of one 16-ray packet, specialised at compile time ----------
//
// kSky: misses see the skydome; kFiltered: ray-cone filtered texture lookups;
// kSun: Lambert shading with shadow rays; kHaze: distance haze. An effect
// whose flag is false is not in the instantiated code at all.

// log2(x) for x > 0 to ~0.01 (exponent bits plus a quadratic on the
// mantissa): enough to choose a mip level, without a libm call.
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

// Per-packet shading inputs that do not change between the packets of an
// ommatidium (or a camera tile).
struct ShadeContext {
  const Scene* scene;
  const Miss* miss;
  float sun[3];          // unit, towards the sun (BVH frame = scene axes)
  float ambient;         // sun: light in shadow
  bool shadows;          // sun: trace shadow rays
  float haze_inv_m;      // 1 / haze distance
  Rgb haze_colour;
  float spread_rad;      // filtered lookups: width of one ray's share of the cone
  float sky_lod;         // wall lookup lod (0 unless filtered); set by set_sky_lod with ...
  detail::SkyLevel sky_l0, sky_l1;  // ... the panorama levels it reads
  float sky_f;                      // ... and the weight of sky_l1
};

// The wall's lookup level of detail and the panorama levels it reads.
inline void set_sky_lod(ShadeContext& c, float lod) {
  c.sky_lod = lod;
  const Skydome& sky = *c.miss->skydome;
  int k0, k1;
  sky.wall_levels(lod, k0, k1, c.sky_f);
  c.sky_l0 = detail::level_view(sky.panorama().level(k0));
  c.sky_l1 = detail::level_view(sky.panorama().level(k1));
}

struct PacketResult {
  unsigned sky_masks = 0;  // skydome lanes: wall (bits 0-15), ground below it (bits 16-31)
  int shadow_rays = 0;     // shadow rays traced
};

// The lanes of one packet shaded into per-lane accumulators acc_*[l] +=
// w[l] * colour(l); misses without skydome add their weight to miss[l].
template <bool kSky, bool kFiltered, bool kSun, bool kHaze>
inline PacketResult shade_packet(const ShadeContext& c, RTCRayHit16& rh, const float* w, int used, float* acc_r,
                                 float* acc_g, float* acc_b, float* miss, RTCIntersectContext* ctx) {
  PacketResult res;
  const unsigned* gid = rh.hit.geomID;
  const Scene& scene = *c.scene;
  constexpr bool kPerLane = kSun || kHaze;  // effects that need each hit's own colour
  // Misses.
  alignas(64) float mw[16];
  bool any_miss = false;
  for (int l = 0; l < 16; ++l) {
    mw[l] = gid[l] == RTC_INVALID_GEOMETRY_ID ? w[l] : 0.0f;
    any_miss |= mw[l] > 0;
  }
  if (any_miss) {
    if constexpr (kSky) {
      const Skydome& sky = *c.miss->skydome;
#if BEEVIEW_KERNELS_AVX512
      if (!sky.has_sky_image()) {
        // Skydome::shade16's AVX-512 step, inlined (same colours).
        alignas(64) float w_sky[16];
        res.sky_masks = sky_regs(c.miss->unpacked, false, rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z, mw, c.sky_l0,
                                 c.sky_l1, c.sky_f, w_sky, acc_r, acc_g, acc_b);
      } else
#endif
        res.sky_masks =
            sky.shade16(c.miss->params, rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z, mw, acc_r, acc_g, acc_b, c.sky_lod);
    } else {
      for (int l = 0; l < 16; ++l) miss[l] += mw[l];
    }
  }
  // Hits, one mesh at a time (usually one per packet).
  unsigned todo = 0;
  for (int l = 0; l < used; ++l) todo |= static_cast<unsigned>(gid[l] != RTC_INVALID_GEOMETRY_ID) << l;
  if (!todo) return res;
#if BEEVIEW_KERNELS_AVX512
  if constexpr (!kFiltered && !kPerLane) {
    // Hits on fully textured meshes (nearly all packets: usually one mesh):
    // uv and texels in registers, mesh by mesh; the same arithmetic as
    // Scene::accumulate16, so the same colours. A mesh without a texture
    // leaves its lanes (and the rest) to the general loop below.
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
      hit_uv_regs(detail::SceneKernels(scene).triangle_uv(g0), detail::SceneKernels(scene).uv_plane(g0), rh, ww, u, v);
      lookup_regs(tex->tiles(), tex->width(), tex->height(), tex->tiles_x(), bilinear, wrap == TextureWrap::Repeat, u,
                  v, ww, acc_r, acc_g, acc_b);
    }
    if (!todo) return res;
  }
#endif
  alignas(64) float log2_fp[16];
  if constexpr (kFiltered) {
    // Footprint (m) = spread x t / sqrt(|cos incidence|), cos from the geometric normal.
    for (int l = 0; l < 16; ++l) {
      const float nx = rh.hit.Ng_x[l], ny = rh.hit.Ng_y[l], nz = rh.hit.Ng_z[l];
      const float dn = nx * rh.ray.dir_x[l] + ny * rh.ray.dir_y[l] + nz * rh.ray.dir_z[l];
      const float n2 = nx * nx + ny * ny + nz * nz;
      const float cos2 = std::fmax(dn * dn / std::fmax(n2, 1e-30f), 1e-4f);  // |d| = 1
      const float t = std::fmax(rh.ray.tfar[l], 1e-6f);
      log2_fp[l] = fast_log2(kFootprintScale * c.spread_rad * t) - 0.25f * fast_log2(cos2);
    }
  }
  // Per-lane colours (effects) or weighted sums (no effects).
  alignas(64) float cr[16] = {}, cg[16] = {}, cb[16] = {};
  float* out_r = kPerLane ? cr : acc_r;
  float* out_g = kPerLane ? cg : acc_g;
  float* out_b = kPerLane ? cb : acc_b;
  alignas(64) float gw[16];
  while (todo) {
    const unsigned g = gid[__builtin_ctz(todo)];
    unsigned mask = 0;
    for (int l = 0; l < 16; ++l) mask |= static_cast<unsigned>(((todo >> l) & 1u) && gid[l] == g) << l;
    todo &= ~mask;
    for (int l = 0; l < 16; ++l) gw[l] = (mask >> l) & 1u ? (kPerLane ? 1.0f : w[l]) : 0.0f;
    TextureWrap wrap;
    if (detail::SceneKernels(scene).packet_texture(g, wrap)) {
      if constexpr (kFiltered)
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
  if constexpr (kPerLane) {
    // Branch-free lane loops (they vectorise); hit = 1 for lanes that hit.
    alignas(64) float hit[16], light[16];
    for (int l = 0; l < 16; ++l) {
      hit[l] = (l < used && gid[l] != RTC_INVALID_GEOMETRY_ID) ? 1.0f : 0.0f;
      light[l] = 1.0f;
    }
    if constexpr (kSun) {
      // Lambert, two-sided: the normal turned towards the viewer.
      alignas(64) float nx[16], ny[16], nz[16];
      for (int l = 0; l < 16; ++l) {
        const float gx = rh.hit.Ng_x[l], gy = rh.hit.Ng_y[l], gz = rh.hit.Ng_z[l];
        const float facing = gx * rh.ray.dir_x[l] + gy * rh.ray.dir_y[l] + gz * rh.ray.dir_z[l];
        const float inv = (facing > 0 ? -1.0f : 1.0f) / std::sqrt(std::fmax(gx * gx + gy * gy + gz * gz, 1e-30f));
        nx[l] = gx * inv, ny[l] = gy * inv, nz[l] = gz * inv;
        const float lambert = std::fmax(0.0f, nx[l] * c.sun[0] + ny[l] * c.sun[1] + nz[l] * c.sun[2]);
        light[l] = c.ambient + (1 - c.ambient) * lambert;
      }
      if (c.shadows) {
        // One shadow ray per lit hit, from just above the surface towards the sun.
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
          for (int l = 0; l < 16; ++l) res.shadow_rays += valid[l] != 0;
          rtcOccluded16(valid, detail::SceneKernels(scene).embree(), ctx, &shadow);
          for (int l = 0; l < 16; ++l) light[l] = (valid[l] && shadow.tfar[l] < 0) ? c.ambient : light[l];  // occluded: tfar = -inf
        }
      }
    }
    for (int l = 0; l < 16; ++l) {
      const float k = w[l] * hit[l] * light[l];
      if constexpr (kHaze) {
        const float tr = std::exp(std::fmax(-rh.ray.tfar[l] * c.haze_inv_m, -80.0f)), kh = w[l] * hit[l] * (1 - tr);
        acc_r[l] += k * tr * cr[l] + kh * c.haze_colour.r;
        acc_g[l] += k * tr * cg[l] + kh * c.haze_colour.g;
        acc_b[l] += k * tr * cb[l] + kh * c.haze_colour.b;
      } else {
        acc_r[l] += k * cr[l], acc_g[l] += k * cg[l], acc_b[l] += k * cb[l];
      }
    }
  }
  return res;
}

ShadeContext make_context(const Scene& scene, const Miss& miss, const Effects& fx) {
  ShadeContext c{};
  c.scene = &scene;
  c.miss = &miss;
  if (fx.sun) {
    const Eigen::Vector3d s = fx.sun->direction.normalized();
    for (int k = 0; k < 3; ++k) c.sun[k] = static_cast<float>(s[k]);
    c.ambient = static_cast<float>(fx.sun->ambient);
    c.shadows = fx.sun->shadows;
  }
  if (fx.haze) {
    c.haze_inv_m = static_cast<float>(1.0 / fx.haze->distance_m);
    c.haze_colour = fx.haze->colour;
  }
  if (miss.skydome) set_sky_lod(c, 0.0f);
  return c;
}

// Calls f.template run<kSky, kFiltered, kSun, kHaze>() for the
// resolved effect set: the one place where the runtime set becomes a kernel.
template <class F>
void dispatch_kernel(bool sky, bool filtered, bool sun, bool haze, F&& f) {
  const int key = (sky ? 1 : 0) | (filtered ? 2 : 0) | (sun ? 4 : 0) | (haze ? 8 : 0);
  switch (key) {
#define BEEVIEW_KERNEL(k) \
  case k: return f.template run<((k)&1) != 0, ((k)&2) != 0, ((k)&4) != 0, ((k)&8) != 0>();
    BEEVIEW_KERNEL(0) BEEVIEW_KERNEL(1) BEEVIEW_KERNEL(2) BEEVIEW_KERNEL(3)
    BEEVIEW_KERNEL(4) BEEVIEW_KERNEL(5) BEEVIEW_KERNEL(6) BEEVIEW_KERNEL(7)
    BEEVIEW_KERNEL(8) BEEVIEW_KERNEL(9) BEEVIEW_KERNEL(10) BEEVIEW_KERNEL(11)
    BEEVIEW_KERNEL(12) BEEVIEW_KERNEL(13) BEEVIEW_KERNEL(14) BEEVIEW_KERNEL(15)
#undef BEEVIEW_KERNEL
  }
}

// Per-lane sums of one ommatidium (or pixel) and the colour they make.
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

// What an ommatidium's probe rays saw, for adaptive refinement.
struct Probe {
  unsigned geom = RTC_INVALID_GEOMETRY_ID;
  bool multi = false, hit = false, miss = false, wall = false, sky = false, ground = false;
  float tmin = std::numeric_limits<float>::infinity(), tmax = 0;
  void add(const RTCRayHit16& rh, int used, unsigned sky_masks) {
    for (int l = 0; l < used; ++l) {
      const unsigned g = rh.hit.geomID[l];
      if (g == RTC_INVALID_GEOMETRY_ID) {
        miss = true;
        ((sky_masks >> l) & 1u ? wall : (sky_masks >> (16 + l)) & 1u ? ground : sky) = true;
        continue;
      }
      if (hit && g != geom) multi = true;
      hit = true;
      geom = g;
      tmin = std::fmin(tmin, rh.ray.tfar[l]);
      tmax = std::fmax(tmax, rh.ray.tfar[l]);
    }
  }
  // Two ommatidia whose probes each agree see the same thing.
  // (o itself disagreeing means an edge in o's cone, possibly near this one's rim.)
  bool agrees_with(const Probe& o, float depth_ratio, bool sky_known) const {
    if (o.multi || (o.hit && o.miss) || hit != o.hit || miss != o.miss) return false;
    if (hit) return geom == o.geom && std::fmax(tmax, o.tmax) <= depth_ratio * std::fmin(tmin, o.tmin);
    return !sky_known || (wall == o.wall && sky == o.sky && ground == o.ground);
  }
  bool agree(float depth_ratio, bool sky_known) const {
    if (multi || (hit && miss)) return false;
    if (sky_known && static_cast<int>(wall) + static_cast<int>(sky) + static_cast<int>(ground) > 1) return false;
    return !hit || tmax <= depth_ratio * tmin;
  }
};

// Rotation of an ommatidium's pattern: angle 2π frac((i + 1) φ), φ the golden ratio.
inline void rotate_frame(OmmatidiumFrame& f, std::size_t index) {
  const double turns = std::fmod(static_cast<double>(index + 1) * 0.6180339887498949, 1.0);
  const double a = 2 * kPi * turns;
  const float c = static_cast<float>(std::cos(a)), s = static_cast<float>(std::sin(a));
  for (int k = 0; k < 3; ++k) {
    const float ea = f.ea[k], ee = f.ee[k];
    f.ea[k] = c * ea + s * ee;
    f.ee[k] = -s * ea + c * ee;
  }
}

// Everything one bee-view render needs; run<...>() is the specialised kernel.
// Packets traced before the batch is shaded (an ommatidium of up to 480 rays
// is one batch), so that Embree's traversal and the shading run in longer
// stretches instead of alternating every packet.
constexpr int kBatch = 30;

struct EyeJob {
  const Scene& scene;
  const Renderer& renderer;
  const Skydome* skydome;  // null when not declared
  const CompoundEye& eye;
  const Sampler& sampler;
  const Renderer::Integration& integration;
  const Pose& pose;
  std::vector<Rgb>& out;
  Renderer::EyeStats& stats;
  Renderer::Rays* record;  // non-null: record the traced rays (sequential)

  template <bool kSky, bool kFiltered, bool kSun, bool kHaze>
  void run() const {
    const Eigen::Matrix3d r = pose.rotation();
    const bool own_origins = eye.has_ommatidium_origins();
    const Sampler* refine = integration.refine ? &*integration.refine : nullptr;
    const float depth_ratio = static_cast<float>(integration.depth_ratio);
    std::atomic<std::size_t> rays{0}, shadow_rays{0}, refined{0};
    const Rgb background = renderer.background();
    for (int e = 0; e < 2; ++e) {
      const auto& omm = eye.ommatidia(e);
      if (omm.empty()) continue;
      const std::size_t base = e == 0 ? 0 : eye.ommatidia(0).size();
      const Eigen::Vector3d eye_world = pose.position() + r * eye.offset_m(e);
      const Eigen::Vector3d o = eye_world - scene.origin();
      const float ox = static_cast<float>(o.x()), oy = static_cast<float>(o.y()), oz = static_cast<float>(o.z());
      const Miss eye_sky(skydome, eye_world);
      // Tables for the eye's first acceptance angle; ommatidia with another
      // angle fill their own (per-task scratch tables, no allocation per ommatidium).
      const double acceptance = omm[0].acceptance_deg;
      const detail::ConeOffsets pattern(sampler, e == 0);
      detail::OffsetTable table = pattern.make_table();
      pattern.fill(table, acceptance);
      std::optional<detail::OffsetTable> refine_table;
      std::optional<detail::ConeOffsets> refine_pattern;
      if (refine) {
        refine_pattern.emplace(*refine, e == 0);
        refine_table = refine_pattern->make_table();
        refine_pattern->fill(*refine_table, acceptance);
      }
      bool varying = false;
      for (const auto& om : omm) varying = varying || om.acceptance_deg != acceptance;
      std::vector<Probe> probes(refine ? omm.size() : 0);
      static const std::vector<std::array<std::uint32_t, 6>> kNone;
      const auto& near = refine && omm.size() > 1 ? eye.neighbours(e) : kNone;
      auto body = [&](std::size_t begin, std::size_t end, int pass) {
        set_ftz_daz();
        RTCIntersectContext ctx = coherent_context();
        Packet qs[kBatch];
        for (Packet& q : qs) q.set_origin(ox, oy, oz);
        detail::OffsetTable scratch, refine_scratch;
        if (varying) {
          scratch = pattern.make_table();
          if (refine) refine_scratch = refine_pattern->make_table();
        }
        std::size_t local_rays = 0, local_shadow = 0, local_refined = 0;
        Sums acc;
        for (std::size_t i = begin; i < end; ++i) {
          const detail::OffsetTable* t = &table;
          const detail::OffsetTable* rt = refine ? &*refine_table : nullptr;
          const double acc_deg = omm[i].acceptance_deg;
          if (acc_deg != acceptance) {
            pattern.fill(scratch, acc_deg);
            t = &scratch;
            if (refine) {
              refine_pattern->fill(refine_scratch, acc_deg);
              rt = &refine_scratch;
            }
          }
          // .eye eyes: every ommatidium's rays start at its own focal point.
          std::optional<Miss> own_sky;
          if (own_origins) {
            const Eigen::Vector3d oi = local_origin(eye, e, i, pose, scene.origin());
            for (Packet& q : qs) q.set_origin(static_cast<float>(oi.x()), static_cast<float>(oi.y()), static_cast<float>(oi.z()));
            if (kSky) own_sky.emplace(skydome, Eigen::Vector3d(oi + scene.origin()));
          }
          const Miss& sky = own_sky ? *own_sky : eye_sky;
          ShadeContext c = make_context(scene, sky, renderer.effects());
          OmmatidiumFrame f = world_frame(omm[i], r);
          if (integration.rotate) rotate_frame(f, base + i);
          const double acc_rad = acc_deg * kDegToRad;
          auto integrate = [&](const detail::OffsetTable& tab, int n, double cell_width, Probe* probe) {
            c.spread_rad = static_cast<float>(acc_rad * cell_width);
            if constexpr (kSky && kFiltered)
              set_sky_lod(c, fast_log2(std::fmax(kFootprintScale * c.spread_rad * skydome->panorama().width() /
                                                     6.28318530717958647692f, 1e-30f)));
            auto shade = [&](Packet& q, int k0, int used) {
              const PacketResult res = shade_packet<kSky, kFiltered, kSun, kHaze>(c, q.rh, &tab.w[k0], used, acc.r,
                                                                                 acc.g, acc.b, acc.miss, &ctx);
              if (probe) probe->add(q.rh, used, res.sky_masks);
              if constexpr (kSun) local_shadow += static_cast<std::size_t>(res.shadow_rays);
            };
            // Packets are traced kBatch at a time, then shaded (bench render, disk
            // 441 with the skydome: ratio to the limit +0.02 over one packet at a time).
            for (int b0 = 0; b0 < n; b0 += 16 * kBatch) {
              const int b1 = std::min(n, b0 + 16 * kBatch);
              for (int k0 = b0, j = 0; k0 < b1; k0 += 16, ++j) {
                Packet& q = qs[j];
                // Sample directions: cos(rho) axis + sin(rho) (x e_az + y e_el), 16 at a time.
                const float* cc = &tab.c[k0];
                const float* sx = &tab.sx[k0];
                const float* sy = &tab.sy[k0];
                for (int l = 0; l < 16; ++l) {
                  q.rh.ray.dir_x[l] = cc[l] * f.d[0] + sx[l] * f.ea[0] + sy[l] * f.ee[0];
                  q.rh.ray.dir_y[l] = cc[l] * f.d[1] + sx[l] * f.ea[1] + sy[l] * f.ee[1];
                  q.rh.ray.dir_z[l] = cc[l] * f.d[2] + sx[l] * f.ea[2] + sy[l] * f.ee[2];
                }
                const int used = std::min(16, n - k0);
                q.reset(used);
                if (record)
                  for (int l = 0; l < used; ++l) {
                    record->ox.push_back(q.rh.ray.org_x[l]), record->oy.push_back(q.rh.ray.org_y[l]);
                    record->oz.push_back(q.rh.ray.org_z[l]), record->dx.push_back(q.rh.ray.dir_x[l]);
                    record->dy.push_back(q.rh.ray.dir_y[l]), record->dz.push_back(q.rh.ray.dir_z[l]);
                  }
                rtcIntersect16(q.valid, detail::SceneKernels(scene).embree(), &ctx, &q.rh);
                local_rays += static_cast<std::size_t>(used);
              }
              for (int k0 = b0, j = 0; k0 < b1; k0 += 16, ++j) shade(qs[j], k0, std::min(16, n - k0));
            }
          };
          if (pass == 0) {
            acc.clear();
            Probe* probe = refine ? &probes[i] : nullptr;
            integrate(*t, sampler.sample_count(), sampler.cell_width(), probe);
            out[base + i] = acc.colour(kSky ? Rgb{0, 0, 0} : background);
            continue;
          }
          // Pass 1 (refinement): the probes disagree among themselves or with a
          // neighbour's (an edge near the rim of the cone that its own probes missed).
          bool agree = probes[i].agree(depth_ratio, kSky);
          for (int k = 0; agree && !near.empty() && k < 6; ++k)
            agree = probes[i].agrees_with(probes[near[i][k]], depth_ratio, kSky);
          if (agree) continue;
          acc.clear();
          integrate(*rt, refine->sample_count(), refine->cell_width(), nullptr);
          out[base + i] = acc.colour(kSky ? Rgb{0, 0, 0} : background);
          ++local_refined;
        }
        rays += local_rays, shadow_rays += local_shadow, refined += local_refined;
      };
      // Pass 0: every ommatidium with the sampler (the probes, with refinement);
      // pass 1: refinement where the probes disagree.
      for (int pass = 0; pass < (refine ? 2 : 1); ++pass) {
        if (record) {
          body(0, omm.size(), pass);
        } else {
          tbb::parallel_for(tbb::blocked_range<std::size_t>(0, omm.size(), 8),
                            [&](const tbb::blocked_range<std::size_t>& range) { body(range.begin(), range.end(), pass); });
        }
      }
    }
    stats.rays = rays.load(), stats.shadow_rays = shadow_rays.load(), stats.refined = refined.load();
  }
};

// Cameras: one ray per pixel, 4 x 4 pixel tiles as 16-wide packets, shaded
// by the same specialised packet kernel as the bee view (texture lookups
// bilinear: a camera pixel has no acceptance cone).
struct CameraJob {
  const Scene& scene;
  const Renderer& renderer;
  const Skydome* skydome;
  const Pose& pose;
  int width, height;
  std::function<Eigen::Vector3d(int, int)> direction;
  Image& img;

  template <bool kSky, bool kFiltered, bool kSun, bool kHaze>
  void run() const {
    const Miss background_or_sky(skydome, pose.position());
    const Eigen::Vector3d o = pose.position() - scene.origin();
    const float ox = static_cast<float>(o.x()), oy = static_cast<float>(o.y()), oz = static_cast<float>(o.z());
    const Eigen::Matrix3d r = pose.rotation();
    const int tiles_x = (width + 3) / 4, tiles_y = (height + 3) / 4;
    const ShadeContext c = make_context(scene, background_or_sky, renderer.effects());
    const Rgb miss_colour = kSky ? Rgb{0, 0, 0} : renderer.background();
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y), [&](const tbb::blocked_range<int>& range) {
      set_ftz_daz();
      RTCIntersectContext ctx = coherent_context();
      Packet p;
      p.set_origin(ox, oy, oz);
      int px[16], py[16];
      for (int t = range.begin(); t < range.end(); ++t) {
        const int tx = (t % tiles_x) * 4, ty = (t / tiles_x) * 4;
        int n = 0;
        for (int y = ty; y < std::min(ty + 4, height); ++y)
          for (int x = tx; x < std::min(tx + 4, width); ++x) {
            const Eigen::Vector3d d = r * direction(x, y);
            p.set_dir(n, static_cast<float>(d.x()), static_cast<float>(d.y()), static_cast<float>(d.z()));
            px[n] = x;
            py[n] = y;
            ++n;
          }
        for (int l = n; l < 16; ++l) p.set_dir(l, 0, 0, -1);
        p.reset(n);
        rtcIntersect16(p.valid, detail::SceneKernels(scene).embree(), &ctx, &p.rh);
        alignas(64) float w[16];
        for (int l = 0; l < 16; ++l) w[l] = l < n ? 1.0f : 0.0f;  // one ray per pixel
        Sums s;
        shade_packet<kSky, false, kSun, kHaze>(c, p.rh, w, n, s.r, s.g, s.b, s.miss, &ctx);
        for (int l = 0; l < n; ++l) {
          img.at(px[l], py[l], 0) = s.r[l] + s.miss[l] * miss_colour.r;
          img.at(px[l], py[l], 1) = s.g[l] + s.miss[l] * miss_colour.g;
          img.at(px[l], py[l], 2) = s.b[l] + s.miss[l] * miss_colour.b;
        }
      }
    });
  }
};

// The benchmark's limit: rays traced only, 16 at a time, no shading.
std::size_t trace_rays(const Scene& scene, const Renderer::Rays& rays) {
  const std::size_t n = rays.dx.size();
  const std::size_t packets = (n + 15) / 16;
  std::atomic<std::size_t> hits{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, packets, 16), [&](const tbb::blocked_range<std::size_t>& range) {
    set_ftz_daz();
    RTCIntersectContext ctx = coherent_context();
    Packet p;
    p.set_origin(0, 0, 0);
    std::size_t local = 0;
    for (std::size_t q = range.begin(); q < range.end(); ++q) {
      const std::size_t k0 = q * 16;
      const int m = static_cast<int>(std::min<std::size_t>(16, n - k0));
      for (int l = 0; l < m; ++l) {
        p.rh.ray.org_x[l] = rays.ox[k0 + l];
        p.rh.ray.org_y[l] = rays.oy[k0 + l];
        p.rh.ray.org_z[l] = rays.oz[k0 + l];
        p.set_dir(l, rays.dx[k0 + l], rays.dy[k0 + l], rays.dz[k0 + l]);
      }
      p.reset(m);
      rtcIntersect16(p.valid, detail::SceneKernels(scene).embree(), &ctx, &p.rh);
      for (int l = 0; l < m; ++l) local += p.rh.hit.geomID[l] != RTC_INVALID_GEOMETRY_ID;
    }
    hits += local;
  });
  return hits.load();
}

// The kernel set of this copy, for Renderer's run-time choice.
struct Kernels {
  static constexpr const char* kName = BEEVIEW_KERNELS_NAME;
  using Eye = EyeJob;
  using Camera = CameraJob;
  template <class F>
  static void dispatch(bool sky, bool filtered, bool sun, bool haze, const F& job) {
    dispatch_kernel(sky, filtered, sun, haze, job);
  }
  static std::size_t trace_only(const Scene& scene, const Renderer::Rays& rays) { return trace_rays(scene, rays); }
};
