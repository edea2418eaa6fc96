// Filtered (ray-cone, mip-mapped) texture lookups, per-ommatidium pattern
// rotation and adaptive refinement: mip levels are box averages, lookups
// blend levels, and every method converges to the point-sampled reference.
#include <gtest/gtest.h>

#include <cmath>

#include "beeview/render/accuracy.h"
#include "beeview/render/compound_eye.h"
#include "beeview/render/renderer.h"
#include "scene_util.h"
#include "texture_builder.h"

using namespace beeview::render;

namespace {
Texture from_bytes(int w, int h, std::vector<std::uint8_t> rgb) { return Texture(w, h, std::move(rgb)); }

// A fine checkerboard: aliasing is what filtered lookups are for.
Rgb checker(double u, double v) {
  const int k = (static_cast<int>(std::floor(u * 192)) + static_cast<int>(std::floor(v * 96))) % 2;
  return k ? Rgb{0.9f, 0.8f, 0.2f} : Rgb{0.1f, 0.2f, 0.6f};
}

CompoundEye test_eye() {
  std::vector<beeview::eye::Direction> dirs;
  for (double a = -20; a <= 160; a += 9.0)
    for (double e = -60; e <= 60; e += 8.0) dirs.push_back({a, e});
  return CompoundEye(dirs, 6.0);
}
}  // namespace

TEST(Mipmaps, LevelsAreBoxAveragesDownToOneTexel) {
  // 4 x 2, red channel 0, 40, 80, 120 / 160, 200, 240, 0 (row 0 = top).
  std::vector<std::uint8_t> rgb;
  for (int v : {0, 40, 80, 120, 160, 200, 240, 0}) rgb.insert(rgb.end(), {static_cast<std::uint8_t>(v), 10, 20});
  Texture t = from_bytes(4, 2, rgb);
  EXPECT_EQ(t.levels(), 1);
  t.build_mipmaps();
  ASSERT_EQ(t.levels(), 3);  // 4x2, 2x1, 1x1
  EXPECT_EQ(t.level(1).width(), 2);
  EXPECT_EQ(t.level(1).height(), 1);
  // (0 + 40 + 160 + 200) / 4 = 100, (80 + 120 + 240 + 0) / 4 = 110, rounded to nearest.
  EXPECT_NEAR(t.level(1).texel(0, 0).r * 255, 100, 1e-3);
  EXPECT_NEAR(t.level(1).texel(1, 0).r * 255, 110, 1e-3);
  EXPECT_NEAR(t.level(2).texel(0, 0).r * 255, 105, 1e-3);
  EXPECT_NEAR(t.level(2).texel(0, 0).g * 255, 10, 1e-3);
  // Odd sizes end at 1 x 1 too, and no texel is dropped: the last box of an
  // odd side takes 3 texels. 3 x 1 with red 30, 60, 240 -> 1 x 1 of 110.
  Texture odd = from_bytes(3, 1, {30, 0, 0, 60, 0, 0, 240, 0, 0});
  odd.build_mipmaps();
  odd.build_mipmaps();  // building twice changes nothing
  ASSERT_EQ(odd.levels(), 2);
  EXPECT_NEAR(odd.level(1).texel(0, 0).r * 255, 110, 1e-3);
  // 5 x 3 -> 2 x 1 (boxes: columns 0-1 and 2-4, all 3 rows) -> 1 x 1 (the mean of the two boxes).
  std::vector<std::uint8_t> five;
  for (int k = 0; k < 15; ++k) five.insert(five.end(), {static_cast<std::uint8_t>(10 * k), 0, 0});
  Texture t53 = from_bytes(5, 3, five);
  t53.build_mipmaps();
  ASSERT_EQ(t53.levels(), 3);  // 5x3, 2x1, 1x1
  // Column box 0-1 over rows 0-2: values 0,10,50,60,100,110 -> 55; columns 2-4: 20..140 -> 80.
  EXPECT_NEAR(t53.level(1).texel(0, 0).r * 255, 55, 1e-3);
  EXPECT_NEAR(t53.level(1).texel(1, 0).r * 255, 80, 1e-3);
  EXPECT_NEAR(t53.level(2).texel(0, 0).r * 255, 68, 1e-3);  // (55 + 80 + 1) / 2, rounded
}

TEST(Mipmaps, LookupsBlendTheTwoNearestLevels) {
  Texture t = beeview::test::texture_from(64, 64, checker);
  t.build_mipmaps();
  const float u = 0.3137f, v = 0.7719f;
  const Rgb l0 = t.sample(u, v, TextureFilter::Bilinear, TextureWrap::Repeat);
  const Rgb a = t.sample_lod(u, v, 0.0f, TextureWrap::Repeat), neg = t.sample_lod(u, v, -3.0f, TextureWrap::Repeat);
  EXPECT_FLOAT_EQ(a.r, l0.r);
  EXPECT_FLOAT_EQ(neg.g, l0.g);
  const Rgb l2 = t.level(2).sample(u, v, TextureFilter::Bilinear, TextureWrap::Repeat);
  const Rgb l3 = t.level(3).sample(u, v, TextureFilter::Bilinear, TextureWrap::Repeat);
  const Rgb mid = t.sample_lod(u, v, 2.25f, TextureWrap::Repeat);
  EXPECT_NEAR(mid.b, 0.75f * l2.b + 0.25f * l3.b, 1e-6);
  // Beyond the last level: its (single texel's) colour, the texture mean.
  const Rgb top = t.sample_lod(u, v, 40.0f, TextureWrap::Repeat);
  EXPECT_NEAR(top.r, 0.5f * (0.9f + 0.1f), 1.5f / 255);
  // The packet form gives the same colours.
  alignas(64) float uu[16], vv[16], lod[16], w[16], r[16] = {}, g[16] = {}, b[16] = {};
  for (int l = 0; l < 16; ++l) uu[l] = 0.05f * l, vv[l] = 0.9f - 0.04f * l, lod[l] = 0.37f * l - 1, w[l] = l == 5 ? 0 : 1;
  t.accumulate16_lod(uu, vv, lod, w, TextureWrap::Repeat, r, g, b);
  for (int l = 0; l < 16; ++l) {
    const Rgb e = l == 5 ? Rgb{0, 0, 0} : t.sample_lod(uu[l], vv[l], lod[l], TextureWrap::Repeat);
    EXPECT_NEAR(r[l], e.r, 1e-5) << l;
    EXPECT_NEAR(b[l], e.b, 1e-5) << l;
  }
}

TEST(FilteredLookups, BeatPointSamplesOnAFineTextureAndConvergeToTheReference) {
  // Inside a sphere with a fine checkerboard (192 x 96 squares: several per
  // acceptance cone): bilinear point samples alias at low counts, filtered
  // lookups average. Both converge to the point-sampled reference (Vogel 6000).
  Scene scene = beeview::test::inside_sphere({0, 0, 0}, 5, beeview::test::texture_from(1536, 768, checker),
                                             TextureFilter::Bilinear);
  const CompoundEye eye = test_eye();
  Renderer renderer(scene);
  Pose pose;
  const auto reference = renderer.render(eye, Sampler(SamplerKind::Vogel, 6000), pose);
  Renderer::Integration rotated;
  rotated.rotate = true;
  renderer.set_integration(rotated);
  std::vector<double> point, filtered;
  for (int n : {16, 128, 1024}) point.push_back(view_error(renderer.render(eye, Sampler(SamplerKind::Vogel, n), pose), reference).rmse_255);
  scene.set_filter(TextureFilter::Filtered);
  for (int n : {16, 128, 1024})
    filtered.push_back(view_error(renderer.render(eye, Sampler(SamplerKind::Vogel, n), pose), reference).rmse_255);
  std::printf("RMSE (0-255) at 16 / 128 / 1024 samples: point %.3f / %.3f / %.3f, filtered %.3f / %.3f / %.3f\n",
              point[0], point[1], point[2], filtered[0], filtered[1], filtered[2]);
  EXPECT_LT(filtered[0], 0.7 * point[0]);  // the point of filtering
  EXPECT_GT(filtered[0], filtered[1]);
  EXPECT_GT(filtered[1], filtered[2]);
  EXPECT_LT(filtered[2], 1.5);
  EXPECT_GT(point[0], point[2]);
}

TEST(Integration, RotationIsDeterministicAndConverges) {
  const Scene scene = beeview::test::inside_sphere({0, 0, 0}, 5, beeview::test::texture_from(768, 384, checker),
                                                   TextureFilter::Nearest);
  const CompoundEye eye = test_eye();
  Renderer renderer(scene);
  Pose pose;
  const auto reference = renderer.render(eye, Sampler(SamplerKind::Vogel, 6000), pose);
  const auto plain = renderer.render(eye, Sampler(SamplerKind::Vogel, 64), pose);
  Renderer::Integration rotated;
  rotated.rotate = true;
  renderer.set_integration(rotated);
  const auto a = renderer.render(eye, Sampler(SamplerKind::Vogel, 64), pose);
  const auto b = renderer.render(eye, Sampler(SamplerKind::Vogel, 64), pose);
  EXPECT_EQ(view_error(a, b).max_255, 0.0);    // deterministic
  EXPECT_GT(view_error(a, plain).max_255, 1.0);  // and really rotated
  EXPECT_LT(view_error(renderer.render(eye, Sampler(SamplerKind::Vogel, 2048), pose), reference).rmse_255, 1.0);
}

TEST(Adaptive, RefinesOnlyWhereProbesDisagreeAndConverges) {
  // A uniform sphere: every probe agrees, nothing is refined.
  auto grey = [](double, double) { return Rgb{0.5f, 0.5f, 0.5f}; };
  const Scene uniform = beeview::test::inside_sphere({0, 0, 0}, 5, beeview::test::texture_from(64, 32, grey),
                                                     TextureFilter::Bilinear);
  const CompoundEye eye = test_eye();
  Renderer::Integration adaptive;
  adaptive.rotate = true;
  adaptive.refine.emplace(SamplerKind::Vogel, 256);
  Renderer r(uniform);
  r.set_integration(adaptive);
  Renderer::EyeStats stats;
  r.render(eye, Sampler(SamplerKind::Vogel, 16), Pose(), &stats);
  EXPECT_EQ(stats.refined, 0u);
  EXPECT_EQ(stats.rays, eye.size() * 16);

  // The sphere plus a dark square in front of part of the view: the ommatidia
  // along its edges (and only those, with their neighbours) are refined.
  SceneBuilder sb;
  const int tex = sb.add_texture(beeview::test::texture_from(768, 384, checker));
  const int mat = sb.add_material({"sphere", {1, 0, 1}, tex, TextureWrap::Repeat});
  const int dark = sb.add_material({"square", {0.05f, 0.05f, 0.05f}, -1, TextureWrap::Repeat});
  beeview::test::add_sphere(sb, {0, 0, 0}, 5, mat);
  sb.add_mesh({-1, -1, -2, 1, -1, -2, 1, 1, -2, -1, 1, -2}, {}, {0, 1, 2, 0, 2, 3}, {}, dark);  // 2 m ahead, 53 deg wide
  Scene scene = std::move(sb).build(TextureFilter::Bilinear);
  Renderer ref_renderer(scene);
  const auto reference = ref_renderer.render(eye, Sampler(SamplerKind::Vogel, 6000), Pose());
  scene.set_filter(TextureFilter::Filtered);
  Renderer ad(scene);
  std::vector<double> rmse;
  // (Probes from 16: with 4, the filtered lookups' footprint is so wide that
  // this fine checkerboard averages to its mean, which happens to be close to
  // the reference: right for the wrong reason.)
  for (int probes : {16, 64, 256}) {
    adaptive.refine.emplace(SamplerKind::Vogel, 8 * probes);
    ad.set_integration(adaptive);
    Renderer::EyeStats s;
    const auto colours = ad.render(eye, Sampler(SamplerKind::Vogel, probes), Pose(), &s);
    rmse.push_back(view_error(colours, reference).rmse_255);
    EXPECT_GT(s.refined, 10u);
    EXPECT_LT(s.refined, eye.size() / 2);  // the edges, not everything
    EXPECT_EQ(s.rays, eye.size() * probes + s.refined * 8 * probes);
    std::printf("adaptive %d probes: %zu of %zu refined, RMSE %.3f\n", probes, s.refined, eye.size(), rmse.back());
  }
  EXPECT_GT(rmse[0], rmse[1]);
  EXPECT_GT(rmse[1], rmse[2]);
  EXPECT_LT(rmse[2], 1.0);
}

