// Effects on demand: declaring an effect changes exactly the pixels it should
// (the sun darkens shadowed ground, not the sky; haze blends hits by their
// distance), an undeclared effect changes nothing, and effects files are
// parsed with errors that name the file and the field.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "beeview/core/input_error.h"
#include "beeview/render/compound_eye.h"
#include "beeview/render/effects.h"
#include "beeview/render/renderer.h"
#include "texture_builder.h"

using namespace beeview::render;

namespace {

constexpr Rgb kGround{0.6f, 0.5f, 0.4f}, kRoof{0.2f, 0.3f, 0.8f}, kBackground{0.3f, 0.6f, 0.9f};
constexpr double kRoofHeight = 1.0, kRoofHalf = 0.5;  // a square 1 m x 1 m "roof" 1 m above the ground at the origin

// Ground: the plane y = 0 (40 m x 40 m); above it a horizontal square roof
// (both plain diffuse colours, so every pixel's expected value is exact).
Scene ground_and_roof() {
  SceneBuilder sb;
  const int g = sb.add_material({"ground", kGround, -1, TextureWrap::Repeat});
  const int r = sb.add_material({"roof", kRoof, -1, TextureWrap::Repeat});
  sb.add_mesh({-20, 0, -20, 20, 0, -20, 20, 0, 20, -20, 0, 20}, {}, {0, 1, 2, 0, 2, 3}, {}, g);
  const double h = kRoofHeight, s = kRoofHalf;
  sb.add_mesh({-s, h, -s, s, h, -s, s, h, s, -s, h, s}, {}, {0, 1, 2, 0, 2, 3}, {}, r);
  return std::move(sb).build(TextureFilter::Bilinear);
}

// What the ray from o along d sees, analytically: 0 sky, 1 ground, 2 roof;
// the ground point in p, the distance in t.
int classify(const Eigen::Vector3d& o, const Eigen::Vector3d& d, Eigen::Vector3d& p, double& t) {
  if (d.y() != 0 && (kRoofHeight - o.y()) / d.y() > 0) {
    const double tr = (kRoofHeight - o.y()) / d.y();
    const Eigen::Vector3d q = o + tr * d;
    if (std::fabs(q.x()) < kRoofHalf && std::fabs(q.z()) < kRoofHalf) {
      p = q, t = tr;
      return 2;
    }
  }
  if (d.y() >= 0) return 0;
  t = -o.y() / d.y();
  p = o + t * d;
  return std::fabs(p.x()) < 20 && std::fabs(p.z()) < 20 ? 1 : 0;
}

Pose camera_pose() {
  Pose pose;
  pose.set_position({0, 3, 4});
  pose.look_at({0, 0.8, 0});  // the roof, its shadow and the sky above the far edge of the ground
  return pose;
}

}  // namespace

TEST(Effects, SunDarkensShadowedGroundAndNotTheSky) {
  // Sun straight overhead: the roof's shadow is the square right below it.
  // Lit ground faces the sun (Lambert 1: unchanged); shadowed ground gets
  // the ambient fraction; the sky (background) is untouched; the roof's top
  // faces the sun (unchanged).
  const Scene scene = ground_and_roof();
  Renderer plain(scene), sunny(scene);
  plain.set_background(kBackground);
  sunny.set_background(kBackground);
  Effects fx;
  fx.sun = SunLight{{0, 1, 0}, 0.25, true};
  sunny.set_effects(fx);
  PinholeCamera cam;
  cam.width = 160, cam.height = 120, cam.vfov_deg = 70;
  const Pose pose = camera_pose();
  const Image a = plain.render(cam, pose), b = sunny.render(cam, pose);
  int sky = 0, lit = 0, shadowed = 0, roof = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Eigen::Vector3d d = pose.rotation() * cam.direction(x, y);
      Eigen::Vector3d p;
      double t = 0;
      const int what = classify(pose.position(), d, p, t);
      // Skip pixels within 2 cm of an edge (the analytic and the traced edge may differ by a pixel).
      const double edge = std::min(std::fabs(std::fabs(p.x()) - kRoofHalf), std::fabs(std::fabs(p.z()) - kRoofHalf));
      if (what != 0 && edge < 0.02) continue;
      for (int c = 0; c < 3; ++c) {
        const float before = a.at(x, y, c), after = b.at(x, y, c);
        if (what == 0 || what == 2) {
          EXPECT_EQ(after, before) << x << "," << y;  // sky and the sunlit roof: bit-identical
        } else if (std::fabs(p.x()) < kRoofHalf && std::fabs(p.z()) < kRoofHalf) {
          EXPECT_NEAR(after, 0.25f * before, 1e-6f) << x << "," << y;  // in the shadow: ambient only
        } else {
          EXPECT_NEAR(after, before, 1e-6f) << x << "," << y;  // lit, facing the sun
        }
      }
      const bool in_shadow = what == 1 && std::fabs(p.x()) < kRoofHalf && std::fabs(p.z()) < kRoofHalf;
      (what == 0 ? sky : what == 2 ? roof : in_shadow ? shadowed : lit)++;
    }
  // The view really contains all four kinds of pixels.
  EXPECT_GT(sky, 500);
  EXPECT_GT(lit, 2000);
  EXPECT_GT(shadowed, 100);
  EXPECT_GT(roof, 100);

  // Without shadow rays: Lambert only, so the "shadow" is lit like the rest.
  fx.sun->shadows = false;
  sunny.set_effects(fx);
  const Image c = sunny.render(cam, pose);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x)
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(c.at(x, y, k), a.at(x, y, k), 1e-6f);
}

TEST(Effects, LowSunShadesByLambertsCosine) {
  // Sun 30 degrees above the horizon: the ground (normal up) gets
  // ambient + (1 - ambient) sin(30 deg) outside shadows.
  const Scene scene = ground_and_roof();
  Renderer plain(scene), sunny(scene);
  Effects fx;
  fx.sun = SunLight{direction_from_heading_elevation(90, 30, {0, 1, 0}, {0, 0, -1}), 0.4, true};
  sunny.set_effects(fx);
  PinholeCamera cam;
  cam.width = cam.height = 1;
  cam.vfov_deg = 1;
  Pose pose;
  pose.set_position({-5, 2, 5});  // looking at ground far from the roof's shadow (which falls to the west)
  pose.set_direction({0, -1, -0.2});
  const Image a = plain.render(cam, pose), b = sunny.render(cam, pose);
  EXPECT_NEAR(b.at(0, 0, 0), a.at(0, 0, 0) * (0.4 + 0.6 * 0.5), 1e-5);
  EXPECT_NEAR(a.at(0, 0, 0), kGround.r, 1e-6);
}

TEST(Effects, HazeBlendsHitsByDistanceAndLeavesTheSky) {
  const Scene scene = ground_and_roof();
  Renderer plain(scene), hazy(scene);
  plain.set_background(kBackground);
  hazy.set_background(kBackground);
  Effects fx;
  fx.haze = Haze{8.0, {0.9f, 0.9f, 0.95f}};
  hazy.set_effects(fx);
  PinholeCamera cam;
  cam.width = 80, cam.height = 60, cam.vfov_deg = 70;
  const Pose pose = camera_pose();
  const Image a = plain.render(cam, pose), b = hazy.render(cam, pose);
  int hits = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Eigen::Vector3d d = pose.rotation() * cam.direction(x, y);
      Eigen::Vector3d p;
      double t = 0;
      if (classify(pose.position(), d, p, t) == 0) {
        for (int c = 0; c < 3; ++c) EXPECT_EQ(b.at(x, y, c), a.at(x, y, c));
        continue;
      }
      const double edge = std::min(std::fabs(std::fabs(p.x()) - kRoofHalf), std::fabs(std::fabs(p.z()) - kRoofHalf));
      if (edge < 0.02) continue;
      ++hits;
      const double tr = std::exp(-t / 8.0);
      const float haze[3] = {0.9f, 0.9f, 0.95f};
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(b.at(x, y, c), a.at(x, y, c) * tr + haze[c] * (1 - tr), 2e-4) << x << "," << y;
    }
  EXPECT_GT(hits, 2000);
}

TEST(Effects, TheBeeViewSunDarkensOnlyOmmatidiaLookingIntoTheShadow) {
  // Bee under the roof's shadow edge region: ommatidia whose whole acceptance
  // cone (out to the sampler's radius) lies in the sky, in the shadow or in lit
  // ground are unchanged / ambient / unchanged.
  const Scene scene = ground_and_roof();
  Renderer plain(scene), sunny(scene);
  plain.set_background(kBackground);
  sunny.set_background(kBackground);
  Effects fx;
  fx.sun = SunLight{{0, 1, 0}, 0.3, true};
  sunny.set_effects(fx);
  std::vector<beeview::eye::Direction> dirs;
  for (double az = -150; az <= 150; az += 6)
    for (double el = -80; el <= 80; el += 6) dirs.push_back({az, el});
  const CompoundEye eye(dirs, 2.0);
  const Sampler sampler(SamplerKind::Vogel, 64);
  Pose pose;
  pose.set_position({0, 0.6, 0});  // below the roof, inside its shadow
  pose.set_direction({0, 0, -1});
  const auto a = plain.render(eye, sampler, pose), b = sunny.render(eye, sampler, pose);
  int sky = 0, shade = 0, lit = 0;
  for (int e = 0; e < 2; ++e)
    for (std::size_t i = 0; i < eye.ommatidia(e).size(); ++i) {
      const std::size_t k = (e == 0 ? 0 : eye.ommatidia(0).size()) + i;
      int kinds[3] = {0, 0, 0};
      int n = 0;
      for (const Eigen::Vector3d& dc :
           sample_directions(sampler, eye.ommatidia(e)[i].azimuth_deg, eye.ommatidia(e)[i].elevation_deg, 2.0, e == 0)) {
        Eigen::Vector3d p;
        double t = 0;
        const int what = classify(pose.position(), pose.rotation() * dc, p, t);
        const bool in_shadow = std::fabs(p.x()) < kRoofHalf - 0.02 && std::fabs(p.z()) < kRoofHalf - 0.02;
        const bool near_edge = std::fabs(std::fabs(p.x()) - kRoofHalf) < 0.02 || std::fabs(std::fabs(p.z()) - kRoofHalf) < 0.02;
        if (what == 1 && near_edge) kinds[0] = kinds[1] = kinds[2] = -1000;
        kinds[what == 0 ? 0 : (what == 1 && in_shadow) ? 1 : 2] += 1;
        if (what == 2) kinds[0] = kinds[1] = kinds[2] = -1000;  // the roof's underside: leave out
        ++n;
      }
      if (kinds[0] == n) {
        ++sky;
        EXPECT_EQ(b[k].r, a[k].r);
        EXPECT_EQ(b[k].b, a[k].b);
      } else if (kinds[1] == n) {
        ++shade;
        EXPECT_NEAR(b[k].g, 0.3f * a[k].g, 1e-5);
      } else if (kinds[2] == n) {
        ++lit;
        EXPECT_NEAR(b[k].g, a[k].g, 1e-5);
      }
    }
  EXPECT_GT(sky, 50);
  EXPECT_GT(shade, 20);
  EXPECT_GT(lit, 50);
}

TEST(Effects, UndeclaredEffectsChangeNothingAndSkydomeCanBeSwitchedOff) {
  // With a skydome set: the default declaration (skydome on) and an explicit
  // one with the same content render bit-identically; declaring "skydome":
  // false makes exactly the miss pixels the background colour and leaves
  // every hit pixel as it was.
  const Scene scene = ground_and_roof();
  auto flat = [](double, double) { return Rgb{0.9f, 0.2f, 0.1f}; };
  const Skydome sky(beeview::test::texture_from(64, 16, flat), {0, 0, 0}, 30, -5, 10, 0, {0, 1, 0}, {0, 0, -1});
  Renderer a(scene), b(scene), c(scene);
  for (Renderer* r : {&a, &b, &c}) {
    r->set_background(kBackground);
    r->set_skydome(&sky);
  }
  Effects declared;
  declared.skydome = true;
  b.set_effects(declared);
  Effects off;
  off.skydome = false;
  c.set_effects(off);
  PinholeCamera cam;
  cam.width = 64, cam.height = 48, cam.vfov_deg = 70;
  const Pose pose = camera_pose();
  const Image x = a.render(cam, pose), y = b.render(cam, pose), z = c.render(cam, pose);
  int misses = 0, hits = 0;
  for (int j = 0; j < cam.height; ++j)
    for (int i = 0; i < cam.width; ++i) {
      Eigen::Vector3d p;
      double t = 0;
      const int what = classify(pose.position(), pose.rotation() * cam.direction(i, j), p, t);
      const float bg[3] = {kBackground.r, kBackground.g, kBackground.b};
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(x.at(i, j, k), y.at(i, j, k));
        if (what == 0) {
          EXPECT_EQ(z.at(i, j, k), bg[k]);  // the background instead of the skydome
        } else {
          EXPECT_EQ(z.at(i, j, k), x.at(i, j, k));
        }
      }
      (what == 0 ? misses : hits)++;
    }
  EXPECT_GT(misses, 200);
  EXPECT_GT(hits, 1000);
  // ... and the skydome really was visible in the first two.
  bool saw_sky = false;
  for (int j = 0; j < cam.height && !saw_sky; ++j)
    for (int i = 0; i < cam.width && !saw_sky; ++i) saw_sky = std::fabs(x.at(i, j, 0) - kBackground.r) > 0.05f;
  EXPECT_TRUE(saw_sky);
}

TEST(Effects, InvalidValuesAreInputErrors) {
  Effects fx;
  fx.sun = SunLight{{0, 0, 0}, 0.3, true};
  EXPECT_THROW(validate(fx), beeview::InputError);
  fx.sun = SunLight{{0, 1, 0}, 1.5, true};
  EXPECT_THROW(validate(fx), beeview::InputError);
  fx.sun.reset();
  fx.haze = Haze{0.0, {0.5f, 0.5f, 0.5f}};
  EXPECT_THROW(validate(fx), beeview::InputError);
  fx.haze = Haze{NAN, {0.5f, 0.5f, 0.5f}};
  EXPECT_THROW(validate(fx), beeview::InputError);
  fx.haze = Haze{100, {0.5f, 2.0f, 0.5f}};
  EXPECT_THROW(validate(fx), beeview::InputError);
  const Scene scene = ground_and_roof();
  Renderer r(scene);
  EXPECT_THROW(r.set_effects(fx), beeview::InputError);
  EXPECT_FALSE(r.effects().haze.has_value());  // a rejected set leaves the old one
}

TEST(EffectsFile, ReadsEveryFieldAndConvertsTheSunDirection) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("beeview_effects_ok_" + std::to_string(::getpid()) + ".json")).string();
  std::ofstream(path) << R"({"_comment": "test", "texture_filter": "filtered", "skydome": false,
    "sun": {"heading_deg": 90, "elevation_deg": 30, "ambient": 0.2, "shadows": false},
    "haze": {"distance_m": 1500, "colour": [0.7, 0.8, 0.9]}})";
  const EffectsDeclaration d = load_effects(path, {0, 1, 0}, {0, 0, -1});
  ASSERT_TRUE(d.texture_filter.has_value());
  EXPECT_EQ(*d.texture_filter, TextureFilter::Filtered);
  EXPECT_FALSE(d.effects.skydome);
  ASSERT_TRUE(d.effects.sun.has_value());
  // Heading 90 = east = +x in beeview's default frame (north = -z), 30 degrees up.
  EXPECT_NEAR(d.effects.sun->direction.x(), std::cos(M_PI / 6), 1e-12);
  EXPECT_NEAR(d.effects.sun->direction.y(), 0.5, 1e-12);
  EXPECT_NEAR(d.effects.sun->direction.z(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(d.effects.sun->ambient, 0.2);
  EXPECT_FALSE(d.effects.sun->shadows);
  ASSERT_TRUE(d.effects.haze.has_value());
  EXPECT_DOUBLE_EQ(d.effects.haze->distance_m, 1500);
  EXPECT_FLOAT_EQ(d.effects.haze->colour.g, 0.8f);
  std::filesystem::remove(path);
}

TEST(EffectsFile, BadFilesNameTheFileAndTheField) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("beeview_effects_bad_" + std::to_string(::getpid()) + ".json")).string();
  auto error_of = [&](const std::string& text) {
    std::ofstream(path) << text;
    try {
      load_effects(path, {0, 1, 0}, {0, 0, -1});
    } catch (const beeview::InputError& e) {
      EXPECT_EQ(e.file(), path);
      return e.field();
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of(R"({"texture_filter": "blurry"})"), "texture_filter");
  EXPECT_EQ(error_of(R"({"sun": {"heading_deg": 10}})"), "sun.elevation_deg");
  EXPECT_EQ(error_of(R"({"sun": {"elevation_deg": 120}})"), "sun.elevation_deg");
  EXPECT_EQ(error_of(R"({"sun": {"elevation_deg": 20, "ambient": 3}})"), "sun.ambient");
  EXPECT_EQ(error_of(R"({"haze": {"distance_m": -5}})"), "haze.distance_m");
  EXPECT_EQ(error_of(R"({"haze": {"distance_m": 50, "colour": [1, 2]}})"), "haze.colour");
  EXPECT_EQ(error_of(R"({"fog": 1})"), "fog");
  EXPECT_EQ(error_of(R"({"sun": {"elevation_deg": 20, "colour": 1}})"), "sun.colour");
  EXPECT_EQ(error_of(R"({"skydome": "yes"})"), "skydome");
  EXPECT_EQ(error_of("{not json"), "");
  std::filesystem::remove(path);
}

namespace {
ReceptorMap map_of(std::array<float, 12> m) { return ReceptorMap{m}; }
float linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }
Rgb apply(const ReceptorMap& m, const Rgb& srgb) {
  const auto& a = m.m;
  const Rgb c{linear(srgb.r), linear(srgb.g), linear(srgb.b)};
  return {a[0] * c.r + a[1] * c.g + a[2] * c.b + a[3], a[4] * c.r + a[5] * c.g + a[6] * c.b + a[7],
          a[8] * c.r + a[9] * c.g + a[10] * c.b + a[11]};
}
}  // namespace

// Receptor signals: every ray's colour goes through its material's map (the
// background through the sky's) before the cone is integrated, in both
// kernel copies; with the sun the mapped signal is lit as the colour is.
TEST(Effects, ReceptorMapsApplyPerMaterialBeforeTheConeIsIntegrated) {
  const Scene scene = ground_and_roof();
  ReceptorMaps maps;
  maps.materials = {map_of({1, 0, 0, 0.1f, 0, 2, 0, 0, 0.5f, 0.5f, 0.5f, 0.25f}),   // ground
                    map_of({0, 0, 0, 0.7f, 0, 0, 0, 0.2f, 0, 0, 0, 0.05f})};      // roof: a measured spectrum
  maps.sky = map_of({0.2f, 0.7f, 0.1f, 0, 0.4f, 1.4f, 0.2f, 0, 0.6f, 2.1f, 0.3f, 0});
  maps.wall = maps.sky;
  std::vector<beeview::eye::Direction> dirs;
  for (double az = -150; az <= 150; az += 6)
    for (double el = -80; el <= 80; el += 6) dirs.push_back({az, el});
  const CompoundEye eye(dirs, 2.0);
  const Sampler sampler(SamplerKind::Vogel, 64);
  Pose pose;
  pose.set_position({0, 0.6, 0});
  pose.set_direction({0, 0, -1});
  for (bool with_sun : {false, true}) {
    Effects rgb_fx, q_fx;
    if (with_sun) rgb_fx.sun = q_fx.sun = SunLight{{0, 1, 0}, 0.3, true};
    q_fx.receptors = maps;
    Renderer rgb(scene), q(scene), q_generic(scene);
    for (Renderer* r : {&rgb, &q, &q_generic}) r->set_background(kBackground);
    rgb.set_effects(rgb_fx);
    q.set_effects(q_fx);
    q_generic.set_effects(q_fx);
    q_generic.set_kernels(Renderer::Kernels::Generic);
    const auto a = rgb.render(eye, sampler, pose), b = q.render(eye, sampler, pose), g = q_generic.render(eye, sampler, pose);
    int pure[3] = {0, 0, 0};
    for (int e = 0; e < 2; ++e)
      for (std::size_t i = 0; i < eye.ommatidia(e).size(); ++i) {
        const std::size_t k = (e == 0 ? 0 : eye.ommatidia(0).size()) + i;
        EXPECT_NEAR(b[k].r, g[k].r, 1e-5);
        EXPECT_NEAR(b[k].b, g[k].b, 1e-5);
        int kinds[3] = {0, 0, 0}, n = 0;
        for (const Eigen::Vector3d& dc : sample_directions(sampler, eye.ommatidia(e)[i].azimuth_deg,
                                                            eye.ommatidia(e)[i].elevation_deg, 2.0, e == 0)) {
          Eigen::Vector3d p;
          double t = 0;
          ++kinds[classify(pose.position(), pose.rotation() * dc, p, t)];
          ++n;
        }
        for (int kind = 0; kind < 3; ++kind) {
          if (kinds[kind] != n) continue;
          ++pure[kind];
          // The RGB render's light factor (1 without the sun) times the mapped colour.
          const Rgb base = kind == 0 ? kBackground : kind == 1 ? kGround : kRoof;
          const float light = kind == 0 ? 1.0f : a[k].g / base.g;
          const Rgb want = apply(kind == 0 ? maps.sky : maps.materials[kind - 1], base);
          EXPECT_NEAR(b[k].r, light * want.r, 2e-5) << kind;
          EXPECT_NEAR(b[k].g, light * want.g, 2e-5) << kind;
          EXPECT_NEAR(b[k].b, light * want.b, 2e-5) << kind;
        }
      }
    EXPECT_GT(pure[0], 50);
    EXPECT_GT(pure[1], 50);
    EXPECT_GT(pure[2], 3);
  }
  // Pinhole and panoramic images have no receptor signals: an error, not RGB.
  Renderer r(scene);
  Effects fx;
  fx.receptors = maps;
  r.set_effects(fx);
  EXPECT_THROW(r.render(PinholeCamera{}, pose), beeview::InputError);
  // One map per scene material.
  fx.receptors->materials.pop_back();
  r.set_effects(fx);
  EXPECT_THROW(r.render(eye, sampler, pose), std::invalid_argument);
}
