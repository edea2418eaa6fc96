// The analytic cylindrical skydome: resampling at the centre, heading of
// column 0, and physical parallax away from the centre.
#include <gtest/gtest.h>

#include <cmath>

#include "beeview/core/input_error.h"
#include "beeview/core/angles.h"
#include "beeview/render/image.h"
#include "beeview/render/renderer.h"
#include "test_util.h"
#include "texture_builder.h"

using namespace beeview::render;

namespace {
using beeview::kPi;
const Eigen::Vector3d kUp(0, 1, 0), kNorth(0, 0, -1);  // beeview's default: x east, y up, z south

Rgb smooth(double u, double v) { return beeview::test::smooth_panorama(u, v); }

template <class F>
Texture panorama(int w, int h, F f) {
  return beeview::test::texture_from(w, h, f);
}

Scene empty_scene() { return std::move(SceneBuilder()).build(TextureFilter::Bilinear); }

Pose looking_north(const Eigen::Vector3d& at) {
  Pose p;
  p.set_position(at);
  p.set_direction(kNorth);
  return p;
}

// Mean absolute error (0-1) of a panoramic view from the skydome's centre
// against the panorama itself, resampled: heading = azimuth, height on the
// wall = R tan(elevation). The wall spans [bottom, top] metres; the view
// vfov_deg degrees about the horizon.
double centre_view_error(const Renderer& r, double R, double bottom, double top, double heading0, double vfov_deg) {
  PanoramicCamera cam;
  cam.width = 720;
  cam.hfov_deg = 360;
  cam.vfov_deg = vfov_deg;
  const Image img = r.render(cam, looking_north({0, 5, 0}));
  double sum = 0;
  for (int y = 0; y < cam.height(); ++y)
    for (int x = 0; x < cam.width; ++x) {
      const double heading = cam.azimuth_deg(x), el = cam.elevation_deg(y) * kPi / 180;
      const double h = R * std::tan(el);
      const Rgb e = smooth((heading - heading0) / 360 - std::floor((heading - heading0) / 360), (h - bottom) / (top - bottom));
      sum += (std::fabs(img.at(x, y, 0) - e.r) + std::fabs(img.at(x, y, 1) - e.g) + std::fabs(img.at(x, y, 2) - e.b)) / 3;
    }
  return sum / (cam.width * cam.height());
}
}  // namespace

// At the centre, a panoramic view of an empty scene is the panorama itself,
// resampled (centre_view_error).
TEST(Skydome, ViewFromTheCentreResamplesThePanorama) {
  const double R = 1000, bottom = -120, top = 150, heading0 = 25;
  const Skydome sky(panorama(1440, 270, smooth), {0, 5, 0}, R, bottom, top, heading0, kUp, kNorth);
  const Scene scene = empty_scene();
  Renderer r(scene);
  r.set_skydome(&sky);
  EXPECT_LE(centre_view_error(r, R, bottom, top, heading0, 12), 1.0 / 255);  // within the wall's +-6.8 degrees
  // Above the wall: the sky gradient; straight up: the zenith colour.
  PinholeCamera up;
  up.width = up.height = 1;
  up.vfov_deg = 1;
  Pose zenith;
  zenith.set_direction({0, 1, 0});
  const Image z = r.render(up, zenith);
  EXPECT_NEAR(z.at(0, 0, 2), SkyColours{}.zenith.b, 1e-3);
}

// The wall's vertical mapping h = R tan(e), over +-40 degrees of elevation,
// where it is far from linear (tan 40 deg = 0.84, 40 deg = 0.70 rad): a
// linear mapping h = R e would be off by 0.14 R at the top and bottom.
TEST(Skydome, WallHeightIsRTanElevationOverFortyDegreesUpAndDown) {
  const double R = 1000, top = R * std::tan(40 * kPi / 180), bottom = -top, heading0 = -60;
  const Skydome sky(panorama(1440, 720, smooth), {0, 5, 0}, R, bottom, top, heading0, kUp, kNorth);
  const Scene scene = empty_scene();
  Renderer r(scene);
  r.set_skydome(&sky);
  const double error = centre_view_error(r, R, bottom, top, heading0, 79);
  RecordProperty("mae_255", std::to_string(error * 255));
  EXPECT_LE(error, 0.5 / 255);
}

TEST(Skydome, ColumnZeroAppearsAtTheConfiguredHeading) {
  const double heading0 = 37;
  const int W = 720;
  // Only the first column is bright.
  const Skydome sky(panorama(W, 8, [&](double u, double) { return u < 1.0 / W ? Rgb{1, 1, 1} : Rgb{0, 0, 0}; }),
                    {0, 0, 0}, 500, -50, 50, heading0, kUp, kNorth);
  double best = -1, best_heading = 0;
  for (double hd = 0; hd < 360; hd += 0.01) {
    const double a = hd * kPi / 180;
    const Rgb c = sky.colour({0, 0, 0}, Eigen::Vector3d(std::sin(a), 0, -std::cos(a)));
    if (c.r > best) best = c.r, best_heading = hd;
  }
  // The column's centre is half a column (0.25 degrees) after heading0.
  EXPECT_NEAR(best_heading, heading0 + 0.5 * 360.0 / W, 0.02);
}

// Moving towards the wall enlarges what is painted there by the factor that
// geometry predicts (thesis Illustration 3.8): within 2 %.
TEST(Skydome, ParallaxEnlargesTheNearSideAsPredicted) {
  const double R = 800;
  // A band 4 degrees wide centred on east (heading 90).
  const Skydome sky(panorama(7200, 16, [](double u, double) { return std::fabs(u * 360 - 90) < 2 ? Rgb{1, 1, 1} : Rgb{0, 0, 0}; }),
                    {0, 0, 0}, R, -200, 200, 0, kUp, kNorth);
  const Scene scene = empty_scene();
  Renderer r(scene);
  r.set_skydome(&sky);
  PanoramicCamera cam;
  cam.width = 36000;  // 0.01 degree per pixel
  cam.hfov_deg = 360;
  cam.vfov_deg = 0.1;
  auto band_width_deg = [&](const Eigen::Vector3d& at) {
    const Image img = r.render(cam, looking_north(at));
    int bright = 0;
    for (int x = 0; x < cam.width; ++x) bright += img.at(x, cam.height() / 2, 0) > 0.5f;
    return bright * 360.0 / cam.width;
  };
  const double at_centre = band_width_deg({0, 0, 0});
  const double near = band_width_deg({R / 2, 0, 0});  // halfway to the eastern wall
  // Predicted: the band's edges (headings 88, 92 on the wall) seen from (R/2, 0).
  auto seen = [&](double heading_deg) {
    const double a = heading_deg * kPi / 180;
    return std::atan2(R * std::cos(a), R * std::sin(a) - R / 2);  // angle from east
  };
  const double predicted = std::fabs(seen(88) - seen(92)) * 180 / kPi;
  EXPECT_NEAR(at_centre, 4.0, 0.02);
  EXPECT_NEAR(near / predicted, 1.0, 0.02);
  EXPECT_GT(near / at_centre, 1.9);  // about twice as large
}

TEST(Skydome, BadParametersAreRejected) {
  EXPECT_THROW(Skydome(panorama(4, 4, smooth), {0, 0, 0}, 0, -1, 1, 0, kUp, kNorth), beeview::InputError);
  EXPECT_THROW(Skydome(panorama(4, 4, smooth), {0, 0, 0}, 10, 1, -1, 0, kUp, kNorth), beeview::InputError);
  EXPECT_THROW(Skydome(panorama(4, 4, smooth), {0, 0, 0}, 10, -1, 1, 0, kUp, kUp), beeview::InputError);
}

TEST(Skydome, PacketShadingMatchesThePerRayColour) {
  // The vectorised packet step against colour_from(), for rays that see the
  // wall, the sky and the ground, from the centre and from off-centre.
  const Skydome sky(panorama(720, 135, smooth), {0, 5, 0}, 1000, -120, 150, 25, kUp, kNorth);
  int kinds[3] = {0, 0, 0};  // wall, sky, ground lanes
  for (const Eigen::Vector3d& origin : {Eigen::Vector3d(0, 5, 0), Eigen::Vector3d(300, 40, -500)}) {
    const Eigen::Vector3d rel = origin - sky.centre();
    const float o[3] = {static_cast<float>(rel.x()), static_cast<float>(rel.y()), static_cast<float>(rel.z())};
    const Skydome::PacketParams params = sky.packet_params(o);
    for (int packet = 0; packet < 8; ++packet) {
      alignas(64) float dx[16], dy[16], dz[16], w[16], r[16] = {}, g[16] = {}, b[16] = {};
      for (int l = 0; l < 16; ++l) {
        const double az = 0.41 * (16 * packet + l), el = -1.2 + 2.4 * ((7 * l + packet) % 16) / 15.0;  // -69 .. 69 degrees
        const Eigen::Vector3d d(std::cos(el) * std::sin(az), std::sin(el), -std::cos(el) * std::cos(az));
        dx[l] = static_cast<float>(d.x()), dy[l] = static_cast<float>(d.y()), dz[l] = static_cast<float>(d.z());
        w[l] = l == 3 ? 0.0f : 0.5f;
      }
      const unsigned masks = sky.shade16(params, dx, dy, dz, w, r, g, b);
      for (int l = 0; l < 16; ++l) {
        const Rgb e = sky.colour_from(o, dx[l], dy[l], dz[l]);
        EXPECT_NEAR(r[l], w[l] * e.r, 2e-4) << packet << "/" << l;
        EXPECT_NEAR(g[l], w[l] * e.g, 2e-4) << packet << "/" << l;
        EXPECT_NEAR(b[l], w[l] * e.b, 2e-4) << packet << "/" << l;
        if (l == 3) {
          EXPECT_EQ((masks >> l) & 1u, 0u);
          EXPECT_EQ((masks >> (16 + l)) & 1u, 0u);
          continue;
        }
        const bool wall = (masks >> l) & 1u, ground = (masks >> (16 + l)) & 1u;
        EXPECT_FALSE(wall && ground);
        (wall ? kinds[0] : ground ? kinds[2] : kinds[1])++;
        // Ground lanes get exactly the ground colour.
        if (ground) {
          EXPECT_NEAR(r[l], w[l] * SkyColours{}.ground.r, 1e-6);
        }
      }
    }
  }
  // The packets really covered wall, sky and ground lanes.
  EXPECT_GT(kinds[0], 20);
  EXPECT_GT(kinds[1], 20);
  EXPECT_GT(kinds[2], 10);
}

TEST(Skydome, FilteredPacketLookupsReadTheMipLevels) {
  // With lod > 0 the wall lanes read the trilinear mip lookup of the panorama.
  const Skydome sky(panorama(720, 135, smooth), {0, 5, 0}, 1000, -120, 150, 25, kUp, kNorth);
  const float o[3] = {0, 0, 0};
  const Skydome::PacketParams params = sky.packet_params(o);
  alignas(64) float dx[16], dy[16], dz[16], w[16], r[16] = {}, g[16] = {}, b[16] = {};
  for (int l = 0; l < 16; ++l) {
    const double az = 0.37 * l, el = 0.01 * (l - 8);  // all on the wall
    dx[l] = static_cast<float>(std::cos(el) * std::sin(az));
    dy[l] = static_cast<float>(std::sin(el));
    dz[l] = static_cast<float>(-std::cos(el) * std::cos(az));
    w[l] = 1.0f;
  }
  const float lod = 1.6f;
  const unsigned masks = sky.shade16(params, dx, dy, dz, w, r, g, b, lod);
  EXPECT_EQ(masks & 0xFFFFu, 0xFFFFu);
  for (int l = 0; l < 16; ++l) {
    // The same (u, v) as colour_from, read with sample_lod.
    const double heading = std::atan2(static_cast<double>(dx[l]), -static_cast<double>(dz[l])) * 180 / kPi;
    const double t = 1000 / std::hypot(static_cast<double>(dx[l]), static_cast<double>(dz[l]));
    const double h = t * dy[l] + 0;  // origin at the centre's height
    const float u = static_cast<float>((heading - 25) / 360), v = static_cast<float>((h + 120) / 270);
    const Rgb e = sky.panorama().sample_lod(u, v, lod, TextureWrap::Repeat);
    EXPECT_NEAR(r[l], e.r, 2e-3) << l;
    EXPECT_NEAR(b[l], e.b, 2e-3) << l;
  }
}

// The skydome sidecar (<scene>.skydome.json) refuses unknown keys, as every
// input file does (docs/renderer.md): a misspelt "radius" must not leave
// the file without its radius unnoticed, nor a misspelt "sky_imgae" render
// the gradient instead of the image. The error names the file, the line of
// the key and the key; '_' keys are comments.
TEST(SkydomeFile, UnknownKeyIsAnErrorNamingFileLineAndKey) {
  beeview::test::TempDir dir;
  const std::string path = dir.file("scene.skydome.json");
  write_image(Image(8, 4, 0.5f), dir.file("pano.png"));
  auto error_of = [&](const std::string& text) {
    beeview::test::write_text(path, text);
    try {
      load_skydome(path, kUp, kNorth);
    } catch (const beeview::InputError& e) {
      return e;
    }
    return beeview::InputError("", -1, "", "no error");
  };
  const std::string head = "{\"_comment\": \"horizon\",\n \"panorama\": \"pano.png\",\n \"centre_m\": [0, 0, 0],\n";
  const beeview::InputError radius =
      error_of(head + " \"radius\": 2000,\n \"bottom_m\": -60, \"top_m\": 400, \"heading_deg\": 0}\n");
  EXPECT_EQ(radius.file(), path);
  EXPECT_EQ(radius.line(), 4);
  EXPECT_EQ(radius.field(), "radius");
  EXPECT_EQ(radius.reason(),
            "unknown key (known keys: panorama, sky_image, centre_m, radius_m, bottom_m, top_m, heading_deg)");
  const beeview::InputError sky = error_of(head + " \"radius_m\": 2000, \"bottom_m\": -60, \"top_m\": 400,\n"
                                                  " \"heading_deg\": 0,\n \"sky_imgae\": \"sky.png\"}\n");
  EXPECT_EQ(sky.line(), 6);
  EXPECT_EQ(sky.field(), "sky_imgae");
  // Type and range errors name their line too.
  const beeview::InputError bottom =
      error_of(head + " \"radius_m\": 2000,\n \"bottom_m\": \"low\", \"top_m\": 400, \"heading_deg\": 0}\n");
  EXPECT_STREQ(bottom.what(), (path + ":5: bottom_m: must be a number, got string").c_str());
  const beeview::InputError top =
      error_of(head + " \"radius_m\": 2000,\n \"bottom_m\": -60,\n \"top_m\": -70, \"heading_deg\": 0}\n");
  EXPECT_EQ(top.line(), 6);  // the constructor's check, located at the file's key
  EXPECT_EQ(top.field(), "top_m");
  // Without the misspelling the file loads.
  EXPECT_EQ(error_of(head + " \"radius_m\": 2000, \"bottom_m\": -60, \"top_m\": 400, \"heading_deg\": 0}\n")
                .reason(),
            "no error");
}

// A valid sidecar (with a comment key) gives the values it declares.
TEST(SkydomeFile, ValidFileWithCommentKeysLoads) {
  beeview::test::TempDir dir;
  write_image(Image(8, 4, 0.5f), dir.file("pano.png"));
  beeview::test::write_text(dir.file("s.skydome.json"),
                            "{\"_why\": \"test\", \"panorama\": \"pano.png\", \"centre_m\": [1, -0.5, 2],\n"
                            " \"radius_m\": 1500, \"bottom_m\": -60, \"top_m\": 400, \"heading_deg\": 12.5}\n");
  const Skydome sky = load_skydome(dir.file("s.skydome.json"), kUp, kNorth);
  EXPECT_EQ(sky.centre(), Eigen::Vector3d(1, -0.5, 2));
  EXPECT_EQ(sky.radius_m(), 1500);
  EXPECT_EQ(sky.bottom_m(), -60);
  EXPECT_EQ(sky.top_m(), 400);
  EXPECT_EQ(sky.heading0_deg(), 12.5);
  EXPECT_EQ(sky.panorama().width(), 8);
}
