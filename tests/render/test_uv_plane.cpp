// Planar texture mappings (an orthophoto draped on a terrain): the scene finds
// them at load time, and the packet kernels then take uv from the hit point
// instead of reading the triangle's corners. The two must agree.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <embree3/rtcore.h>

#include "beeview/render/scene.h"
#include "scene_kernels.h"
#include "scene_util.h"
#include "texture_builder.h"

using namespace beeview::render;

// The library's planar-uv forms (scene_kernels.h), which SceneKernels::hit_uv16
// chooses between by CPU, are tested here on any machine.
using beeview::render::detail::SceneKernels;

namespace {
Rgb grey(double u, double) { return {static_cast<float>(u), 0.5f, 0.5f}; }

// Hills over a tilted plane; dx, dz in metres from the terrain's corner.
double height_m(double dx, double dz) { return 3 * std::sin(0.11 * dx) * std::cos(0.07 * dz) + 0.01 * dx; }

// A hilly G x G grid over [x0, x0 + size] x [z0, z0 + size] with the
// orthophoto mapping u = (x - x0) / size, v = 1 - (z - z0) / size; `bend`
// moves the uv of one inner vertex by that much.
Scene terrain(double x0, double z0, double size, int g, float bend = 0, int texture_px = 256,
              bool origin_at_zero = false) {
  SceneBuilder sb;
  if (origin_at_zero) sb.set_origin({0, 0, 0});
  const int t = sb.add_texture(beeview::test::texture_from(texture_px, texture_px, grey));
  const int m = sb.add_material({"ground", {1, 1, 1}, t, TextureWrap::Clamp});
  std::vector<double> pos;
  std::vector<float> uv;
  std::vector<std::uint32_t> tri;
  for (int j = 0; j <= g; ++j)
    for (int i = 0; i <= g; ++i) {
      const double x = x0 + size * i / g, z = z0 + size * j / g;
      pos.insert(pos.end(), {x, height_m(x - x0, z - z0), z});
      uv.insert(uv.end(), {static_cast<float>(static_cast<double>(i) / g), static_cast<float>(1.0 - static_cast<double>(j) / g)});
    }
  uv[2 * ((g / 2) * (g + 1) + g / 2)] += bend;
  for (int j = 0; j < g; ++j)
    for (int i = 0; i < g; ++i) {
      const std::uint32_t a = j * (g + 1) + i, b = a + 1, c = a + g + 1, d = c + 1;
      tri.insert(tri.end(), {a, c, b, b, c, d});
    }
  sb.add_mesh(pos, uv, tri, std::vector<std::int32_t>(tri.begin(), tri.end()), m);
  return std::move(sb).build(TextureFilter::Bilinear);
}

struct Agreement {
  double max_uv_diff = 0;
  int hits = 0;
};

// 16-ray packets from `from` (world) towards a fan of points at the height of
// the ground below `from` (terrain corner x0, z0): hit_uv16 against the
// corners' uv interpolated with Embree's barycentrics.
Agreement compare_with_barycentric(const Scene& scene, double x0, double z0, const Eigen::Vector3d& from,
                                   double reach_m) {
  Agreement a;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  const Eigen::Vector3d o = from - scene.origin();
  const float* tuv = SceneKernels(scene).triangle_uv(0);
  for (int p = 0; p < 64; ++p) {
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    alignas(64) float w[16], su[16], sv[16];
    for (int l = 0; l < 16; ++l) {
      const double ang = 0.1 * (16 * p + l), r = reach_m * (0.05 + 0.95 * ((16 * p + l) % 97) / 96.0);
      const Eigen::Vector3d target(from.x() + r * std::cos(ang), height_m(from.x() - x0, from.z() - z0) - 1,
                                   from.z() + r * std::sin(ang));
      const Eigen::Vector3d d = (target - from).normalized();
      rh.ray.org_x[l] = static_cast<float>(o.x()), rh.ray.org_y[l] = static_cast<float>(o.y());
      rh.ray.org_z[l] = static_cast<float>(o.z());
      rh.ray.dir_x[l] = static_cast<float>(d.x()), rh.ray.dir_y[l] = static_cast<float>(d.y());
      rh.ray.dir_z[l] = static_cast<float>(d.z());
      rh.ray.tnear[l] = 0, rh.ray.tfar[l] = std::numeric_limits<float>::infinity(), rh.ray.time[l] = 0;
      rh.ray.mask[l] = 0xFFFFFFFFu, rh.ray.id[l] = l, rh.ray.flags[l] = 0;
      rh.hit.geomID[l] = rh.hit.instID[0][l] = RTC_INVALID_GEOMETRY_ID;
      valid[l] = -1;
    }
    rtcIntersect16(valid, SceneKernels(scene).embree(), &ctx, &rh);
    for (int l = 0; l < 16; ++l) w[l] = rh.hit.geomID[l] == 0 ? 1.0f : 0.0f;
    SceneKernels(scene).hit_uv16(0, rh, w, su, sv);
    for (int l = 0; l < 16; ++l) {
      if (w[l] == 0) {
        EXPECT_EQ(su[l], 0.0f);
        EXPECT_EQ(sv[l], 0.0f);
        continue;
      }
      const float* t = &tuv[6 * static_cast<std::size_t>(rh.hit.primID[l])];
      const double u = t[0] + static_cast<double>(rh.hit.u[l]) * t[2] + static_cast<double>(rh.hit.v[l]) * t[4];
      const double v = t[1] + static_cast<double>(rh.hit.u[l]) * t[3] + static_cast<double>(rh.hit.v[l]) * t[5];
      a.max_uv_diff = std::max({a.max_uv_diff, std::fabs(su[l] - u), std::fabs(sv[l] - v)});
      ++a.hits;
    }
  }
  return a;
}
}  // namespace

TEST(UvPlane, IsFoundForAnOrthophotoOnHillyTerrain) {
  const Scene scene = terrain(-50, -50, 100, 40);
  const float* plane = SceneKernels(scene).uv_plane(0);
  ASSERT_NE(plane, nullptr);
  // u = (x + 50) / 100 and v = 1 - (z + 50) / 100 in world metres; the plane is
  // anchored at the mesh's centroid c (scene-local: world = local + origin),
  // which lies inside the terrain.
  const Eigen::Vector3d c = scene.origin() + Eigen::Vector3d(plane[8], plane[9], plane[10]);
  EXPECT_GT(c.x(), -50);
  EXPECT_LT(c.x(), 50);
  EXPECT_NEAR(plane[0], 0.01, 1e-7);
  EXPECT_NEAR(plane[1], 0.0, 1e-7);
  EXPECT_NEAR(plane[2], 0.0, 1e-7);
  EXPECT_NEAR(plane[3], (c.x() + 50) / 100, 1e-6);
  EXPECT_NEAR(plane[4], 0.0, 1e-7);
  EXPECT_NEAR(plane[5], 0.0, 1e-7);
  EXPECT_NEAR(plane[6], -0.01, 1e-7);
  EXPECT_NEAR(plane[7], 1 - (c.z() + 50) / 100, 1e-6);
  EXPECT_EQ(plane[11], 0.0f);
}

TEST(UvPlane, IsFoundForAFlatGroundWhereHeightGivesNoInformation) {
  SceneBuilder sb;
  const int t = sb.add_texture(beeview::test::texture_from(64, 64, grey));
  const int m = sb.add_material({"ground", {1, 1, 1}, t, TextureWrap::Repeat});
  sb.add_mesh({-10, 2, -10, 10, 2, -10, 10, 2, 10, -10, 2, 10}, {0, 0, 4, 0, 4, 4, 0, 4}, {0, 2, 1, 0, 3, 2},
              {0, 2, 1, 0, 3, 2}, m);
  const Scene scene = std::move(sb).build(TextureFilter::Bilinear);
  const float* plane = SceneKernels(scene).uv_plane(0);
  ASSERT_NE(plane, nullptr);
  // u = (x + 10) / 5, v = (z + 10) / 5; minimum norm: no slope along y.
  EXPECT_NEAR(plane[0], 0.2, 1e-7);
  EXPECT_NEAR(plane[1], 0.0, 1e-7);
  EXPECT_NEAR(plane[2], 0.0, 1e-7);
  EXPECT_NEAR(plane[4], 0.0, 1e-7);
  EXPECT_NEAR(plane[5], 0.0, 1e-7);
  EXPECT_NEAR(plane[6], 0.2, 1e-7);
  // The centroid (the quad's centre, y = 2) maps to its uv, (2, 2).
  const Eigen::Vector3d c = scene.origin() + Eigen::Vector3d(plane[8], plane[9], plane[10]);
  EXPECT_NEAR(c.y(), 2.0, 1e-6);
  EXPECT_NEAR(plane[3], (c.x() + 10) / 5, 1e-6);
  EXPECT_NEAR(plane[7], (c.z() + 10) / 5, 1e-6);
}

TEST(UvPlane, IsNotUsedForAtlasesOrBentMappings) {
  // A sphere's longitude/latitude mapping is not affine in position.
  SceneBuilder sb;
  const int t = sb.add_texture(beeview::test::texture_from(64, 64, grey));
  const int m = sb.add_material({"ball", {1, 1, 1}, t, TextureWrap::Repeat});
  beeview::test::add_sphere(sb, {0, 0, 0}, 1.0, m);
  EXPECT_EQ(SceneKernels(std::move(sb).build(TextureFilter::Bilinear)).uv_plane(0), nullptr);
  // One vertex off by 1/16 texel of a 256 texture (the limit is 1/256 texel).
  EXPECT_EQ(SceneKernels(terrain(-50, -50, 100, 40, 1.0f / (16 * 256))).uv_plane(0), nullptr);
  // ... and within the limit (1/1024 texel): still planar.
  EXPECT_NE(SceneKernels(terrain(-50, -50, 100, 40, 1.0f / (1024 * 256))).uv_plane(0), nullptr);
  // An untextured mesh has no packet texture and no plane.
  SceneBuilder plain;
  const int pm = plain.add_material({"plain", {0.5, 0.5, 0.5}, -1, TextureWrap::Repeat});
  plain.add_mesh({0, 0, 0, 1, 0, 0, 0, 0, 1}, {0, 0, 1, 0, 0, 1}, {0, 1, 2}, {0, 1, 2}, pm);
  EXPECT_EQ(SceneKernels(std::move(plain).build(TextureFilter::Bilinear)).uv_plane(0), nullptr);
}

TEST(UvPlane, GivesTheInterpolatedCoordinatesAtEveryHitNearAndFar) {
  // Near: a bee 5 m above a 100 m terrain. uv agree to 1e-6 (1/4000 texel of 256).
  const Scene near_scene = terrain(-50, -50, 100, 40);
  const Agreement a = compare_with_barycentric(near_scene, -50, -50, {0, 5, 0}, 45);
  EXPECT_GT(a.hits, 900);
  EXPECT_LT(a.max_uv_diff, 1e-6);
  // Far: a 4 km terrain in UTM-sized coordinates (scene-local floats), hits up
  // to 1.9 km away at grazing angles: within 1/256 texel of a 4096 texture.
  const Scene far_scene = terrain(491000, 5629000, 4000, 200, 0, 4096);
  ASSERT_NE(SceneKernels(far_scene).uv_plane(0), nullptr);
  const Agreement b = compare_with_barycentric(far_scene, 491000, 5629000, {493000, 60, 5631000}, 1900);
  EXPECT_GT(b.hits, 900);
  EXPECT_LT(b.max_uv_diff, 1.0 / (256 * 4096));
}

TEST(UvPlane, StaysExactForASmallMeshFarFromTheSceneOrigin) {
  // A 2 m orthophoto quad (1024 texels) 7 km from the scene's origin (a
  // multi-tile scene): the float error must follow the mesh and the viewing
  // distance, not the distance to the origin. Within 1/256 texel of the
  // barycentric uv (unanchored, the plane would be ~0.1 texel off here).
  const Scene scene = terrain(5000, 5000, 2, 4, 0, 1024, /*origin_at_zero=*/true);
  ASSERT_NE(SceneKernels(scene).uv_plane(0), nullptr);
  const Agreement a = compare_with_barycentric(scene, 5000, 5000, {5001, 3, 5001}, 0.9);
  EXPECT_GT(a.hits, 900);
  EXPECT_LT(a.max_uv_diff, 1.0 / (256 * 1024));
}

TEST(UvPlane, ScalarAvx2AndAvx512FormsGiveTheSameBits) {
  // Rays from a bee 40 m above a 4 km terrain (random, deterministic): the
  // plain, AVX2 and (through hit_uv16, where the CPU has it) AVX-512 forms of
  // the planar uv agree bit for bit, including the zeroed lanes.
  const Scene scene = terrain(491000, 5629000, 4000, 200, 0, 4096);
  const float* plane = SceneKernels(scene).uv_plane(0);
  ASSERT_NE(plane, nullptr);
  std::uint32_t seed = 12345;
  auto rnd = [&] { return (seed = seed * 1664525u + 1013904223u) / 4294967296.0f; };
  int compared = 0;
  for (int p = 0; p < 100; ++p) {
    alignas(64) RTCRayHit16 rh{};
    alignas(64) float w[16], s0[16], v0[16], s1[16], v1[16], s2[16], v2[16];
    for (int l = 0; l < 16; ++l) {
      rh.ray.org_x[l] = 100 * rnd() - 50, rh.ray.org_y[l] = 40, rh.ray.org_z[l] = 100 * rnd() - 50;
      rh.ray.dir_x[l] = rnd() - 0.5f, rh.ray.dir_y[l] = -0.05f - rnd(), rh.ray.dir_z[l] = rnd() - 0.5f;
      rh.ray.tfar[l] = 3000 * rnd();
      rh.hit.geomID[l] = 0, rh.hit.primID[l] = 0;
      w[l] = rnd() < 0.8f ? rnd() : 0.0f;
    }
    const float* org[3] = {rh.ray.org_x, rh.ray.org_y, rh.ray.org_z};
    const float* dir[3] = {rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z};
    plane_uv16_scalar(plane, org, dir, rh.ray.tfar, w, s0, v0);
    SceneKernels(scene).hit_uv16(0, rh, w, s1, v1);
    for (int l = 0; l < 16; ++l) {
      EXPECT_EQ(s0[l], s1[l]);
      EXPECT_EQ(v0[l], v1[l]);
      if (!(w[l] > 0)) {
        EXPECT_EQ(s0[l], 0.0f);
      }
      ++compared;
    }
#if defined(__x86_64__)
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
      plane_uv16_avx2(plane, org, dir, rh.ray.tfar, w, s2, v2);
      for (int l = 0; l < 16; ++l) {
        EXPECT_EQ(s0[l], s2[l]);
        EXPECT_EQ(v0[l], v2[l]);
      }
    }
#endif
  }
  EXPECT_EQ(compared, 1600);
}
