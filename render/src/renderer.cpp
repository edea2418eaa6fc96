#include "beeview/render/renderer.h"

#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <xmmintrin.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

namespace beeview::render {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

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

// What the miss rays see: a constant colour, or the skydome from the ray
// origin (o_rel: origin relative to the skydome centre, scene axes).
struct Miss {
  Rgb background;
  const Skydome* skydome;
  float o_rel[3];
  Skydome::PacketParams params{};
  Miss(const Rgb& bg, const Skydome* sky, const Eigen::Vector3d& origin_world) : background(bg), skydome(sky) {
    const Eigen::Vector3d o = sky ? Eigen::Vector3d(origin_world - sky->centre()) : Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) o_rel[k] = static_cast<float>(o[k]);
    if (sky) params = sky->packet_params(o_rel);
  }
  Rgb colour(float dx, float dy, float dz) const { return skydome ? skydome->colour_from(o_rel, dx, dy, dz) : background; }
};

inline Rgb shade_lane(const Scene& scene, const Packet& p, int l, const Miss& miss) {
  if (p.rh.hit.geomID[l] == RTC_INVALID_GEOMETRY_ID)
    return miss.colour(p.rh.ray.dir_x[l], p.rh.ray.dir_y[l], p.rh.ray.dir_z[l]);
  return scene.shade(p.rh.hit.geomID[l], p.rh.hit.primID[l], p.rh.hit.u[l], p.rh.hit.v[l]);
}

// Weighted sum of the shaded rays of one ommatidium. Per-lane float
// accumulators (no loop-carried scalar sums); the common packet, all hits on
// one fully textured mesh, is shaded by one vectorised kernel call.
struct EyeAccumulator {
  alignas(64) float r[16] = {}, g[16] = {}, b[16] = {}, miss[16] = {};
  double other_r = 0, other_g = 0, other_b = 0;  // lane-by-lane fallback (and skydome)

  // w: the 16 weights of this packet (0 for padding lanes, whose geomID is invalid).
  void add(const Scene& scene, const Packet& p, const float* w, const Miss& sky) {
    const unsigned* gid = p.rh.hit.geomID;
    if (sky.skydome) add_skydome(p, w, sky);
    unsigned g0 = RTC_INVALID_GEOMETRY_ID;
    for (int l = 0; l < 16; ++l)
      if (gid[l] != RTC_INVALID_GEOMETRY_ID) {
        g0 = gid[l];
        break;
      }
    if (g0 == RTC_INVALID_GEOMETRY_ID) {  // the whole packet sees the background
      for (int l = 0; l < 16; ++l) miss[l] += w[l];
      return;
    }
    unsigned mixed = 0;  // branch-free so that it vectorises
    for (int l = 0; l < 16; ++l)
      mixed |= static_cast<unsigned>(gid[l] != RTC_INVALID_GEOMETRY_ID) & static_cast<unsigned>(gid[l] != g0);
    TextureWrap wrap;
    if (!mixed && scene.packet_texture(g0, wrap)) {
      alignas(64) float sw[16];
      for (int l = 0; l < 16; ++l) {
        const float hit = gid[l] != RTC_INVALID_GEOMETRY_ID ? 1.0f : 0.0f;
        sw[l] = hit * w[l];
        miss[l] += (1.0f - hit) * w[l];
      }
      scene.accumulate16(g0, p.rh.hit.primID, p.rh.hit.u, p.rh.hit.v, sw, r, g, b);
      return;
    }
    for (int l = 0; l < 16; ++l) {
      if (gid[l] == RTC_INVALID_GEOMETRY_ID) {
        miss[l] += w[l];
        continue;
      }
      const Rgb c = scene.shade(gid[l], p.rh.hit.primID[l], p.rh.hit.u[l], p.rh.hit.v[l]);
      other_r += w[l] * c.r, other_g += w[l] * c.g, other_b += w[l] * c.b;
    }
  }

  // Misses see the skydome: its colour is added here, weighted; their weights
  // still land in `miss`, which colour() then multiplies by black.
  void add_skydome(const Packet& p, const float* w, const Miss& sky) {
    alignas(64) float mw[16];
    bool any = false;
    for (int l = 0; l < 16; ++l) {
      mw[l] = p.rh.hit.geomID[l] == RTC_INVALID_GEOMETRY_ID ? w[l] : 0.0f;
      any |= mw[l] > 0;
    }
    if (any) sky.skydome->shade16(sky.params, p.rh.ray.dir_x, p.rh.ray.dir_y, p.rh.ray.dir_z, mw, r, g, b);
  }

  Rgb colour(const Rgb& background) const {
    double cr = other_r, cg = other_g, cb = other_b, m = 0;
    for (int l = 0; l < 16; ++l) cr += r[l], cg += g[l], cb += b[l], m += miss[l];
    return {static_cast<float>(cr + m * background.r), static_cast<float>(cg + m * background.g),
            static_cast<float>(cb + m * background.b)};
  }
};

// Per-sampler table of (cos rho, sin rho x̂, sin rho ŷ) for one acceptance angle.
struct OffsetTable {
  std::vector<float> c, sx, sy, w;
  OffsetTable() = default;
  OffsetTable(const Sampler& s, double acceptance_deg, bool mirror_x) {
    const double scale = acceptance_deg * kDegToRad;
    for (int i = 0; i < s.sample_count(); ++i) {
      const double x = mirror_x ? -s.offsets()[i].x() : s.offsets()[i].x(), y = s.offsets()[i].y();
      const double r = std::hypot(x, y), rho = r * scale;
      c.push_back(static_cast<float>(std::cos(rho)));
      sx.push_back(r > 0 ? static_cast<float>(std::sin(rho) * x / r) : 0.0f);
      sy.push_back(r > 0 ? static_cast<float>(std::sin(rho) * y / r) : 0.0f);
      w.push_back(static_cast<float>(s.weights()[i]));
    }
    // Padded to whole packets (axis direction, weight 0) so packet loops never read past the end.
    while (c.size() % 16) c.push_back(1.0f), sx.push_back(0.0f), sy.push_back(0.0f), w.push_back(0.0f);
  }
};

// sin and cos of x for |x| <= kSmallAngle by their Taylor series to x^15 and
// x^16 (truncation error < 1e-16); plain arithmetic, so loops over it vectorise.
constexpr double kSmallAngle = 0.8;
inline void small_sincos(double x, double& s, double& c) {
  const double x2 = x * x;
  s = x * (1 + x2 * (-1.0 / 6 + x2 * (1.0 / 120 + x2 * (-1.0 / 5040 + x2 * (1.0 / 362880 + x2 * (-1.0 / 39916800 +
      x2 * (1.0 / 6227020800.0 + x2 * (-1.0 / 1307674368000.0))))))));
  c = 1 + x2 * (-0.5 + x2 * (1.0 / 24 + x2 * (-1.0 / 720 + x2 * (1.0 / 40320 + x2 * (-1.0 / 3628800 +
      x2 * (1.0 / 479001600.0 + x2 * (-1.0 / 87178291200.0 + x2 * (1.0 / 20922789888000.0))))))));
}

// The acceptance-independent part of an eye's offset table: per sample its
// radius r (units of Δρ) and unit tangent direction (ux, uy) (mirrored for
// the left eye). fill() makes the table for one ommatidium's own acceptance
// angle without allocating and, for angles up to ~30°, without libm calls
// (a per-ommatidium std::sin/std::cos table would cost about as much as
// tracing the ommatidium's rays).
struct SamplePattern {
  std::vector<double> r, ux, uy;
  std::vector<float> w;
  double max_r = 0;
  SamplePattern(const Sampler& s, bool mirror_x) {
    for (int i = 0; i < s.sample_count(); ++i) {
      const double x = mirror_x ? -s.offsets()[i].x() : s.offsets()[i].x(), y = s.offsets()[i].y();
      const double rr = std::hypot(x, y);
      r.push_back(rr);
      ux.push_back(rr > 0 ? x / rr : 0.0);
      uy.push_back(rr > 0 ? y / rr : 0.0);
      w.push_back(static_cast<float>(s.weights()[i]));
      max_r = std::max(max_r, rr);
    }
  }
  // An empty table of the padded size (filled by fill()).
  OffsetTable make_table() const {
    OffsetTable t;
    const std::size_t n = (r.size() + 15) / 16 * 16;
    t.c.assign(n, 1.0f), t.sx.assign(n, 0.0f), t.sy.assign(n, 0.0f), t.w.assign(n, 0.0f);
    std::copy(w.begin(), w.end(), t.w.begin());
    return t;
  }
  void fill(OffsetTable& t, double acceptance_deg) const {
    const double scale = acceptance_deg * kDegToRad;
    const std::size_t n = r.size();
    if (max_r * scale <= kSmallAngle) {
      for (std::size_t i = 0; i < n; ++i) {
        double s, c;
        small_sincos(r[i] * scale, s, c);
        t.c[i] = static_cast<float>(c);
        t.sx[i] = static_cast<float>(s * ux[i]);
        t.sy[i] = static_cast<float>(s * uy[i]);
      }
    } else {
      for (std::size_t i = 0; i < n; ++i) {
        const double rho = r[i] * scale, s = std::sin(rho);
        t.c[i] = static_cast<float>(std::cos(rho));
        t.sx[i] = static_cast<float>(s * ux[i]);
        t.sy[i] = static_cast<float>(s * uy[i]);
      }
    }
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

template <class Cam>
Image render_camera(const Scene& scene, const Cam& cam, int width, int height, const Pose& pose,
                    const Rgb& background, const Skydome* skydome) {
  const Miss background_or_sky(background, skydome, pose.position());
  Image img(width, height);
  const Eigen::Vector3d o = pose.position() - scene.origin();
  const float ox = static_cast<float>(o.x()), oy = static_cast<float>(o.y()), oz = static_cast<float>(o.z());
  const Eigen::Matrix3d r = pose.rotation();
  const int tiles_x = (width + 3) / 4, tiles_y = (height + 3) / 4;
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
          const Eigen::Vector3d d = r * cam.direction(x, y);
          p.set_dir(n, static_cast<float>(d.x()), static_cast<float>(d.y()), static_cast<float>(d.z()));
          px[n] = x;
          py[n] = y;
          ++n;
        }
      for (int l = n; l < 16; ++l) p.set_dir(l, 0, 0, -1);
      p.reset(n);
      rtcIntersect16(p.valid, scene.embree(), &ctx, &p.rh);
      for (int l = 0; l < n; ++l) {
        const Rgb c = shade_lane(scene, p, l, background_or_sky);
        img.at(px[l], py[l], 0) = c.r;
        img.at(px[l], py[l], 1) = c.g;
        img.at(px[l], py[l], 2) = c.b;
      }
    }
  });
  return img;
}

}  // namespace

Image Renderer::render(const PinholeCamera& camera, const Pose& pose) const {
  camera.validate();
  return render_camera(scene_, camera, camera.width, camera.height, pose, background_, skydome_);
}

Image Renderer::render(const PanoramicCamera& camera, const Pose& pose) const {
  camera.validate();
  return render_camera(scene_, camera, camera.width, camera.height(), pose, background_, skydome_);
}

std::vector<Rgb> Renderer::render(const CompoundEye& eye, const Sampler& sampler, const Pose& pose) const {
  std::vector<Rgb> out(eye.size());
  const Eigen::Matrix3d r = pose.rotation();
  const bool own_origins = eye.has_ommatidium_origins();
  for (int e = 0; e < 2; ++e) {
    const auto& omm = eye.ommatidia(e);
    if (omm.empty()) continue;
    const std::size_t base = e == 0 ? 0 : eye.ommatidia(0).size();
    const Eigen::Vector3d eye_world = pose.position() + r * eye.offset_m(e);
    const Eigen::Vector3d o = eye_world - scene_.origin();
    const float ox = static_cast<float>(o.x()), oy = static_cast<float>(o.y()), oz = static_cast<float>(o.z());
    const Miss eye_sky(background_, skydome_, eye_world);
    // One table for the eye's first acceptance angle; ommatidia with another
    // angle fill their own (per-task scratch table, no allocation per ommatidium).
    const double acceptance = omm[0].acceptance_deg;
    const OffsetTable table(sampler, acceptance, e == 0);
    bool varying = false;
    for (const auto& om : omm) varying = varying || om.acceptance_deg != acceptance;
    const SamplePattern pattern(sampler, e == 0);
    const int n = sampler.sample_count();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, omm.size(), 8), [&](const tbb::blocked_range<std::size_t>& range) {
      set_ftz_daz();
      RTCIntersectContext ctx = coherent_context();
      Packet p;
      p.set_origin(ox, oy, oz);
      OffsetTable scratch;
      if (varying) scratch = pattern.make_table();
      for (std::size_t i = range.begin(); i < range.end(); ++i) {
        const OffsetTable* t = &table;
        if (omm[i].acceptance_deg != acceptance) {
          pattern.fill(scratch, omm[i].acceptance_deg);
          t = &scratch;
        }
        // .eye eyes: every ommatidium's rays start at its own focal point.
        std::optional<Miss> own_sky;
        if (own_origins) {
          const Eigen::Vector3d oi = local_origin(eye, e, i, pose, scene_.origin());
          p.set_origin(static_cast<float>(oi.x()), static_cast<float>(oi.y()), static_cast<float>(oi.z()));
          if (skydome_) own_sky.emplace(background_, skydome_, Eigen::Vector3d(oi + scene_.origin()));
        }
        const Miss& sky = own_sky ? *own_sky : eye_sky;
        const OmmatidiumFrame f = world_frame(omm[i], r);
        EyeAccumulator acc;
        for (int k0 = 0; k0 < n; k0 += 16) {
          // Sample directions: cos(rho) axis + sin(rho) (x e_az + y e_el), 16 at a time.
          const float* c = &t->c[k0];
          const float* sx = &t->sx[k0];
          const float* sy = &t->sy[k0];
          for (int l = 0; l < 16; ++l) {
            p.rh.ray.dir_x[l] = c[l] * f.d[0] + sx[l] * f.ea[0] + sy[l] * f.ee[0];
            p.rh.ray.dir_y[l] = c[l] * f.d[1] + sx[l] * f.ea[1] + sy[l] * f.ee[1];
            p.rh.ray.dir_z[l] = c[l] * f.d[2] + sx[l] * f.ea[2] + sy[l] * f.ee[2];
          }
          p.reset(std::min(16, n - k0));
          rtcIntersect16(p.valid, scene_.embree(), &ctx, &p.rh);
          acc.add(scene_, p, &t->w[k0], sky);
        }
        out[base + i] = acc.colour(skydome_ ? Rgb{0, 0, 0} : background_);
      }
    });
  }
  return out;
}

Renderer::Rays Renderer::bee_rays(const CompoundEye& eye, const Sampler& sampler, const Pose& pose) const {
  Rays rays;
  const std::size_t n = eye.size() * static_cast<std::size_t>(sampler.sample_count());
  for (auto* v : {&rays.ox, &rays.oy, &rays.oz, &rays.dx, &rays.dy, &rays.dz}) v->reserve(n);
  const Eigen::Matrix3d r = pose.rotation();
  for (int e = 0; e < 2; ++e) {
    const auto& omm = eye.ommatidia(e);
    if (omm.empty()) continue;
    // Tables exactly as render() uses them.
    const OffsetTable shared(sampler, omm[0].acceptance_deg, e == 0);
    const SamplePattern pattern(sampler, e == 0);
    OffsetTable scratch = pattern.make_table();
    for (std::size_t i = 0; i < omm.size(); ++i) {
      const OffsetTable* t = &shared;
      if (omm[i].acceptance_deg != omm[0].acceptance_deg) {
        pattern.fill(scratch, omm[i].acceptance_deg);
        t = &scratch;
      }
      const Eigen::Vector3d o = local_origin(eye, e, i, pose, scene_.origin());
      const OmmatidiumFrame f = world_frame(omm[i], r);
      for (int k = 0; k < sampler.sample_count(); ++k) {
        rays.ox.push_back(static_cast<float>(o.x()));
        rays.oy.push_back(static_cast<float>(o.y()));
        rays.oz.push_back(static_cast<float>(o.z()));
        rays.dx.push_back(t->c[k] * f.d[0] + t->sx[k] * f.ea[0] + t->sy[k] * f.ee[0]);
        rays.dy.push_back(t->c[k] * f.d[1] + t->sx[k] * f.ea[1] + t->sy[k] * f.ee[1]);
        rays.dz.push_back(t->c[k] * f.d[2] + t->sx[k] * f.ea[2] + t->sy[k] * f.ee[2]);
      }
    }
  }
  return rays;
}

std::size_t Renderer::trace_only(const Rays& rays) const {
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
      rtcIntersect16(p.valid, scene_.embree(), &ctx, &p.rh);
      for (int l = 0; l < m; ++l) local += p.rh.hit.geomID[l] != RTC_INVALID_GEOMETRY_ID;
    }
    hits += local;
  });
  return hits.load();
}

}  // namespace beeview::render
