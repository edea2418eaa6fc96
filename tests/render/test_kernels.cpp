// The renderer's two compiled kernel copies (generic x86-64 and AVX-512)
// compute the same colours: same rays, same texels, same weights, up to
// float rounding (FMA contraction) in the ray directions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "beeview/render/compound_eye.h"
#include "beeview/render/renderer.h"
#include "beeview/render/skydome.h"
#include "scene_util.h"
#include "texture_builder.h"

using namespace beeview::render;

namespace {
Rgb stripes(double u, double v) {
  const double s = 0.5 + 0.45 * std::sin(40 * u) * std::cos(25 * v);
  return {static_cast<float>(s), static_cast<float>(0.3 + 0.4 * v), static_cast<float>(1 - s)};
}

// A textured ground (y = 0, 200 m square, texture repeated) and a textured
// sphere, so that packets see ground, sphere, edges and sky.
Scene ground_and_sphere(TextureFilter filter) {
  SceneBuilder sb;
  const int t = sb.add_texture(beeview::test::texture_from(256, 256, stripes));
  const int m = sb.add_material({"ground", {1, 1, 1}, t, TextureWrap::Repeat});
  sb.add_mesh({-100, 0, -100, 100, 0, -100, 100, 0, 100, -100, 0, 100}, {0, 0, 20, 0, 20, 20, 0, 20}, {0, 2, 1, 0, 3, 2},
              {0, 2, 1, 0, 3, 2}, m);
  beeview::test::add_sphere(sb, {0, 1.5, -4}, 1.0, m);
  return std::move(sb).build(filter);
}

CompoundEye wide_eye() {
  std::vector<beeview::eye::Direction> dirs;
  for (double a = -90; a <= 90; a += 4.0)
    for (double e = -50; e <= 60; e += 4.0) dirs.push_back({a, e});
  return CompoundEye(dirs, 3.0);
}

struct Difference {
  double max = 0, mean = 0;
  int differing = 0;  // ommatidia with any channel more than 1e-4 apart
};
Difference compare(const std::vector<Rgb>& a, const std::vector<Rgb>& b) {
  Difference d;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double e = std::max({std::fabs(a[i].r - b[i].r), std::fabs(a[i].g - b[i].g), std::fabs(a[i].b - b[i].b)});
    d.max = std::max(d.max, e);
    d.mean += e / static_cast<double>(a.size());
    d.differing += e > 1e-4;
  }
  return d;
}

// True when this CPU has every AVX-512 subset the fused kernels use (x86-64-v4).
bool cpu_has_avx512() {
#if defined(__x86_64__)
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw") &&
         __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512cd");
#else
  return false;
#endif
}
}  // namespace

TEST(Kernels, GenericAndAvx512CopiesGiveTheSameColoursForEveryEffectSet) {
  // Without AVX-512 both runs would be the generic copy, compared with itself.
  if (!cpu_has_avx512()) GTEST_SKIP() << "this CPU has no AVX-512 (x86-64-v4): there is no second copy to compare";
  const Skydome sky(beeview::test::texture_from(720, 120, stripes), {0, 0, 0}, 500, -20, 80, 0, {0, 1, 0}, {0, 0, -1});
  const CompoundEye eye = wide_eye();
  const Sampler sampler(SamplerKind::Disk, 64);
  Pose pose;
  pose.set_position({0.2, 1.2, 0.5});
  pose.set_direction({0, -0.1, -1});
  for (TextureFilter filter : {TextureFilter::Bilinear, TextureFilter::Filtered}) {
    const Scene scene = ground_and_sphere(filter);
    for (int fx = 0; fx < 4; ++fx) {
      SCOPED_TRACE(to_string(filter) + ", effects set " + std::to_string(fx));
      Renderer r(scene);
      r.set_skydome(&sky);
      Effects e;
      if (fx & 1) e.sun = SunLight{Eigen::Vector3d(0.3, 0.8, 0.2), 0.3, true};
      if (fx & 2) e.haze = Haze{30.0, {0.8f, 0.85f, 0.9f}};
      r.set_effects(e);
      r.set_kernels(Renderer::Kernels::Generic);
      EXPECT_EQ(r.kernel_name(), "generic");
      const std::vector<Rgb> generic = r.render(eye, sampler, pose);
      r.set_kernels(Renderer::Kernels::Auto);
      const std::vector<Rgb> best = r.render(eye, sampler, pose);
      // Every compiler beeview supports builds the AVX-512 copy (render_kernels_avx512.cpp).
      ASSERT_EQ(r.kernel_name(), "avx512");
      ASSERT_EQ(generic.size(), best.size());
      // The view is not trivial: sky, ground and sphere all contribute.
      double lo = 1, hi = 0;
      for (const Rgb& c : generic) lo = std::min<double>(lo, c.g), hi = std::max<double>(hi, c.g);
      EXPECT_GT(hi - lo, 0.2);
      const Difference d = compare(generic, best);
      EXPECT_LT(d.mean, 2e-5) << r.kernel_name();  // measured: ~3e-7, max 1.3e-5
      // A ray direction one float ulp apart may flip an edge ray (weight ~1/64).
      EXPECT_LT(d.max, 0.02) << r.kernel_name();
      EXPECT_LE(d.differing, static_cast<int>(eye.size() / 100)) << r.kernel_name();
      // The cameras too.
      PinholeCamera cam;
      cam.width = 96;
      cam.height = 64;
      cam.vfov_deg = 60;
      r.set_kernels(Renderer::Kernels::Generic);
      const Image ig = r.render(cam, pose);
      r.set_kernels(Renderer::Kernels::Auto);
      const Image ib = r.render(cam, pose);
      double cam_max = 0;
      for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x)
          for (int c = 0; c < 3; ++c) cam_max = std::max<double>(cam_max, std::fabs(ig.at(x, y, c) - ib.at(x, y, c)));
      EXPECT_LT(cam_max, 1e-3);
    }
  }
}
