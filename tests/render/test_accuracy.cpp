// Accuracy of the acceptance-function integration: the error measures, and
// every sampling method converging to the reference as its sample count grows.
#include <gtest/gtest.h>

#include <cmath>

#include "beeview/render/accuracy.h"
#include "beeview/render/compound_eye.h"
#include "beeview/render/renderer.h"
#include "scene_util.h"
#include "texture_builder.h"

using namespace beeview::render;

TEST(ViewError, MeasuresPerOmmatidiumChannelRms) {
  // Ommatidium errors: 0, sqrt((3^2+0+0)/3) = sqrt(3), and 255/255 in all channels = 255.
  const std::vector<Rgb> ref = {{0.5f, 0.5f, 0.5f}, {0.2f, 0.2f, 0.2f}, {0.0f, 0.0f, 0.0f}};
  std::vector<Rgb> view = ref;
  view[1].r += 3.0f / 255;
  view[2] = {1.0f, 1.0f, 1.0f};
  const auto e = ommatidium_errors_255(view, ref);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_NEAR(e[0], 0.0, 1e-12);
  EXPECT_NEAR(e[1], std::sqrt(3.0), 1e-4);
  EXPECT_NEAR(e[2], 255.0, 1e-9);
  const ViewError v = view_error(view, ref);
  EXPECT_NEAR(v.rmse_255, std::sqrt((3.0 + 255.0 * 255.0) / 3), 1e-3);
  EXPECT_NEAR(v.max_255, 255.0, 1e-9);
  EXPECT_NEAR(v.p99_255, 255.0, 1e-9);  // nearest rank of 3 values: the largest
  // 100 ommatidia, one of them off: the 99th percentile ignores it, the max does not.
  std::vector<Rgb> ref100(100, {0.5f, 0.5f, 0.5f}), view100 = ref100;
  view100[17].g = 0.5f + 51.0f / 255;
  const ViewError w = view_error(view100, ref100);
  EXPECT_NEAR(w.p99_255, 0.0, 1e-9);
  EXPECT_NEAR(w.max_255, 51 / std::sqrt(3.0), 1e-3);
  EXPECT_THROW(view_error(view100, ref), std::invalid_argument);
  view100[3].b = NAN;
  EXPECT_TRUE(std::isnan(view_error(view100, ref100).rmse_255));
}

TEST(ViewError, EverySamplerConvergesToTheReference) {
  // Inside a sphere with a fine checkerboard (nearest lookup: sharp edges, the
  // case where sampling matters), a 600-ommatidium eye. Reference: Vogel with
  // 6000 samples. For disk, square and Vogel the error falls as the samples
  // grow, and at ~1000 samples it is below 1.5/255 RMS (measured: disk 1.06,
  // square 0.78, Vogel 0.69; at 4 samples 18 / 51 / 48).
  auto checker = [](double u, double v) {
    const int k = (static_cast<int>(std::floor(u * 96)) + static_cast<int>(std::floor(v * 48))) % 2;
    return k ? Rgb{0.9f, 0.8f, 0.2f} : Rgb{0.1f, 0.2f, 0.6f};
  };
  const Scene scene =
      beeview::test::inside_sphere({0, 0, 0}, 5, beeview::test::texture_from(768, 384, checker), TextureFilter::Nearest);
  std::vector<beeview::eye::Direction> dirs;
  for (double a = -20; a <= 160; a += 9.0)
    for (double e = -60; e <= 60; e += 8.0) dirs.push_back({a, e});
  const CompoundEye eye(dirs, 6.0);
  const Renderer renderer(scene);
  Pose pose;
  const auto reference = renderer.render(eye, Sampler(SamplerKind::Vogel, 6000), pose);
  for (SamplerKind kind : {SamplerKind::Disk, SamplerKind::Square, SamplerKind::Vogel}) {
    std::vector<double> rmse;
    for (int n : {4, 64, 1024}) rmse.push_back(view_error(renderer.render(eye, Sampler(kind, n), pose), reference).rmse_255);
    EXPECT_GT(rmse[0], rmse[1]) << to_string(kind);
    EXPECT_GT(rmse[1], rmse[2]) << to_string(kind);
    EXPECT_LT(rmse[2], 1.5) << to_string(kind);
    EXPECT_GT(rmse[0], 5.0) << to_string(kind);  // 4 samples are visibly wrong here
    std::printf("%s: RMSE %.3f / %.3f / %.3f (0-255) at 4 / 64 / 1024 samples\n", to_string(kind).c_str(), rmse[0],
                rmse[1], rmse[2]);
  }
  // Deterministic: the same render twice gives the same colours.
  const auto again = renderer.render(eye, Sampler(SamplerKind::Vogel, 6000), pose);
  EXPECT_EQ(view_error(again, reference).max_255, 0.0);
}
