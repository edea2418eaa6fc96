// The bee-view kernel (docs/renderer.md, "The kernels' source"): every
// ommatidium's acceptance cone traced as 16-ray packets and shaded into one
// colour, with adaptive refinement where its probes disagree. A class template
// on the instruction-set tag Isa (kernels.h) and the effect set Fx
// (packet_kernel.h).
#pragma once

#include "kernel_deps.h"
#include "packet_kernel.h"

namespace beeview::render::kernels {

// What an ommatidium's probe rays saw, for adaptive refinement.
template <class Isa>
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

// World-frame (local BVH frame) axis and tangent vectors of an ommatidium.
template <class Isa>
struct OmmatidiumFrame {
  float d[3], ea[3], ee[3];

  static BEEVIEW_KERNEL_INLINE OmmatidiumFrame of(const EyeOmmatidium& o, const Eigen::Matrix3d& r) {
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
  // Rotates the tangent vectors (the pattern) about the axis for ommatidium
  // `index`: angle 2π frac((index + 1) φ), φ the golden ratio. With FMA
  // (the AVX-512 kernels) the second product is fused into each sum, written
  // out so that the rounding does not depend on how the compiler inlines and
  // vectorises the code around it.
  BEEVIEW_KERNEL_INLINE void rotate(std::size_t index) {
    const double turns = std::fmod(static_cast<double>(index + 1) * 0.6180339887498949, 1.0);
    const double a = 2 * kPi * turns;
    const float c = static_cast<float>(std::cos(a)), s = static_cast<float>(std::sin(a));
    for (int k = 0; k < 3; ++k) {
      const float x = ea[k], y = ee[k];
      if constexpr (Isa::kAvx512) {
        ea[k] = std::fma(s, y, c * x);
        ee[k] = std::fma(c, y, -s * x);
      } else {
        ea[k] = c * x + s * y;
        ee[k] = -s * x + c * y;
      }
    }
  }
};

// Packets traced before the batch is shaded (an ommatidium of up to 480 rays
// is one batch), so that Embree's traversal and the shading run in longer
// stretches instead of alternating every packet (docs/renderer.md, "Speed").
constexpr int kBatch = 30;

template <class Isa, class Fx>
class EyeKernel {
 public:
  explicit EyeKernel(const EyeJob& job)
      : job_(job),
        r_(job.pose.rotation()),
        own_origins_(job.eye.has_ommatidium_origins()),
        refine_(job.integration.refine ? &*job.integration.refine : nullptr),
        depth_ratio_(static_cast<float>(job.integration.depth_ratio)),
        background_(mapped_background(job)) {}

  // Both eyes; then the job's stats.
  void run() {
    for (int e = 0; e < 2; ++e) render_eye(e);
    job_.stats.rays = rays_.load(), job_.stats.shadow_rays = shadow_rays_.load(), job_.stats.refined = refined_.load();
  }

 private:
  using PacketT = Packet<Isa>;
  using MissT = Miss<Isa>;
  using ProbeT = Probe<Isa>;
  using Frame = OmmatidiumFrame<Isa>;
  using Context = ShadeContext<Isa>;
  using Shader = PacketShader<Isa, Fx>;
  using Neighbours = std::vector<std::array<std::uint32_t, 6>>;

  // One eye: its ray origin, the offset tables of its first ommatidium's
  // acceptance angle, and (refinement) its ommatidia's probes.
  struct Eye {
    int e;                // 0: left, 1: right
    const std::vector<EyeOmmatidium>& omm;
    std::size_t base;     // index of omm[0] in the job's output
    float origin[3];      // the eye's ray origin, scene-local
    MissT sky;            // what misses from there see
    double acceptance;    // omm[0]'s acceptance angle: `table` and `refine_table` are for it
    detail::ConeOffsets pattern;
    std::optional<detail::ConeOffsets> refine_pattern;
    detail::OffsetTable table, refine_table;
    bool varying = false;       // some ommatidium has another angle (and fills its own tables)
    std::vector<ProbeT> probes;  // refinement: what pass 0 saw, per ommatidium
    const Neighbours& near;      // refinement: the 6 nearest neighbours of each ommatidium

    Eye(const EyeKernel& k, int e) : Eye(k, e, k.job_.pose.position() + k.r_ * k.job_.eye.offset_m(e)) {}
    Eye(const EyeKernel& k, int e, const Eigen::Vector3d& world)
        : e(e),
          omm(k.job_.eye.ommatidia(e)),
          base(e == 0 ? 0 : k.job_.eye.ommatidia(0).size()),
          sky(k.job_.skydome, world),
          acceptance(omm[0].acceptance_deg),
          pattern(k.job_.sampler, e == 0),
          table(pattern.make_table()),
          probes(k.refine_ ? omm.size() : 0),
          near(k.refine_ && omm.size() > 1 ? k.job_.eye.neighbours(e) : no_neighbours()) {
      const Eigen::Vector3d o = world - k.job_.scene.origin();
      origin[0] = static_cast<float>(o.x());
      origin[1] = static_cast<float>(o.y());
      origin[2] = static_cast<float>(o.z());
      pattern.fill(table, acceptance);
      if (k.refine_) {
        refine_pattern.emplace(*k.refine_, e == 0);
        refine_table = refine_pattern->make_table();
        refine_pattern->fill(refine_table, acceptance);
      }
      for (const auto& om : omm) varying = varying || om.acceptance_deg != acceptance;
    }
    static const Neighbours& no_neighbours() {
      static const Neighbours none;
      return none;
    }
  };

  // One task's packets, scratch tables (no allocation per ommatidium),
  // sums and counts.
  struct Task {
    TraceContext<Isa> trace;
    PacketT qs[kBatch];
    detail::OffsetTable scratch, refine_scratch;
    std::size_t rays = 0, shadow_rays = 0, refined = 0;
    Sums<Isa> acc;

    explicit Task(const Eye& eye) {
      for (PacketT& q : qs) q.set_origin(eye.origin[0], eye.origin[1], eye.origin[2]);
      if (eye.varying) {
        scratch = eye.pattern.make_table();
        if (eye.refine_pattern) refine_scratch = eye.refine_pattern->make_table();
      }
    }
  };

  // Pass 0: every ommatidium with the sampler (the probes, with
  // refinement); pass 1: refinement where the probes disagree.
  void render_eye(int e) {
    const std::size_t n = job_.eye.ommatidia(e).size();
    if (n == 0) return;
    Eye eye(*this, e);
    for (int pass = 0; pass < (refine_ ? 2 : 1); ++pass) {
      if (job_.record) {
        render_range(eye, 0, n, pass);
      } else {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8), [&](const tbb::blocked_range<std::size_t>& range) {
          render_range(eye, range.begin(), range.end(), pass);
        });
      }
    }
  }

  void render_range(Eye& eye, std::size_t begin, std::size_t end, int pass) {
    Task t(eye);
    for (std::size_t i = begin; i < end; ++i) render_ommatidium(eye, t, i, pass);
    rays_ += t.rays, shadow_rays_ += t.shadow_rays, refined_ += t.refined;
  }

  BEEVIEW_KERNEL_INLINE void render_ommatidium(Eye& eye, Task& t, std::size_t i, int pass) {
    if (pass == 1 && probes_agree(eye, i)) return;
    const double acc_deg = eye.omm[i].acceptance_deg;
    // .eye eyes: every ommatidium's rays start at its own focal point.
    std::optional<MissT> own_sky;
    if (own_origins_) {
      const Eigen::Vector3d oi = local_origin(eye.e, i);
      const float ox = static_cast<float>(oi.x()), oy = static_cast<float>(oi.y()), oz = static_cast<float>(oi.z());
      for (PacketT& q : t.qs) q.set_origin(ox, oy, oz);
      if (Fx::kSky) own_sky.emplace(job_.skydome, Eigen::Vector3d(oi + job_.scene.origin()));
    }
    Context c = Context::make(job_.scene, own_sky ? *own_sky : eye.sky, job_.renderer.effects());
    Frame f = Frame::of(eye.omm[i], r_);
    if (job_.integration.rotate) f.rotate(eye.base + i);
    const double acc_rad = acc_deg * kDegToRad;
    t.acc.clear();
    if (pass == 0) {
      const detail::OffsetTable& tab = table_for(eye.pattern, eye.table, t.scratch, acc_deg, eye.acceptance);
      integrate(t, c, f, acc_rad, tab, job_.sampler.sample_count(), job_.sampler.cell_width(),
                refine_ ? &eye.probes[i] : nullptr);
    } else {
      const detail::OffsetTable& tab =
          table_for(*eye.refine_pattern, eye.refine_table, t.refine_scratch, acc_deg, eye.acceptance);
      integrate(t, c, f, acc_rad, tab, refine_->sample_count(), refine_->cell_width(), nullptr);
      ++t.refined;
    }
    finish(t, eye.base + i);
  }

  // Refinement: ommatidium i's probes agree among themselves and with its
  // neighbours' (else an edge near the rim of its cone, which its own probes missed).
  BEEVIEW_KERNEL_INLINE bool probes_agree(const Eye& eye, std::size_t i) const {
    bool agree = eye.probes[i].agree(depth_ratio_, Fx::kSky);
    for (int k = 0; agree && !eye.near.empty() && k < 6; ++k)
      agree = eye.probes[i].agrees_with(eye.probes[eye.near[i][k]], depth_ratio_, Fx::kSky);
    return agree;
  }

  // The eye's table, or for another acceptance angle the task's scratch
  // table, filled for it.
  static BEEVIEW_KERNEL_INLINE const detail::OffsetTable& table_for(const detail::ConeOffsets& pattern,
                                                                    const detail::OffsetTable& eye_table,
                                                                    detail::OffsetTable& scratch, double acc_deg,
                                                                    double eye_acc_deg) {
    if (acc_deg == eye_acc_deg) return eye_table;
    pattern.fill(scratch, acc_deg);
    return scratch;
  }

  // The n rays of table `tab` around frame f, traced kBatch packets at a
  // time, then shaded into t.acc.
  BEEVIEW_KERNEL_INLINE void integrate(Task& t, Context& c, const Frame& f, double acc_rad,
                                       const detail::OffsetTable& tab, int n, double cell_width, ProbeT* probe) {
    c.spread_rad = static_cast<float>(acc_rad * cell_width);
    if constexpr (Fx::kSky && Fx::kFiltered)
      c.set_sky_lod(fast_log2<Isa>(std::fmax(kFootprintScale * c.spread_rad * job_.skydome->panorama().width() /
                                                 6.28318530717958647692f, 1e-30f)));
    for (int b0 = 0; b0 < n; b0 += 16 * kBatch) {
      const int b1 = std::min(n, b0 + 16 * kBatch);
      for (int k0 = b0, j = 0; k0 < b1; k0 += 16, ++j) {
        generate_rays(t.qs[j], tab, k0, std::min(16, n - k0), f);
        trace(t, t.qs[j], std::min(16, n - k0));
      }
      for (int k0 = b0, j = 0; k0 < b1; k0 += 16, ++j) shade(t, c, t.qs[j], &tab.w[k0], std::min(16, n - k0), probe);
    }
  }

  // Packet q's directions, samples k0 .. k0 + 15 of the table:
  // cos(rho) axis + sin(rho) (x e_az + y e_el); lanes >= used off.
  BEEVIEW_KERNEL_INLINE void generate_rays(PacketT& q, const detail::OffsetTable& tab, int k0, int used,
                                           const Frame& f) {
    const float* cc = &tab.c[k0];
    const float* sx = &tab.sx[k0];
    const float* sy = &tab.sy[k0];
    for (int l = 0; l < 16; ++l) {
      q.rh.ray.dir_x[l] = cc[l] * f.d[0] + sx[l] * f.ea[0] + sy[l] * f.ee[0];
      q.rh.ray.dir_y[l] = cc[l] * f.d[1] + sx[l] * f.ea[1] + sy[l] * f.ee[1];
      q.rh.ray.dir_z[l] = cc[l] * f.d[2] + sx[l] * f.ea[2] + sy[l] * f.ee[2];
    }
    q.reset(used);
  }

  BEEVIEW_KERNEL_INLINE void trace(Task& t, PacketT& q, int used) {
    if (Renderer::Rays* record = job_.record)
      for (int l = 0; l < used; ++l) {
        record->ox.push_back(q.rh.ray.org_x[l]), record->oy.push_back(q.rh.ray.org_y[l]);
        record->oz.push_back(q.rh.ray.org_z[l]), record->dx.push_back(q.rh.ray.dir_x[l]);
        record->dy.push_back(q.rh.ray.dir_y[l]), record->dz.push_back(q.rh.ray.dir_z[l]);
      }
    q.intersect(job_.scene, t.trace);
    t.rays += static_cast<std::size_t>(used);
  }

  // Packet q's hits and misses, weighted w, into t.acc (and the probe).
  BEEVIEW_KERNEL_INLINE void shade(Task& t, const Context& c, PacketT& q, const float* w, int used, ProbeT* probe) {
    const typename Shader::Result res =
        Shader::shade(c, q.rh, w, used, t.acc.r, t.acc.g, t.acc.b, t.acc.miss, &t.trace.ctx);
    if (probe) probe->add(q.rh, used, res.sky_masks);
    if constexpr (Fx::kSun) t.shadow_rays += static_cast<std::size_t>(res.shadow_rays);
  }

  // The ommatidium's colour from t.acc (misses: the background, or black
  // where the skydome shaded them).
  BEEVIEW_KERNEL_INLINE void finish(const Task& t, std::size_t index) const {
    job_.out[index] = t.acc.colour(Fx::kSky ? Rgb{0, 0, 0} : background_);
  }

  // The background colour, through the sky's receptor map with receptors.
  static Rgb mapped_background(const EyeJob& job) {
    Rgb b = job.renderer.background();
    if constexpr (Fx::kReceptors) {
      const Rgb rgb = b;
      apply_receptor_map(job.renderer.effects().receptors->sky.m.data(), rgb.r, rgb.g, rgb.b, b.r, b.g, b.b);
    }
    return b;
  }

  // Ray origin of ommatidium i of eye e relative to the scene's local origin,
  // in double precision: CompoundEye::ray_origin_m minus the scene origin,
  // computed without passing through world coordinates of UTM magnitude.
  BEEVIEW_KERNEL_INLINE Eigen::Vector3d local_origin(int e, std::size_t i) const {
    const Pose& pose = job_.pose;
    return (pose.position() - job_.scene.origin()) +
           pose.rotation() * (job_.eye.offset_m(e) + job_.eye.ommatidia(e)[i].origin_m);
  }

  const EyeJob& job_;
  const Eigen::Matrix3d r_;  // the pose's rotation
  const bool own_origins_;
  const Sampler* refine_;    // Integration::refine, or null
  const float depth_ratio_;
  const Rgb background_;
  std::atomic<std::size_t> rays_{0}, shadow_rays_{0}, refined_{0};
};

}  // namespace beeview::render::kernels
