// Hard cases of the renderer (docs/hard-cases.md): each states its expected value, bound
// or exact error. Degenerate sample counts and cones, cameras at the poles of
// their own frame, texture coordinates outside [0, 1], tiny and lopsided
// textures, degenerate and grazing geometry, non-finite input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "beeview/core/input_error.h"
#include "beeview/render/camera.h"
#include "beeview/render/compound_eye.h"
#include "beeview/render/effects.h"
#include "beeview/render/image.h"
#include "beeview/render/renderer.h"
#include "beeview/render/sampler.h"
#include "scene_util.h"
#include "test_util.h"
#include "texture_builder.h"

using namespace beeview::render;
using beeview::InputError;

namespace {
Rgb swirl(double u, double v) {
  return {static_cast<float>(0.5 + 0.4 * std::sin(9 * u)), static_cast<float>(0.5 + 0.4 * std::cos(7 * v)),
          static_cast<float>(u * v)};
}
Rgb constant(double, double) { return {0.2f, 0.6f, 0.4f}; }

// Three ommatidia of the right eye (and their mirror images).
CompoundEye three_ommatidia(double acceptance_deg) {
  return CompoundEye({{0, 0}, {30, 10}, {60, -20}}, acceptance_deg);
}

double max_abs_diff(const std::vector<Rgb>& a, const std::vector<Rgb>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    d = std::max({d, static_cast<double>(std::fabs(a[i].r - b[i].r)), static_cast<double>(std::fabs(a[i].g - b[i].g)),
                  static_cast<double>(std::fabs(a[i].b - b[i].b))});
  return d;
}
}  // namespace

// One sample, for every pattern: the axis itself (offset 0) with weight 1.
TEST(HardCases, OneSampleIsTheAxisWithWeightOneForEveryPattern) {
  for (SamplerKind k : {SamplerKind::Disk, SamplerKind::Square, SamplerKind::Vogel}) {
    const Sampler s(k, 1);
    ASSERT_EQ(s.sample_count(), 1) << to_string(k);
    EXPECT_EQ(s.offsets()[0].norm(), 0.0) << to_string(k);
    EXPECT_DOUBLE_EQ(s.weights()[0], 1.0) << to_string(k);
  }
}

// 0 or -3 samples: the exact error for the sample count.
TEST(HardCases, ZeroOrNegativeSampleCountsAreAClearError) {
  for (int n : {0, -3}) {
    try {
      Sampler(SamplerKind::Disk, n);
      FAIL() << n;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "samples: must be in [1, 1000000], got " + std::to_string(n));
    }
  }
}

// An acceptance angle of 1e-6 deg: 441 samples give the axis ray's colour to 1e-5.
TEST(HardCases, AcceptanceOf1e6DegreesSeesExactlyWhatTheAxisRaySees) {
  const Scene scene = beeview::test::inside_sphere({0, 0, 0}, 5, beeview::test::texture_from(128, 64, swirl),
                                                   TextureFilter::Bilinear);
  Renderer r(scene);
  Pose pose;
  const auto axis = r.render(three_ommatidia(1e-6), Sampler(SamplerKind::Disk, 1), pose);
  const auto cone = r.render(three_ommatidia(1e-6), Sampler(SamplerKind::Disk, 441), pose);
  ASSERT_EQ(axis.size(), 6u);
  EXPECT_LT(max_abs_diff(axis, cone), 1e-5);
}

// Cones of 90 and 179 deg inside a uniform sphere: the colour to 2e-6 (weights
// sum to 1, none underflows into NaN).
TEST(HardCases, WideConesOf90And179DegreesGiveTheUniformColourExactly) {
  // Inside a uniformly coloured sphere every ray sees (0.2, 0.6, 0.4) (8-bit:
  // 51/255, 153/255, 102/255), so any weighting must too: weights sum to 1 and
  // no weight underflows into NaN, however wide the cone.
  const Scene scene = beeview::test::inside_sphere({0, 0, 0}, 5, beeview::test::texture_from(16, 8, constant),
                                                   TextureFilter::Bilinear);
  Renderer r(scene);
  for (double acc : {90.0, 179.0}) {
    for (SamplerKind k : {SamplerKind::Disk, SamplerKind::Vogel}) {
      const auto c = r.render(three_ommatidia(acc), Sampler(k, 441), Pose());
      for (const Rgb& p : c) {
        EXPECT_NEAR(p.r, 51 / 255.0, 2e-6) << acc;
        EXPECT_NEAR(p.g, 153 / 255.0, 2e-6) << acc;
        EXPECT_NEAR(p.b, 102 / 255.0, 2e-6) << acc;
      }
    }
  }
}

// Regression: rays exactly through shared vertices and edges of a closed mesh
// see the mesh, never the background (Embree robust mode).
TEST(HardCases, RaysThroughSharedVerticesAndEdgesDoNotLeakThroughAClosedMesh) {
  // Regression (found by the wide-cone case below): without Embree's robust
  // (watertight) mode, a ray through a vertex or along an edge shared by
  // triangles of a closed mesh could pass between them. Here the sphere's
  // vertices lie every 7.5 degrees, and so do these ommatidia: every colour
  // must be the sphere's, never the background.
  const Scene scene = beeview::test::inside_sphere({0, 0, 0}, 5, beeview::test::texture_from(16, 8, constant),
                                                   TextureFilter::Bilinear);
  Renderer r(scene);
  r.set_background({1, 0, 1});
  std::vector<beeview::eye::Direction> dirs;
  for (int a = 0; a <= 8; ++a)
    for (int e = -4; e <= 4; ++e) dirs.push_back({7.5 * a, 7.5 * e});
  for (int n : {1, 4, 16}) {
    const auto c = r.render(CompoundEye(dirs, 1e-6), Sampler(SamplerKind::Disk, n), Pose());
    ASSERT_EQ(c.size(), 2 * dirs.size());
    for (std::size_t i = 0; i < c.size(); ++i) {
      EXPECT_NEAR(c[i].r, 51 / 255.0, 2e-6) << n << " samples, ommatidium " << i;
      EXPECT_NEAR(c[i].g, 153 / 255.0, 2e-6) << n << " samples, ommatidium " << i;
    }
  }
}

// Looking straight up or down with an up hint parallel to the view: an
// orthonormal right-handed frame (1e-12), and rolling there keeps the forward axis.
TEST(HardCases, CameraStraightUpOrDownWithAParallelUpHintKeepsAnOrthonormalFrame) {
  for (double y : {1.0, -1.0}) {
    Pose p;
    p.set_direction({0, y, 0}, {0, 1, 0});  // up hint parallel to the direction
    const Eigen::Matrix3d R = p.rotation();
    EXPECT_TRUE(R.allFinite());
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_LT((p.forward() - Eigen::Vector3d(0, y, 0)).norm(), 1e-12);
    // Rolling there turns right and up about the vertical, forward stays.
    const Eigen::Vector3d right = p.right();
    p.roll(30);
    EXPECT_LT((p.forward() - Eigen::Vector3d(0, y, 0)).norm(), 1e-12);
    EXPECT_NEAR(p.right().dot(right), std::cos(30 * M_PI / 180), 1e-12);
  }
}

// look_at the camera's own position: the exact error.
TEST(HardCases, LookAtTheCameraPositionIsAClearError) {
  Pose p;
  p.set_position({1, 2, 3});
  try {
    p.look_at({1, 2, 3});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "look_at: target equals the camera position");
  }
}

// NaN or inf positions, targets and angles: the exact error, and the pose is unchanged.
TEST(HardCases, NonFinitePoseInputIsAClearErrorAndLeavesThePose) {
  Pose p;
  p.set_position({1, 2, 3});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto message = [](auto f) { return beeview::test::error_message(f); };
  EXPECT_EQ(message([&] { p.set_position({nan, 0, 0}); }), "position: must be three finite numbers");
  EXPECT_EQ(message([&] { p.look_at({0, std::numeric_limits<double>::infinity(), 0}); }),
            "look_at: must be three finite numbers");
  EXPECT_EQ(message([&] { p.yaw(nan); }), "yaw: must be a finite number");
  EXPECT_EQ(message([&] { p.set_direction({0, 0, 0}); }), "direction: must not be the zero vector");
  EXPECT_EQ(p.position(), Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(p.rotation().allFinite());
}

// uv outside [0, 1]: Repeat reads the wrapped texel, Clamp the edge texel; u = 1
// and 0.999 read the last texel.
TEST(HardCases, UvOutsideTheUnitSquareRepeatsOrClampsToTheEdgeTexel) {
  // 4 x 1 texels: red, green, blue, white.
  const Texture t(4, 1, {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255});
  auto at = [&](float u, TextureWrap w) { return t.sample(u, 0.5f, TextureFilter::Nearest, w); };
  EXPECT_EQ(at(1.375f, TextureWrap::Repeat).g, 1.0f);   // = u 0.375: green
  EXPECT_EQ(at(-2.875f, TextureWrap::Repeat).r, 1.0f);  // = u 0.125: red
  EXPECT_EQ(at(1.375f, TextureWrap::Clamp).b, 1.0f);    // clamped to u 1: white
  EXPECT_EQ(at(1.375f, TextureWrap::Clamp).r, 1.0f);
  EXPECT_EQ(at(-5.0f, TextureWrap::Clamp).r, 1.0f);     // clamped to u 0: red
  EXPECT_EQ(at(-5.0f, TextureWrap::Clamp).g, 0.0f);
  // The last texel is read, and u exactly 1 clamps to it.
  EXPECT_EQ(at(0.999f, TextureWrap::Clamp).g, 1.0f);
  EXPECT_EQ(at(1.0f, TextureWrap::Clamp).b, 1.0f);
}

// A 1x1 texture is its colour at every uv, for every filter and wrap.
TEST(HardCases, OneByOneTextureIsItsColourEverywhereWithEveryFilter) {
  const Texture t(1, 1, {10, 200, 30});
  for (TextureFilter f : {TextureFilter::Nearest, TextureFilter::Bilinear})
    for (TextureWrap w : {TextureWrap::Repeat, TextureWrap::Clamp})
      for (float u : {-3.2f, 0.0f, 0.5f, 1.0f, 7.9f}) {
        const Rgb c = t.sample(u, 1 - u, f, w);
        EXPECT_FLOAT_EQ(c.r, 10 / 255.0f);
        EXPECT_FLOAT_EQ(c.g, 200 / 255.0f);
        EXPECT_FLOAT_EQ(c.b, 30 / 255.0f);
      }
}

// An 8192x1 texture reads the right texel at both ends and in the middle.
TEST(HardCases, AHugeAspectTextureReadsTheRightTexelAtBothEnds) {
  // 8192 x 1: texel i has red = i mod 256, green = i / 256.
  const int w = 8192;
  std::vector<std::uint8_t> rgb(3 * w);
  for (int i = 0; i < w; ++i) rgb[3 * i] = static_cast<std::uint8_t>(i % 256), rgb[3 * i + 1] = static_cast<std::uint8_t>(i / 256);
  const Texture t(w, 1, std::move(rgb));
  for (int i : {0, 1, 4095, 8190, 8191}) {
    const Rgb c = t.sample((i + 0.5f) / w, 0.5f, TextureFilter::Nearest, TextureWrap::Clamp);
    EXPECT_FLOAT_EQ(c.r, (i % 256) / 255.0f) << i;
    EXPECT_FLOAT_EQ(c.g, (i / 256) / 255.0f) << i;
  }
}

// A zero-area triangle is never hit; a ray parallel to a plane 1 mm in front of
// it misses; NaN, zero or infinite rays give no distance (no NaN).
TEST(HardCases, DegenerateTrianglesAreNeverHitAndGrazingRaysMissAPlane) {
  SceneBuilder sb;
  const int m = sb.add_material({"plain", {0.5, 0.5, 0.5}, -1, TextureWrap::Repeat});
  // A zero-area triangle (three collinear corners) above a real one at z = -5.
  sb.add_mesh({-1, 0, -2, 0, 0, -2, 1, 0, -2, -10, -10, -5, 10, -10, -5, 0, 10, -5}, {}, {0, 1, 2, 3, 4, 5}, {}, m);
  const Scene scene = std::move(sb).build(TextureFilter::Bilinear);
  const auto d = scene.distance({0, 0, 0}, {0, 0, -1});  // through the degenerate one
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(*d, 5.0, 1e-5);
  // Parallel to the real triangle's plane, 1 mm in front of it: no hit.
  EXPECT_FALSE(scene.distance({-20, 0, -4.999}, {1, 0, 0}).has_value());
  // Non-finite or zero input: no distance, no NaN.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(scene.distance({nan, 0, 0}, {0, 0, -1}).has_value());
  EXPECT_FALSE(scene.distance({0, 0, 0}, {0, 0, 0}).has_value());
  EXPECT_FALSE(scene.distance({0, 0, 0}, {0, std::numeric_limits<double>::infinity(), 0}).has_value());
}

// A 1x1 pinhole image is the colour of the forward axis ray (1e-5).
TEST(HardCases, OnePixelPinholeImageIsTheCentreRaysColour) {
  const Scene scene = beeview::test::inside_sphere({0, 0, 0}, 5, beeview::test::texture_from(128, 64, swirl),
                                                   TextureFilter::Bilinear);
  Renderer r(scene);
  PinholeCamera cam;
  cam.width = 1, cam.height = 1;
  const Image img = r.render(cam, Pose());
  ASSERT_EQ(img.width(), 1);
  ASSERT_EQ(img.height(), 1);
  // The centre ray is the camera's forward axis: the bee eye's (0, 0) ommatidium with one sample.
  const auto axis = r.render(CompoundEye({{0, 0}}, 2.6), Sampler(SamplerKind::Disk, 1), Pose());
  EXPECT_NEAR(img.at(0, 0, 0), axis[0].r, 1e-5);
  EXPECT_NEAR(img.at(0, 0, 1), axis[0].g, 1e-5);
  EXPECT_NEAR(img.at(0, 0, 2), axis[0].b, 1e-5);
}

// A scene at UTM-magnitude coordinates (easting 4.9e5 m, northing 5.6e6 m)
// renders like the same scene at the origin: the BVH is kept relative to a
// local origin, so float precision is that of a 10 m scene.
TEST(HardCases, SceneAtUtmMagnitudeCoordinatesRendersLikeTheSameSceneAtTheOrigin) {
  const Eigen::Vector3d far(491419.456, 250.25, -5629292.946);
  const Texture tex = beeview::test::texture_from(128, 64, swirl);
  const Scene at_origin = beeview::test::inside_sphere({0, 0, 0}, 5, tex, TextureFilter::Bilinear);
  const Scene at_utm = beeview::test::inside_sphere(far, 5, tex, TextureFilter::Bilinear);
  Pose near_pose, far_pose;
  near_pose.set_position({0.3, -0.2, 0.1});
  far_pose.set_position(far + Eigen::Vector3d(0.3, -0.2, 0.1));
  const auto a = Renderer(at_origin).render(three_ommatidia(2.6), Sampler(SamplerKind::Disk, 441), near_pose);
  const auto b = Renderer(at_utm).render(three_ommatidia(2.6), Sampler(SamplerKind::Disk, 441), far_pose);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_LT(max_abs_diff(a, b), 1e-4);  // texel colours agree to float rounding of the hit point
  // Without the local origin, float positions 5.6e6 m away are 0.5 m apart: the
  // same sphere would be a blur of wrong texels. Distances too are exact:
  const auto d = at_utm.distance(far, {0, 0, -1});
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(*d, 5.0, 0.01);  // the chord of the 48 x 24 tessellation is within 1 cm of r there
}

// A million samples of weight ~1e-6 each, inside a uniformly coloured sphere:
// the weighted sum is still the colour to 2e-6 (no weight lost to float
// accumulation or underflow).
TEST(HardCases, AMillionSamplesOfTinyWeightsStillSumToTheUniformColour) {
  const Scene scene = beeview::test::inside_sphere({0, 0, 0}, 5, beeview::test::texture_from(16, 8, constant),
                                                   TextureFilter::Bilinear);
  const Sampler big(SamplerKind::Vogel, 1'000'000);
  ASSERT_EQ(big.sample_count(), 1'000'000);
  const double wmin = *std::min_element(big.weights().begin(), big.weights().end());
  EXPECT_GT(wmin, 0.0);
  EXPECT_LT(wmin, 1e-6);
  const auto c = Renderer(scene).render(three_ommatidia(10), big, Pose());
  for (const Rgb& p : c) {
    EXPECT_NEAR(p.r, 51 / 255.0, 2e-6);
    EXPECT_NEAR(p.g, 153 / 255.0, 2e-6);
    EXPECT_NEAR(p.b, 102 / 255.0, 2e-6);
  }
}

// Haze whose transmittance exp(-t/d) underflows (d = 1e-30 m: t/d overflows
// float to inf, exp(-inf) = 0) gives exactly the haze colour, with no NaN; at the
// other extreme (d = 1e12 m) the surface colour is kept.
TEST(HardCases, HazeWhoseTransmittanceUnderflowsGivesExactlyTheHazeColour) {
  const Scene scene = beeview::test::inside_sphere({0, 0, 0}, 5, beeview::test::texture_from(16, 8, constant),
                                                   TextureFilter::Bilinear);
  Renderer r(scene);
  Effects fx;
  fx.haze = Haze{1e-30, {0.9f, 0.8f, 0.7f}};
  r.set_effects(fx);
  for (const Rgb& p : r.render(three_ommatidia(2.6), Sampler(SamplerKind::Disk, 49), Pose())) {
    EXPECT_NEAR(p.r, 0.9, 1e-6);
    EXPECT_NEAR(p.g, 0.8, 1e-6);
    EXPECT_NEAR(p.b, 0.7, 1e-6);
  }
  fx.haze = Haze{1e12, {0.9f, 0.8f, 0.7f}};
  r.set_effects(fx);
  for (const Rgb& p : r.render(three_ommatidia(2.6), Sampler(SamplerKind::Disk, 49), Pose())) {
    EXPECT_NEAR(p.r, 51 / 255.0, 1e-6);
    EXPECT_NEAR(p.g, 153 / 255.0, 1e-6);
    EXPECT_NEAR(p.b, 102 / 255.0, 1e-6);
  }
}

// Azimuth -90 and 270 are the same direction (the two ends of the frame):
// their sample directions agree to 1e-12 and they see the same colours.
TEST(HardCases, OmmatidiaAtAzimuthMinus90And270LookTheSameWay) {
  const Sampler s(SamplerKind::Disk, 49);
  for (double e : {-60.0, 0.0, 30.0, 89.0}) {
    const auto a = sample_directions(s, -90, e, 2.6), b = sample_directions(s, 270, e, 2.6);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_LT((a[i] - b[i]).norm(), 1e-12) << e;
  }
  const Scene scene = beeview::test::inside_sphere({0, 0, 0}, 5, beeview::test::texture_from(128, 64, swirl),
                                                   TextureFilter::Bilinear);
  const auto c = Renderer(scene).render(CompoundEye({{-90, 0}, {270, 0}, {-90, 45}, {270, 45}}, 2.6), s, Pose());
  ASSERT_EQ(c.size(), 8u);  // both eyes
  std::vector<Rgb> first, second;
  for (std::size_t i = 0; i < c.size(); i += 2) first.push_back(c[i]), second.push_back(c[i + 1]);
  EXPECT_LT(max_abs_diff(first, second), 1e-6);
}

// At the poles of the eye's frame (e = +-90, any azimuth) the sample
// directions are finite unit vectors within the cone's design radius.
TEST(HardCases, SampleDirectionsAtThePolesAreUnitAndInsideTheCone) {
  for (SamplerKind k : {SamplerKind::Disk, SamplerKind::Square, SamplerKind::Vogel}) {
    const Sampler s(k, 100);
    for (double e : {-90.0, 90.0})
      for (double a : {-90.0, 0.0, 123.0, 270.0}) {
        Eigen::Vector3d axis, ea, ee;
        tangent_frame(a, e, axis, ea, ee);
        ASSERT_TRUE(axis.allFinite() && ea.allFinite() && ee.allFinite());
        EXPECT_NEAR(ea.dot(ee), 0.0, 1e-12);
        for (const Eigen::Vector3d& d : sample_directions(s, a, e, 5.0)) {
          ASSERT_TRUE(d.allFinite());
          EXPECT_NEAR(d.norm(), 1.0, 1e-12);
          const double angle_deg = std::acos(std::min(1.0, d.dot(axis))) * 180 / M_PI;
          EXPECT_LE(angle_deg, 5.0 * s.design_radius() + 1e-9) << a << "," << e;
        }
      }
  }
}

// Zero-size images: cameras with 0 pixels are an exact error, an empty image
// is never written (and leaves no file), a 0 x 0 texture is refused.
TEST(HardCases, ZeroSizeImagesAndTexturesAreAClearError) {
  auto message = [](auto f) { return beeview::test::error_message(f); };
  PinholeCamera pin;
  pin.width = 0;
  EXPECT_EQ(message([&] { pin.validate(); }), "width: must be at least 1 pixel");
  pin.width = 10, pin.height = 0;
  EXPECT_EQ(message([&] { pin.validate(); }), "height: must be at least 1 pixel");
  PanoramicCamera pan;
  pan.width = 0;
  EXPECT_EQ(message([&] { pan.validate(); }), "width: must be at least 1 pixel");
  pan.width = 1, pan.hfov_deg = 360, pan.vfov_deg = 1;  // round(1 x 1/360) = 0 rows
  EXPECT_EQ(message([&] { pan.validate(); }), "width: gives an image less than 1 pixel high");
  beeview::test::TempDir dir;
  const std::string path = dir.path() + "/empty.png";
  EXPECT_EQ(message([&] { write_image(Image(0, 0), path); }), path + ": cannot write an empty image");
  EXPECT_EQ(message([&] { write_image(Image(5, 0), path); }), path + ": cannot write an empty image");
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
  EXPECT_EQ(message([&] { Texture(0, 0, {}); }), "Texture: size does not match the data");
  EXPECT_EQ(message([&] { Image(-1, 3); }), "Image: negative size");
}

// Found by the Python review: a camera at 1e20 m passed the finite check and
// Embree aborted the process on the float ray origin (assert ray.valid(),
// ~1.8e18). Positions, look-at targets and distance queries beyond 1e9 m on any
// axis are an exact error; 1e9 m itself is accepted.
TEST(HardCases, CoordinatesBeyond1e9MetresAreAnErrorNotAnEmbreeAbort) {
  const Scene scene = beeview::test::inside_sphere({0, 0, 0}, 5, beeview::test::texture_from(16, 8, constant),
                                                   TextureFilter::Bilinear);
  const std::string beyond = "position: must be within 1e9 m of the scene origin on every axis";
  Pose pose;
  EXPECT_EQ(beeview::test::error_message([&] { pose.set_position({1e20, 0, 0}); }), beyond);
  EXPECT_EQ(beeview::test::error_message([&] { pose.set_position({0, -1.000001e9, 0}); }), beyond);
  EXPECT_EQ(pose.position(), Eigen::Vector3d::Zero());  // unchanged
  pose.set_position({0, 0, 1e9});
  EXPECT_EQ(pose.position().z(), 1e9);
  EXPECT_EQ(beeview::test::error_message([&] { pose.look_at({0, 1e300, 0}); }),
            "look_at: must be within 1e9 m of the scene origin on every axis");
  EXPECT_EQ(beeview::test::error_message([&] { scene.distance({1e20, 0, 3}, {0, 0, -1}); }), beyond);
  EXPECT_NEAR(*scene.distance({0, 0, 0}, {0, 0, -1}), 5.0, 1e-5);
}

// Found by the Python review: a direction or up hint with a component above
// ~1.3e154 overflowed |v|^2, normalised to zero and was silently ignored
// (the camera kept its old direction). Huge and tiny vectors now work as
// their unit vectors, in Pose and in distance queries.
TEST(HardCases, HugeAndTinyDirectionVectorsAreTheirUnitVectors) {
  Pose pose;
  pose.set_direction({1e200, 0, 0}, {0, 1e300, 0});
  EXPECT_LT((pose.forward() - Eigen::Vector3d(1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((pose.up() - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);
  pose.set_direction({0, 0, -1e-310}, {0, -1e-300, 0});  // subnormal direction, tiny downward up hint
  EXPECT_LT((pose.forward() - Eigen::Vector3d(0, 0, -1)).norm(), 1e-15);
  EXPECT_LT((pose.up() - Eigen::Vector3d(0, -1, 0)).norm(), 1e-15);
  EXPECT_EQ(unit_vector({3e300, 4e300, 0}), Eigen::Vector3d(0.6, 0.8, 0));
  EXPECT_EQ(unit_vector(Eigen::Vector3d::Zero()), Eigen::Vector3d::Zero());
  const Scene scene = beeview::test::inside_sphere({0, 0, 0}, 5, beeview::test::texture_from(16, 8, constant),
                                                   TextureFilter::Bilinear);
  EXPECT_NEAR(*scene.distance({0, 0, 0}, {0, 0, -1e200}), 5.0, 1e-5);
  EXPECT_NEAR(*scene.distance({0, 0, 0}, {1e-310, 0, 0}), 5.0, 1e-5);
}

// Found by the Python review: a .eye file with a scale of 1e25 m per unit put
// ray origins at 1e25 m (Embree abort); eye offsets likewise. Origins and
// offsets more than 1000 m from the head are an exact error.
TEST(HardCases, EyeRayOriginsFarFromTheHeadAreAnError) {
  std::vector<beeview::eye::EyeFileOmmatidium> records(2);
  records[0].position_mm = {-0.5, 0, 0};
  records[1].position_mm = {0.5, 0, 0};
  for (auto& r : records) r.direction = {0, 0, -1}, r.acceptance_rad = 0.05, r.focal_offset_mm = 0;
  records[0].line = 1, records[1].line = 2;
  EXPECT_EQ(beeview::test::error_message([&] { CompoundEye::from_eye_file(records, 1e25, "bee.eye"); }),
            "bee.eye:1: position: ray origin more than 1000 m from the head (check the scale)");
  const CompoundEye eye = CompoundEye::from_eye_file(records, 1e3, "bee.eye");  // 0.5 km: accepted
  EXPECT_NEAR(eye.ommatidia(1)[0].origin_m.x(), 500.0, 1e-9);
  CompoundEye zone({{0, 0}, {10, 0}}, 2.6);
  EXPECT_EQ(beeview::test::error_message([&] { zone.set_offset_m(1, {0, 2000, 0}); }),
            "eye_offset: must be within 1000 m of the head centre");
}
