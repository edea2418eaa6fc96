#include "beeview/render/renderer.h"

#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <xmmintrin.h>

#include <cmath>
#include <atomic>
#include <limits>
#include <memory>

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

// A 16-wide packet being filled lane by lane.
struct Packet {
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[16];

  void set(int lane, float ox, float oy, float oz, float dx, float dy, float dz) {
    rh.ray.org_x[lane] = ox;
    rh.ray.org_y[lane] = oy;
    rh.ray.org_z[lane] = oz;
    rh.ray.dir_x[lane] = dx;
    rh.ray.dir_y[lane] = dy;
    rh.ray.dir_z[lane] = dz;
    rh.ray.tnear[lane] = 0.0f;
    rh.ray.tfar[lane] = std::numeric_limits<float>::infinity();
    rh.ray.time[lane] = 0.0f;
    rh.ray.mask[lane] = 0xFFFFFFFFu;
    rh.ray.id[lane] = static_cast<unsigned>(lane);
    rh.ray.flags[lane] = 0;
    rh.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
    valid[lane] = -1;
  }
  void finish(int used) {
    for (int l = used; l < 16; ++l) valid[l] = 0;
  }
};

inline Rgb shade_lane(const Scene& scene, const Packet& p, int l, const Rgb& background) {
  if (p.rh.hit.geomID[l] == RTC_INVALID_GEOMETRY_ID) return background;
  return scene.shade(p.rh.hit.geomID[l], p.rh.hit.primID[l], p.rh.hit.u[l], p.rh.hit.v[l]);
}

// Per-sampler table of (cos rho, sin rho x̂, sin rho ŷ) for one acceptance angle.
struct OffsetTable {
  std::vector<float> c, sx, sy, w;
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
  }
};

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
                    const Rgb& background) {
  Image img(width, height);
  const Eigen::Vector3d o = pose.position() - scene.origin();
  const float ox = static_cast<float>(o.x()), oy = static_cast<float>(o.y()), oz = static_cast<float>(o.z());
  const Eigen::Matrix3d r = pose.rotation();
  const int tiles_x = (width + 3) / 4, tiles_y = (height + 3) / 4;
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y), [&](const tbb::blocked_range<int>& range) {
    set_ftz_daz();
    RTCIntersectContext ctx = coherent_context();
    Packet p;
    int px[16], py[16];
    for (int t = range.begin(); t < range.end(); ++t) {
      const int tx = (t % tiles_x) * 4, ty = (t / tiles_x) * 4;
      int n = 0;
      for (int y = ty; y < std::min(ty + 4, height); ++y)
        for (int x = tx; x < std::min(tx + 4, width); ++x) {
          const Eigen::Vector3d d = r * cam.direction(x, y);
          p.set(n, ox, oy, oz, static_cast<float>(d.x()), static_cast<float>(d.y()), static_cast<float>(d.z()));
          px[n] = x;
          py[n] = y;
          ++n;
        }
      p.finish(n);
      rtcIntersect16(p.valid, scene.embree(), &ctx, &p.rh);
      for (int l = 0; l < n; ++l) {
        const Rgb c = shade_lane(scene, p, l, background);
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
  return render_camera(scene_, camera, camera.width, camera.height, pose, background_);
}

Image Renderer::render(const PanoramicCamera& camera, const Pose& pose) const {
  camera.validate();
  return render_camera(scene_, camera, camera.width, camera.height(), pose, background_);
}

std::vector<Rgb> Renderer::render(const CompoundEye& eye, const Sampler& sampler, const Pose& pose) const {
  std::vector<Rgb> out(eye.size());
  const Eigen::Matrix3d r = pose.rotation();
  for (int e = 0; e < 2; ++e) {
    const auto& omm = eye.ommatidia(e);
    const std::size_t base = e == 0 ? 0 : eye.ommatidia(0).size();
    const Eigen::Vector3d o = pose.position() + r * eye.offset_m(e) - scene_.origin();
    const float ox = static_cast<float>(o.x()), oy = static_cast<float>(o.y()), oz = static_cast<float>(o.z());
    const double acceptance = omm.empty() ? 1.0 : omm[0].acceptance_deg;
    const OffsetTable table(sampler, acceptance, e == 0);
    const int n = sampler.sample_count();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, omm.size(), 8), [&](const tbb::blocked_range<std::size_t>& range) {
      set_ftz_daz();
      RTCIntersectContext ctx = coherent_context();
      Packet p;
      for (std::size_t i = range.begin(); i < range.end(); ++i) {
        // Ommatidia with their own acceptance angle get their own table.
        std::unique_ptr<OffsetTable> own;
        if (omm[i].acceptance_deg != acceptance) own = std::make_unique<OffsetTable>(sampler, omm[i].acceptance_deg, e == 0);
        const OffsetTable& t = own ? *own : table;
        const OmmatidiumFrame f = world_frame(omm[i], r);
        float acc_r = 0, acc_g = 0, acc_b = 0;
        for (int k0 = 0; k0 < n; k0 += 16) {
          const int m = std::min(16, n - k0);
          for (int l = 0; l < m; ++l) {
            const int k = k0 + l;
            const float c = t.c[k], sx = t.sx[k], sy = t.sy[k];
            p.set(l, ox, oy, oz, c * f.d[0] + sx * f.ea[0] + sy * f.ee[0], c * f.d[1] + sx * f.ea[1] + sy * f.ee[1],
                  c * f.d[2] + sx * f.ea[2] + sy * f.ee[2]);
          }
          p.finish(m);
          rtcIntersect16(p.valid, scene_.embree(), &ctx, &p.rh);
          for (int l = 0; l < m; ++l) {
            const Rgb col = shade_lane(scene_, p, l, background_);
            const float w = t.w[k0 + l];
            acc_r += w * col.r;
            acc_g += w * col.g;
            acc_b += w * col.b;
          }
        }
        out[base + i] = {acc_r, acc_g, acc_b};
      }
    });
  }
  return out;
}

Renderer::Rays Renderer::bee_rays(const CompoundEye& eye, const Sampler& sampler, const Pose& pose) const {
  Rays rays;
  const Eigen::Matrix3d r = pose.rotation();
  for (int e = 0; e < 2; ++e) {
    const auto& omm = eye.ommatidia(e);
    const Eigen::Vector3d o = pose.position() + r * eye.offset_m(e) - scene_.origin();
    for (const auto& om : omm) {
      const OffsetTable t(sampler, om.acceptance_deg, e == 0);
      const OmmatidiumFrame f = world_frame(om, r);
      for (int k = 0; k < sampler.sample_count(); ++k) {
        rays.ox.push_back(static_cast<float>(o.x()));
        rays.oy.push_back(static_cast<float>(o.y()));
        rays.oz.push_back(static_cast<float>(o.z()));
        rays.dx.push_back(t.c[k] * f.d[0] + t.sx[k] * f.ea[0] + t.sy[k] * f.ee[0]);
        rays.dy.push_back(t.c[k] * f.d[1] + t.sx[k] * f.ea[1] + t.sy[k] * f.ee[1]);
        rays.dz.push_back(t.c[k] * f.d[2] + t.sx[k] * f.ea[2] + t.sy[k] * f.ee[2]);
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
    std::size_t local = 0;
    for (std::size_t q = range.begin(); q < range.end(); ++q) {
      const std::size_t k0 = q * 16;
      const int m = static_cast<int>(std::min<std::size_t>(16, n - k0));
      for (int l = 0; l < m; ++l)
        p.set(l, rays.ox[k0 + l], rays.oy[k0 + l], rays.oz[k0 + l], rays.dx[k0 + l], rays.dy[k0 + l], rays.dz[k0 + l]);
      p.finish(m);
      rtcIntersect16(p.valid, scene_.embree(), &ctx, &p.rh);
      for (int l = 0; l < m; ++l) local += p.rh.hit.geomID[l] != RTC_INVALID_GEOMETRY_ID;
    }
    hits += local;
  });
  return hits.load();
}

}  // namespace beeview::render
