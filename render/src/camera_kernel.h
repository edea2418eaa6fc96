// The camera kernel and the benchmark's trace-only loop (docs/renderer.md,
// "The kernels' source"). Cameras: one ray per pixel, 4 x 4 pixel tiles as
// 16-wide packets, shaded by the same packet shader as the bee view (texture
// lookups bilinear: a camera pixel has no acceptance cone).
#pragma once

#include "kernel_deps.h"
#include "packet_kernel.h"

namespace beeview::render::kernels {

template <class Isa, class Fx>
class CameraKernel {
  static_assert(!Fx::kFiltered, "camera lookups are bilinear");

 public:
  explicit CameraKernel(const CameraJob& job)
      : job_(job),
        sky_(job.skydome, job.pose.position()),
        r_(job.pose.rotation()),
        tiles_x_((job.width + 3) / 4),
        tiles_y_((job.height + 3) / 4),
        miss_colour_(Fx::kSky ? Rgb{0, 0, 0} : job.renderer.background()) {
    const Eigen::Vector3d o = job.pose.position() - job.scene.origin();
    origin_[0] = static_cast<float>(o.x());
    origin_[1] = static_cast<float>(o.y());
    origin_[2] = static_cast<float>(o.z());
  }

  void run() {
    const Context c = Context::make(job_.scene, sky_, job_.renderer.effects());
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x_ * tiles_y_), [&](const tbb::blocked_range<int>& range) {
      TraceContext<Isa> trace;
      PacketT p;
      p.set_origin(origin_[0], origin_[1], origin_[2]);
      for (int t = range.begin(); t < range.end(); ++t) render_tile(c, trace, p, t);
    });
  }

 private:
  using PacketT = Packet<Isa>;
  using Context = ShadeContext<Isa>;

  BEEVIEW_KERNEL_INLINE void render_tile(const Context& c, TraceContext<Isa>& trace, PacketT& p, int t) const {
    int px[16], py[16];
    const int tx = (t % tiles_x_) * 4, ty = (t / tiles_x_) * 4;
    int n = 0;
    for (int y = ty; y < std::min(ty + 4, job_.height); ++y)
      for (int x = tx; x < std::min(tx + 4, job_.width); ++x) {
        const Eigen::Vector3d d = r_ * job_.direction(x, y);
        p.set_dir(n, static_cast<float>(d.x()), static_cast<float>(d.y()), static_cast<float>(d.z()));
        px[n] = x;
        py[n] = y;
        ++n;
      }
    for (int l = n; l < 16; ++l) p.set_dir(l, 0, 0, -1);
    p.reset(n);
    p.intersect(job_.scene, trace);
    alignas(64) float w[16];
    for (int l = 0; l < 16; ++l) w[l] = l < n ? 1.0f : 0.0f;  // one ray per pixel
    Sums<Isa> s;
    PacketShader<Isa, Fx>::shade(c, p.rh, w, n, s.r, s.g, s.b, s.miss, &trace.ctx);
    for (int l = 0; l < n; ++l) {
      job_.img.at(px[l], py[l], 0) = s.r[l] + s.miss[l] * miss_colour_.r;
      job_.img.at(px[l], py[l], 1) = s.g[l] + s.miss[l] * miss_colour_.g;
      job_.img.at(px[l], py[l], 2) = s.b[l] + s.miss[l] * miss_colour_.b;
    }
  }

  const CameraJob& job_;
  const Miss<Isa> sky_;  // the skydome (or the background) as the camera's rays see it
  const Eigen::Matrix3d r_;
  const int tiles_x_, tiles_y_;
  const Rgb miss_colour_;
  float origin_[3];
};

// The benchmark's limit: rays traced only, 16 at a time, no shading.
template <class Isa>
std::size_t trace_rays(const Scene& scene, const Renderer::Rays& rays) {
  const std::size_t n = rays.dx.size();
  const std::size_t packets = (n + 15) / 16;
  std::atomic<std::size_t> hits{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, packets, 16), [&](const tbb::blocked_range<std::size_t>& range) {
    TraceContext<Isa> trace;
    Packet<Isa> p;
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
      p.intersect(scene, trace);
      for (int l = 0; l < m; ++l) local += p.rh.hit.geomID[l] != RTC_INVALID_GEOMETRY_ID;
    }
    hits += local;
  });
  return hits.load();
}

}  // namespace beeview::render::kernels
