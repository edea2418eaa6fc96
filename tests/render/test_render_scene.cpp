// Rendering against geometry: every expected colour is computed in the test
// from the ray, the surface and the texture function.
#include <gtest/gtest.h>


#include <sys/stat.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <utility>
#include <vector>

#include "beeview/eyemodel/ommatidia_csv.h"
#include "beeview/core/angles.h"
#include "beeview/core/input_error.h"
#include "beeview/render/renderer.h"
#include "scene_util.h"
#include "test_util.h"
#include "texture_builder.h"

using namespace beeview::render;

namespace {
using beeview::kPi;

// A smooth colour function of the texture coordinates.
Rgb smooth(double u, double v) { return beeview::test::smooth_rgb(u, v); }

// Texture sampled from `smooth` at texel centres (v = 0 at the bottom row).
Texture smooth_texture(int n) { return beeview::test::texture_from(n, n, smooth); }

// The plane z = z0 over [-h, h]², uv = ((x + h)/2h, (y + h)/2h), shifted by `offset`.
Scene plane_scene(double z0, double h, const Eigen::Vector3d& offset, TextureFilter filter, int texture_px = 512) {
  SceneBuilder b;
  const int t = b.add_texture(smooth_texture(texture_px));
  const int m = b.add_material({"plane", {1, 0, 1}, t, TextureWrap::Clamp});
  std::vector<double> pos = {-h, -h, z0, h, -h, z0, h, h, z0, -h, h, z0};
  for (std::size_t i = 0; i < pos.size(); ++i) pos[i] += offset[i % 3];
  b.add_mesh(pos, {0, 0, 1, 0, 1, 1, 0, 1}, {0, 1, 2, 0, 2, 3}, {0, 1, 2, 0, 2, 3}, m);
  return std::move(b).build(filter);
}

struct Mesh {
  std::vector<double> pos;
  std::vector<float> uv;
  std::vector<std::uint32_t> tri;
};
// A UV sphere of radius r at c: uv = (longitude / 2pi, (latitude + pi/2) / pi).
Mesh uv_sphere(const Eigen::Vector3d& c, double r, int nlon, int nlat) {
  Mesh m;
  for (int j = 0; j <= nlat; ++j)
    for (int i = 0; i <= nlon; ++i) {
      const double lon = 2 * kPi * i / nlon, lat = -kPi / 2 + kPi * j / nlat;
      m.pos.insert(m.pos.end(), {c.x() + r * std::cos(lat) * std::sin(lon), c.y() + r * std::sin(lat),
                                 c.z() + r * std::cos(lat) * std::cos(lon)});
      m.uv.insert(m.uv.end(), {static_cast<float>(static_cast<double>(i) / nlon), static_cast<float>(static_cast<double>(j) / nlat)});
    }
  for (int j = 0; j < nlat; ++j)
    for (int i = 0; i < nlon; ++i) {
      const std::uint32_t a = j * (nlon + 1) + i, b = a + 1, cc = a + nlon + 1, d = cc + 1;
      m.tri.insert(m.tri.end(), {a, b, d, a, d, cc});
    }
  return m;
}

using beeview::test::intersect;

double channel_error(const Rgb& a, const Rgb& b) {
  return (std::fabs(a.r - b.r) + std::fabs(a.g - b.g) + std::fabs(a.b - b.b)) / 3;
}
Rgb pixel(const Image& img, int x, int y) { return {img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2)}; }

}  // namespace

// Pinhole view of a textured plane, bilinear lookup of a smooth texture:
// mean abs error against the texture function <= 0.3/255. Measured 0.195/255;
// a lookup half a texel off gives 0.40/255, one texel off 0.76/255.
TEST(Render, PinholeViewOfTexturedPlaneMatchesGeometry) {
  const Scene scene = plane_scene(-2, 4, Eigen::Vector3d::Zero(), TextureFilter::Bilinear);
  Renderer r(scene);
  PinholeCamera cam;
  cam.width = 96;
  cam.height = 64;
  cam.hfov_deg = 100;
  Pose pose;
  pose.set_position({0.3, -0.2, 0});
  pose.set_direction({0.1, 0.05, -1});
  const Image img = r.render(cam, pose);
  double sum = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Eigen::Vector3d d = pose.rotation() * cam.direction(x, y);
      const double t = (-2 - pose.position().z()) / d.z();
      const Eigen::Vector3d p = pose.position() + t * d;
      sum += channel_error(pixel(img, x, y), smooth((p.x() + 4) / 8, (p.y() + 4) / 8));
    }
  const double mae = sum / (cam.width * cam.height);
  RecordProperty("mae_255", std::to_string(mae * 255));
  EXPECT_LE(mae, 0.3 / 255);
}

// Nearest lookup returns exactly the texel the hit point falls in (away from
// texel edges, where float rounding may pick the neighbour).
TEST(Render, NearestLookupIsExactAwayFromTexelEdges) {
  const int n = 64;
  const Scene scene = plane_scene(-1, 1, Eigen::Vector3d::Zero(), TextureFilter::Nearest, n);
  const Texture tex = smooth_texture(n);
  Renderer r(scene);
  PinholeCamera cam;
  cam.width = cam.height = 80;
  cam.hfov_deg = 90;
  const Image img = r.render(cam, Pose());
  int checked = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Eigen::Vector3d d = cam.direction(x, y);
      const Eigen::Vector3d p = d * (-1 / d.z());
      const double tx = (p.x() + 1) / 2 * n, ty = (1 - (p.y() + 1) / 2) * n;
      if (std::fabs(tx - std::round(tx)) < 1e-3 || std::fabs(ty - std::round(ty)) < 1e-3) continue;
      const Rgb e = tex.texel(static_cast<int>(tx), static_cast<int>(ty));
      const Rgb g = pixel(img, x, y);
      ASSERT_EQ(g.r, e.r) << x << "," << y;
      ASSERT_EQ(g.g, e.g);
      ASSERT_EQ(g.b, e.b);
      ++checked;
    }
  EXPECT_GT(checked, 4000);  // pixel centres of 16 columns/rows fall on texel edges
}

// A textured (tessellated) sphere: the expected hit is found in the test by
// intersecting every triangle in double precision.
TEST(Render, PinholeViewOfTexturedSphereMatchesGeometry) {
  const Eigen::Vector3d centre(0.2, 0.1, -4);
  const Mesh m = uv_sphere(centre, 1.0, 32, 16);
  SceneBuilder b;
  const int t = b.add_texture(smooth_texture(512));
  const int mat = b.add_material({"ball", {1, 0, 1}, t, TextureWrap::Repeat});
  std::vector<std::int32_t> uvt(m.tri.begin(), m.tri.end());
  b.add_mesh(m.pos, m.uv, m.tri, uvt, mat);
  const Scene scene = std::move(b).build(TextureFilter::Bilinear);
  Renderer r(scene);
  r.set_background({0, 0, 0});
  PinholeCamera cam;
  cam.width = cam.height = 64;
  cam.hfov_deg = 40;
  const Image img = r.render(cam, Pose());
  double sum = 0;
  int hits = 0, disagree = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Eigen::Vector3d d = cam.direction(x, y);
      double best = 1e30, bu = 0, bv = 0;
      std::size_t bt = 0;
      for (std::size_t k = 0; k < m.tri.size(); k += 3) {
        double tt, u, v;
        auto vtx = [&](std::uint32_t i) { return Eigen::Vector3d(m.pos[3 * i], m.pos[3 * i + 1], m.pos[3 * i + 2]); };
        if (intersect(Eigen::Vector3d::Zero(), d, vtx(m.tri[k]), vtx(m.tri[k + 1]), vtx(m.tri[k + 2]), tt, u, v) && tt < best)
          best = tt, bu = u, bv = v, bt = k;
      }
      const Rgb g = pixel(img, x, y);
      const bool rendered_hit = g.r + g.g + g.b > 0;
      if ((best < 1e30) != rendered_hit) {
        ++disagree;  // a silhouette pixel decided differently by float vs double
        continue;
      }
      if (best == 1e30) continue;
      auto uv = [&](std::uint32_t i, int c) { return static_cast<double>(m.uv[2 * i + c]); };
      const double w = 1 - bu - bv;
      const double u = w * uv(m.tri[bt], 0) + bu * uv(m.tri[bt + 1], 0) + bv * uv(m.tri[bt + 2], 0);
      const double v = w * uv(m.tri[bt], 1) + bu * uv(m.tri[bt + 1], 1) + bv * uv(m.tri[bt + 2], 1);
      sum += channel_error(g, smooth(u, v));
      ++hits;
    }
  EXPECT_GT(hits, 1000);
  EXPECT_LE(disagree, 3);
  EXPECT_LE(sum / hits, 0.5 / 255);
}

// Panoramic view of a textured ground plane for arbitrary orientations.
TEST(Render, PanoramicViewOfTexturedPlaneMatchesGeometry) {
  SceneBuilder b;
  const int t = b.add_texture(smooth_texture(512));
  const int m = b.add_material({"ground", {1, 0, 1}, t, TextureWrap::Clamp});
  b.add_mesh({-20, -1, -20, 20, -1, -20, 20, -1, 20, -20, -1, 20}, {0, 0, 1, 0, 1, 1, 0, 1}, {0, 2, 1, 0, 3, 2},
             {0, 2, 1, 0, 3, 2}, m);
  const Scene scene = std::move(b).build(TextureFilter::Bilinear);
  Renderer r(scene);
  r.set_background({0, 0, 0});
  PanoramicCamera cam;
  cam.width = 120;
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 4; ++trial) {
    Pose pose;
    pose.set_rotation(Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix());
    const Image img = r.render(cam, pose);
    double sum = 0;
    int n = 0;
    for (int y = 0; y < cam.height(); ++y)
      for (int x = 0; x < cam.width; ++x) {
        const Eigen::Vector3d d = pose.rotation() * cam.direction(x, y);
        if (d.y() > -0.1) continue;  // misses the plane, or grazes it
        const Eigen::Vector3d p = d * (-1 / d.y());
        if (std::fabs(p.x()) > 19.9 || std::fabs(p.z()) > 19.9) continue;
        // uv: u = (x + 20)/40, v = (z + 20)/40 (vertex order above).
        sum += channel_error(pixel(img, x, y), smooth((p.x() + 20) / 40, (p.z() + 20) / 40));
        ++n;
      }
    EXPECT_GT(n, 1500);
    EXPECT_LE(sum / n, 0.5 / 255) << "trial " << trial;
  }
}

TEST(Render, MissesGetTheBackgroundAndDistanceIsMeasured) {
  const Scene scene = plane_scene(-2, 1, Eigen::Vector3d::Zero(), TextureFilter::Bilinear);
  Renderer r(scene);
  r.set_background({0.1f, 0.2f, 0.3f});
  PinholeCamera cam;
  cam.width = cam.height = 8;
  cam.hfov_deg = 10;
  Pose back;
  back.set_direction({0, 0, 1});
  const Image img = r.render(cam, back);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      EXPECT_EQ(img.at(x, y, 0), 0.1f);
      EXPECT_EQ(img.at(x, y, 2), 0.3f);
    }
  EXPECT_NEAR(*r.measure_distance({0, 0, 0}, {0, 0, -5}), 2.0, 1e-6);
  EXPECT_NEAR(*r.measure_distance({0.5, 0.5, 1}, {0, 0, -1}), 3.0, 1e-6);
  EXPECT_FALSE(r.measure_distance({0, 0, 0}, {0, 0, 1}).has_value());
  EXPECT_FALSE(r.measure_distance({0, 0, 0}, {0, 0, 0}).has_value());
  EXPECT_FALSE(r.measure_distance({NAN, 0, 0}, {0, 0, -1}).has_value());
}

// The BVH is built relative to a local origin: a scene at UTM-magnitude
// coordinates renders like the same scene at the origin (<= 1/255).
TEST(Render, SceneAtUtmMagnitudeRendersLikeAtTheOrigin) {
  const Eigen::Vector3d far(491419.0, 250.0, -5629293.0);
  const Scene a = plane_scene(-2, 4, Eigen::Vector3d::Zero(), TextureFilter::Bilinear);
  const Scene b = plane_scene(-2, 4, far, TextureFilter::Bilinear);
  PinholeCamera cam;
  cam.width = 64;
  cam.height = 48;
  cam.hfov_deg = 90;
  Pose pa, pb;
  pb.set_position(far);
  const Image ia = Renderer(a).render(cam, pa), ib = Renderer(b).render(cam, pb);
  double worst = 0;
  for (std::size_t i = 0; i < ia.data().size(); ++i) worst = std::max(worst, static_cast<double>(std::fabs(ia.data()[i] - ib.data()[i])));
  EXPECT_LE(worst, 1.0 / 255);
  EXPECT_NEAR(*Renderer(b).measure_distance(far, {0, 0, -1}), 2.0, 1e-4);
}

// Axis of every ommatidium of the published eye (right eye, and the mirrored
// left eye) equals its azimuth/elevation to 1e-6 rad.
TEST(Render, BeeEyeAxesMatchThePublishedEye) {
  const auto dirs = beeview::eye::load_ommatidia_csv(std::string(BEEVIEW_TEST_DATA_DIR) + "/ommatidia_reference_linear.csv");
  const CompoundEye eye(dirs, 2.6);
  const Scene scene = plane_scene(-2, 1, Eigen::Vector3d::Zero(), TextureFilter::Bilinear);
  Renderer r(scene);
  Pose pose;
  pose.set_direction({1, 0.5, -0.2});  // any orientation: compare in the camera frame
  const auto rays = r.bee_rays(eye, Sampler(SamplerKind::Disk, 1), pose);
  ASSERT_EQ(rays.dx.size(), 2 * dirs.size());
  double worst = 0;
  for (std::size_t i = 0; i < rays.dx.size(); ++i) {
    const Eigen::Vector3d local = pose.rotation().transpose() * Eigen::Vector3d(rays.dx[i], rays.dy[i], rays.dz[i]);
    const auto& d = dirs[i % dirs.size()];
    const double a = (i < dirs.size() ? -d.azimuth_deg : d.azimuth_deg) * kPi / 180, e = d.elevation_deg * kPi / 180;
    const Eigen::Vector3d expected(std::cos(e) * std::sin(a), std::sin(e), -std::cos(e) * std::cos(a));
    worst = std::max(worst, std::atan2(local.cross(expected).norm(), local.dot(expected)));
  }
  EXPECT_LE(worst, 1e-6);
}

// The test canvas of the thesis (data/test_canvas, thesis §5.2), pinhole at (0, 0, 0.5) looking at
// -z: the texture appears turned back upright, unmirrored: the top row reads
// 1..8 left to right and the red "1" cells run down the main diagonal.
TEST(Render, TestCanvasRendersUprightAndUnmirrored) {
  const std::string dir = std::string(BEEVIEW_SOURCE_DIR) + "/data/test_canvas";
  const Scene scene = Scene::load_obj(dir + "/test_scene.obj");
  EXPECT_TRUE(scene.warnings().empty());
  const Texture tex = Texture::load(dir + "/test_image.ppm");
  // Digit k's colour: the texture's bottom row holds digits 1..8 left to right.
  auto median_colour = [](auto get, int x0, int y0, int size) {
    std::vector<float> r, g, b;
    for (int y = y0 + size / 8; y < y0 + size - size / 8; ++y)
      for (int x = x0 + size / 8; x < x0 + size - size / 8; ++x) {
        const Rgb c = get(x, y);
        r.push_back(c.r), g.push_back(c.g), b.push_back(c.b);
      }
    auto med = [](std::vector<float>& v) {
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      return v[v.size() / 2];
    };
    return Rgb{med(r), med(g), med(b)};
  };
  std::vector<Rgb> digit(9);
  for (int k = 1; k <= 8; ++k)
    digit[k] = median_colour([&](int x, int y) { return tex.texel(x, y); }, (k - 1) * 64, 7 * 64, 64);
  PinholeCamera cam;
  cam.width = cam.height = 512;
  cam.hfov_deg = 2 * std::atan(1 / 0.5) * 180 / kPi;  // the canvas fills the view
  Pose pose;
  pose.set_position({0, 0, 0.5});
  const Image img = Renderer(scene).render(cam, pose);
  auto cell = [&](int col, int row) {
    return median_colour([&](int x, int y) { return pixel(img, x, y); }, col * 64, row * 64, 64);
  };
  for (int col = 0; col < 8; ++col) EXPECT_LT(channel_error(cell(col, 0), digit[col + 1]), 0.03) << "top row cell " << col;
  for (int i = 0; i < 8; ++i) EXPECT_LT(channel_error(cell(i, i), digit[1]), 0.03) << "diagonal cell " << i;
  EXPECT_GT(channel_error(cell(7, 0), digit[1]), 0.1);  // not mirrored: the top-right cell is not a "1"
}

TEST(Texture, EdgesWrapOrClampAndTheLastTexelIsRead) {
  std::vector<std::uint8_t> rgb = {10, 0, 0, 20, 0, 0, 30, 0, 0, 40, 0, 0};  // 2 x 2: top row 10 20, bottom 30 40
  const Texture t(2, 2, rgb);
  auto red = [&](float u, float v, TextureFilter f, TextureWrap w) { return std::lround(t.sample(u, v, f, w).r * 255); };
  EXPECT_EQ(red(0.99f, 0.01f, TextureFilter::Nearest, TextureWrap::Clamp), 40);   // last column, bottom row
  EXPECT_EQ(red(1.0f, 1.0f, TextureFilter::Bilinear, TextureWrap::Clamp), 20);    // top-right corner, not black
  EXPECT_EQ(red(1.25f, 0.75f, TextureFilter::Nearest, TextureWrap::Repeat), 10);  // wraps to u = 0.25
  EXPECT_EQ(red(-0.25f, 0.75f, TextureFilter::Nearest, TextureWrap::Repeat), 20);
  EXPECT_EQ(red(5.0f, 0.75f, TextureFilter::Nearest, TextureWrap::Clamp), 20);    // clamps to the last column
  EXPECT_EQ(red(0.5f, 0.5f, TextureFilter::Bilinear, TextureWrap::Clamp), 25);    // centre: mean of four
  EXPECT_EQ(red(NAN, 0.5f, TextureFilter::Bilinear, TextureWrap::Clamp), 0);
  // Repeat: the seam interpolates between the last and the first column.
  EXPECT_EQ(red(1.0f, 0.75f, TextureFilter::Bilinear, TextureWrap::Repeat), 15);
}

// Scenes authored z-up or left-handed are converted on load (--axes).
TEST(Scene, AxisConventionsAreConvertedOnLoad) {
  beeview::test::TempDir dir;
  beeview::test::write_text(dir.file("t.obj"), "v 1 2 3\nv 4 5 6\nv 7 8 10\nf 1 2 3\n");
  const auto check = [&](AxisConvention a, Eigen::Vector3d lo, Eigen::Vector3d hi) {
    SceneOptions o;
    o.axes = a;
    const Scene s = Scene::load_obj(dir.file("t.obj"), o);
    EXPECT_TRUE(s.bounds_min().isApprox(lo)) << s.bounds_min().transpose();
    EXPECT_TRUE(s.bounds_max().isApprox(hi)) << s.bounds_max().transpose();
    EXPECT_EQ(s.triangle_count(), 1u);
  };
  check(AxisConvention::YUpRightHanded, {1, 2, 3}, {7, 8, 10});
  check(AxisConvention::ZUpRightHanded, {1, 3, -8}, {7, 10, -2});  // (x, y, z) -> (x, z, -y)
  check(AxisConvention::YUpLeftHanded, {1, 2, -10}, {7, 8, -3});   // (x, y, z) -> (x, y, -z)
}

TEST(Scene, MalformedObjFilesNameTheFileAndTheProblem) {
  beeview::test::TempDir dir;
  beeview::test::write_text(dir.file("nan.obj"), "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n");
  beeview::test::write_text(dir.file("notex.obj"), "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl a\nf 1/1 2/1 3/1\n");
  beeview::test::write_text(dir.file("m.mtl"), "newmtl a\nmap_Kd not_an_image.png\n");
  beeview::test::write_text(dir.file("not_an_image.png"), "hello");
  // The texture error names the MTL record that names the texture.
  for (const auto& [f, where] : std::vector<std::pair<std::string, std::string>>{
           {"nan.obj", "nan.obj"}, {"notex.obj", "m.mtl:2: map_Kd"}, {"missing.obj", "missing.obj"}}) {
    try {
      Scene::load_obj(dir.file(f));
      ADD_FAILURE() << f << " loaded";
    } catch (const beeview::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
    }
  }
}

// The OBJ's mtllib and usemtl records and the MTL's map_Kd and Kd records
// are named by file and line: tinyobjloader itself says nothing, or nothing
// with a line.
namespace {
const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n";
const std::string kFace = "f 1/1 2/2 3/3\n";

beeview::InputError load_error(const std::string& obj) {
  try {
    Scene::load_obj(obj);
  } catch (const beeview::InputError& e) {
    return e;
  }
  return beeview::InputError("", 0, "", "no error");
}
}  // namespace

TEST(SceneMtl, UsemtlNamingNoMaterialIsAWarningWithTheObjLine) {
  beeview::test::TempDir dir;
  beeview::test::write_text(dir.file("m.mtl"), "newmtl leaf\nKd 0 1 0\n");
  beeview::test::write_text(dir.file("s.obj"), "usemtl leaf\n" + kTriangle + kFace +  // lines 1-8
                                                   "mtllib m.mtl\n"                    // 9
                                                   "usemtl bark\n" + kFace +           // 10, 11
                                                   "  usemtl leaf\n" + kFace +         // 12, 13
                                                   "usemtl bark\n" + kFace);           // 14, 15: said once
  const Scene scene = Scene::load_obj(dir.file("s.obj"));
  EXPECT_EQ(scene.triangle_count(), 4u);
  const std::string obj = dir.file("s.obj");
  EXPECT_EQ(scene.warnings(),
            (std::vector<std::string>{
                obj + ":1: usemtl 'leaf' comes before the mtllib that defines it (line 9); its faces get the default "
                      "grey material",
                obj + ":10: usemtl 'bark' is not defined in any mtllib file; its faces get the default grey "
                      "material"}));

  // At most 20, then a count; a scene without such records has none.
  std::string many = "mtllib m.mtl\n" + kTriangle;
  for (int k = 0; k < 25; ++k) many += "usemtl m" + std::to_string(k) + "\n" + kFace;
  beeview::test::write_text(dir.file("many.obj"), many);
  const Scene crowded = Scene::load_obj(dir.file("many.obj"));
  ASSERT_EQ(crowded.warnings().size(), 21u);
  EXPECT_EQ(crowded.warnings()[0], dir.file("many.obj") + ":8: usemtl 'm0' is not defined in any mtllib file; its "
                                                          "faces get the default grey material");
  EXPECT_EQ(crowded.warnings()[20], dir.file("many.obj") + ": and 5 more warnings");
  beeview::test::write_text(dir.file("fine.obj"), "mtllib m.mtl\n" + kTriangle + "usemtl leaf\n" + kFace);
  EXPECT_TRUE(Scene::load_obj(dir.file("fine.obj")).warnings().empty());
}

// Lines end as tinyobjloader ends them (also at a lone CR), so the numbers agree.
TEST(SceneMtl, LineNumbersCountOldMacLineEndings) {
  beeview::test::TempDir dir;
  beeview::test::write_text(dir.file("s.obj"), "v 0 0 0\rv 1 0 0\r\nv 0 1 0\rusemtl bark\rf 1 2 3\r");
  const Scene scene = Scene::load_obj(dir.file("s.obj"));
  EXPECT_EQ(scene.triangle_count(), 1u);
  EXPECT_EQ(scene.warnings(), std::vector<std::string>{dir.file("s.obj") + ":4: usemtl 'bark' is not defined in any "
                                                                           "mtllib file; its faces get the default "
                                                                           "grey material"});
}

TEST(SceneMtl, MissingMtllibFileIsAnErrorWithTheObjLine) {
  beeview::test::TempDir dir;
  beeview::test::write_text(dir.file("m.mtl"), "newmtl leaf\n");
  beeview::test::write_text(dir.file("s.obj"), kTriangle + "mtllib gone.mtl\n" + kFace);
  const beeview::InputError e = load_error(dir.file("s.obj"));
  EXPECT_EQ(std::string(e.what()), dir.file("s.obj") + ":7: mtllib: no such material file 'gone.mtl' (looked in " +
                                       dir.path() + ")");
  EXPECT_EQ(e.file(), dir.file("s.obj"));
  EXPECT_EQ(e.line(), 7);
  EXPECT_EQ(e.field(), "mtllib");
  // Also the second file of a record whose first file exists; an absolute name as it is.
  beeview::test::write_text(dir.file("two.obj"), "mtllib m.mtl gone.mtl\n" + kTriangle + kFace);
  EXPECT_EQ(std::string(load_error(dir.file("two.obj")).what()),
            dir.file("two.obj") + ":1: mtllib: no such material file 'gone.mtl' (looked in " + dir.path() + ")");
  beeview::test::write_text(dir.file("abs.obj"), "mtllib " + dir.file("gone.mtl") + "\n" + kTriangle + kFace);
  EXPECT_EQ(std::string(load_error(dir.file("abs.obj")).what()),
            dir.file("abs.obj") + ":1: mtllib: no such material file '" + dir.file("gone.mtl") + "'");
}

TEST(SceneMtl, UnreadableTextureIsAnErrorWithTheMtlLine) {
  beeview::test::TempDir dir;
  beeview::test::write_text(dir.file("m.mtl"), "# leaves\nnewmtl leaf\nKd 0 1 0\n\nmap_Kd missing.png\n");
  beeview::test::write_text(dir.file("s.obj"), "mtllib m.mtl\n" + kTriangle + "usemtl leaf\n" + kFace);
  const beeview::InputError e = load_error(dir.file("s.obj"));
  const std::string png = dir.file("missing.png");
  EXPECT_EQ(std::string(e.what()), dir.file("m.mtl") + ":5: map_Kd: material 'leaf': " + png +
                                       ": cannot read texture image: Could not open file \"" + png + "\"");
  EXPECT_EQ(e.file(), dir.file("m.mtl"));
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.field(), "map_Kd");
}

TEST(SceneMtl, MtllibNamingAFolderOrAFifoIsAnErrorNotAHang) {
  beeview::test::TempDir dir;
  std::filesystem::create_directory(dir.file("sub"));
  beeview::test::write_text(dir.file("dir.obj"), "mtllib sub\n" + kTriangle + kFace);
  EXPECT_EQ(std::string(load_error(dir.file("dir.obj")).what()),
            dir.file("dir.obj") + ":1: mtllib: material file '" + dir.file("sub") +
                "' is a folder, not a regular file");
  // Opening a FIFO without a writer blocks (as reading /dev/zero never ends).
  ASSERT_EQ(mkfifo(dir.file("pipe.mtl").c_str(), 0600), 0);
  beeview::test::write_text(dir.file("fifo.obj"), kTriangle + "mtllib pipe.mtl\n" + kFace);
  const beeview::InputError e = load_error(dir.file("fifo.obj"));
  EXPECT_EQ(std::string(e.what()),
            dir.file("fifo.obj") + ":7: mtllib: material file '" + dir.file("pipe.mtl") +
                "' is a FIFO, not a regular file");
  EXPECT_EQ(e.line(), 7);
  EXPECT_EQ(e.field(), "mtllib");
}

TEST(SceneMtl, MtllibFileOver256MiBIsAnError) {
  beeview::test::TempDir dir;
  beeview::test::write_text(dir.file("big.mtl"), "");
  std::filesystem::resize_file(dir.file("big.mtl"), (std::uintmax_t{256} << 20) + 1);  // sparse: no disk used
  beeview::test::write_text(dir.file("s.obj"), "mtllib big.mtl\n" + kTriangle + kFace);
  EXPECT_EQ(std::string(load_error(dir.file("s.obj")).what()),
            dir.file("s.obj") + ":1: mtllib: material file '" + dir.file("big.mtl") +
                "' is 268435457 bytes; at most 256 MiB are read");
}

// Kd 1e999 reads as inf: an error at its line, not an infinite colour.
TEST(SceneMtl, NonFiniteKdIsAnErrorWithTheMtlLine) {
  beeview::test::TempDir dir;
  beeview::test::write_text(dir.file("m.mtl"), "newmtl leaf\nKd 0.1 1e999 0\n");
  beeview::test::write_text(dir.file("s.obj"), "mtllib m.mtl\n" + kTriangle + "usemtl leaf\n" + kFace);
  EXPECT_EQ(std::string(load_error(dir.file("s.obj")).what()),
            dir.file("m.mtl") + ":2: Kd: material 'leaf': the colour is not finite (beyond the float range)");
}

// Every file of "mtllib a b" is read (the Wavefront OBJ format's mtllib
// statement), not only the first; a file named twice is read once.
TEST(SceneMtl, EveryFileOfAnMtllibRecordIsRead) {
  beeview::test::TempDir dir;
  beeview::test::write_text(dir.file("a.mtl"), "newmtl leaf\nKd 0 1 0\n");
  beeview::test::write_text(dir.file("b.mtl"), "newmtl bark\nKd 0.5 0.25 0\n");
  beeview::test::write_text(dir.file("s.obj"),
                            "mtllib a.mtl b.mtl\nmtllib a.mtl\n" + kTriangle + "usemtl bark\n" + kFace);
  const Scene scene = Scene::load_obj(dir.file("s.obj"));
  EXPECT_TRUE(scene.warnings().empty()) << scene.warnings().front();
  ASSERT_EQ(scene.materials().size(), 3u);  // leaf, bark, the default
  EXPECT_EQ(scene.materials()[1].name, "bark");
  EXPECT_EQ(scene.shade(0, 0, 0.2f, 0.2f).g, 0.25f);  // the one mesh: bark's Kd
}

// The bee camera's colours (packet kernels, weights, misses, both eyes) equal
// a reference built in the test from sample_directions(), ray-plane hits in
// double precision and Texture::sample. The ommatidia that see the plane's
// edge are included: they are where the weighting of misses matters. A ray
// that passes within 0.1 mm of the edge may be decided either way (float vs
// double); its weight is the tolerance it adds.
TEST(Render, BeeViewEqualsWeightedSumOverItsSampleDirections) {
  const Scene scene = plane_scene(-2, 3, Eigen::Vector3d::Zero(), TextureFilter::Bilinear);
  const Texture tex = smooth_texture(512);
  Renderer r(scene);
  r.set_background({0.2f, 0.4f, 0.6f});
  std::vector<beeview::eye::Direction> dirs;
  for (double a = -40; a <= 200; a += 7.3)
    for (double e = -60; e <= 60; e += 9.1) dirs.push_back({a, e});
  const CompoundEye eye(dirs, 2.6);
  for (SamplerKind kind : {SamplerKind::Disk, SamplerKind::Vogel}) {
    const Sampler sampler(kind, 53);  // not a multiple of 16: padded last packet
    Pose pose;
    pose.set_position({0.1, -0.2, 0});
    pose.set_direction({0.05, -0.1, -1});
    const auto colours = r.render(eye, sampler, pose);
    double worst = 0, worst_partly = 0;
    int mixed = 0;  // partly covered ommatidia without an ambiguous ray
    for (int e = 0; e < 2; ++e)
      for (std::size_t i = 0; i < eye.ommatidia(e).size(); ++i) {
        const auto& o = eye.ommatidia(e)[i];
        const auto sd = sample_directions(sampler, o.azimuth_deg, o.elevation_deg, o.acceptance_deg, e == 0);
        double er = 0, eg = 0, eb = 0, ambiguous_weight = 0;
        int hits = 0;
        for (std::size_t k = 0; k < sd.size(); ++k) {
          const Eigen::Vector3d d = pose.rotation() * sd[k];
          const double t = d.z() < 0 ? (-2 - pose.position().z()) / d.z() : -1;
          const Eigen::Vector3d p = pose.position() + t * d;
          Rgb c{0.2f, 0.4f, 0.6f};
          if (t > 0 && std::fabs(p.x()) < 3 && std::fabs(p.y()) < 3) {
            c = tex.sample(static_cast<float>((p.x() + 3) / 6), static_cast<float>((p.y() + 3) / 6),
                           TextureFilter::Bilinear, TextureWrap::Clamp);
            ++hits;
          }
          if (t > 0 && std::max(std::fabs(p.x()), std::fabs(p.y())) > 3 - 1e-4 &&
              std::max(std::fabs(p.x()), std::fabs(p.y())) < 3 + 1e-4)
            ambiguous_weight += sampler.weights()[k];
          er += sampler.weights()[k] * c.r, eg += sampler.weights()[k] * c.g, eb += sampler.weights()[k] * c.b;
        }
        const bool partly = hits > 0 && hits < static_cast<int>(sd.size());
        const Rgb g = colours[(e == 0 ? 0 : eye.ommatidia(0).size()) + i];
        const double error = std::max({std::fabs(g.r - er), std::fabs(g.g - eg), std::fabs(g.b - eb)});
        EXPECT_LT(error, 1e-4 + ambiguous_weight) << to_string(kind) << " eye " << e << " ommatidium " << i
                                                  << (partly ? " (partly on the plane)" : "");
        if (partly && ambiguous_weight == 0) {
          ++mixed;
          worst_partly = std::max(worst_partly, error);
        }
        worst = std::max(worst, error - ambiguous_weight);
      }
    EXPECT_LT(worst, 1e-4) << to_string(kind);
    EXPECT_GT(mixed, 10) << to_string(kind);  // the view does include the plane's edge, with no ray on it
    EXPECT_LT(worst_partly, 1e-4) << to_string(kind);
  }
}

TEST(Render, VertexColoursAreInterpolatedOverEachTriangle) {
  // One triangle at z = -2 with a red, a green and a blue corner, seen head on
  // through a pinhole camera: every pixel centre that hits it sees the
  // barycentric mix of the corner colours at the hit point (computed here in
  // double from the pixel's ray), also through the renderer's packet kernels.
  SceneBuilder b;
  const int m = b.add_material({"vc", {0.8f, 0.8f, 0.8f}, -1, TextureWrap::Repeat});
  const Eigen::Vector3d A(-1, -1, -2), B(1, -1, -2), C(0, 1, -2);
  b.add_mesh({A.x(), A.y(), A.z(), B.x(), B.y(), B.z(), C.x(), C.y(), C.z()}, {}, {0, 1, 2}, {}, m,
             {1, 0, 0, 0, 1, 0, 0, 0, 1});
  const Scene scene = std::move(b).build(TextureFilter::Bilinear);
  Renderer r(scene);
  r.set_background({0, 0, 0});
  PinholeCamera cam;
  cam.width = 64, cam.height = 48, cam.vfov_deg = 70;
  const Image img = r.render(cam, Pose());
  int checked = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      double t, u, v;
      if (!intersect(Eigen::Vector3d::Zero(), cam.direction(x, y), A, B, C, t, u, v)) continue;
      if (u < 0.02 || v < 0.02 || u + v > 0.98) continue;  // away from the edges (float ray-edge ties)
      EXPECT_NEAR(img.at(x, y, 0), 1 - u - v, 1e-4) << x << "," << y;
      EXPECT_NEAR(img.at(x, y, 1), u, 1e-4) << x << "," << y;
      EXPECT_NEAR(img.at(x, y, 2), v, 1e-4) << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, 300);
  EXPECT_THROW(SceneBuilder().add_mesh({0, 0, 0}, {}, {}, {}, 0, {0.5f}), std::invalid_argument);
}

TEST(Render, PackedTexturesShadeExactlyLikeRgbaOnes) {
  // The same texels stored as RGBA words and packed at 3 bytes: every
  // lookup (nearest, bilinear, both wraps; the packet path and texel()) gives
  // the same bits, and a rendered plane the same image, also through the
  // renderer's fused kernels. Odd sizes: tiles at the edges are partly empty.
  const int w = 37, h = 23;
  std::vector<std::uint8_t> rgb(3 * w * h);
  for (std::size_t k = 0; k < rgb.size(); ++k) rgb[k] = static_cast<std::uint8_t>((k * 97 + k / 7) % 256);
  const Texture a(w, h, rgb);
  Texture b(Texture::Storage::Packed, w, h);
  for (int j = 0; j < h; ++j) b.set_row(j, &rgb[3 * static_cast<std::size_t>(j) * w]);
  ASSERT_TRUE(b.packed());
  EXPECT_FALSE(a.packed());
  EXPECT_LT(b.bytes(), a.bytes());
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      EXPECT_EQ(a.texel(i, j).r, b.texel(i, j).r);
      EXPECT_EQ(a.texel(i, j).b, b.texel(i, j).b);
    }
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> uv(-1.5f, 2.5f);
  for (TextureFilter f : {TextureFilter::Nearest, TextureFilter::Bilinear})
    for (TextureWrap wr : {TextureWrap::Repeat, TextureWrap::Clamp})
      for (int rep = 0; rep < 50; ++rep) {
        alignas(64) float u[16], v[16], wt[16], ra[16] = {}, ga[16] = {}, ba[16] = {}, rb[16] = {}, gb[16] = {},
                                               bb[16] = {};
        for (int l = 0; l < 16; ++l) u[l] = uv(rng), v[l] = uv(rng), wt[l] = (l % 5) ? 0.5f : 0.0f;
        a.accumulate16(u, v, wt, f, wr, ra, ga, ba);
        b.accumulate16(u, v, wt, f, wr, rb, gb, bb);
        for (int l = 0; l < 16; ++l) {
          EXPECT_EQ(ra[l], rb[l]);
          EXPECT_EQ(ga[l], gb[l]);
          EXPECT_EQ(ba[l], bb[l]);
        }
      }
  // A plane with each texture, seen by the pinhole camera (the fused packet kernel).
  auto plane = [&](Texture t) {
    SceneBuilder sb;
    const int ti = sb.add_texture(std::move(t));
    const int m = sb.add_material({"p", {1, 0, 1}, ti, TextureWrap::Repeat});
    sb.add_mesh({-2, -2, -3, 2, -2, -3, 2, 2, -3, -2, 2, -3}, {0, 0, 3, 0, 3, 3, 0, 3}, {0, 1, 2, 0, 2, 3},
                {0, 1, 2, 0, 2, 3}, m);
    return std::move(sb).build(TextureFilter::Bilinear);
  };
  const Scene sa = plane(Texture(w, h, rgb));
  Texture packed(Texture::Storage::Packed, w, h);
  for (int j = 0; j < h; ++j) packed.set_row(j, &rgb[3 * static_cast<std::size_t>(j) * w]);
  const Scene sp = plane(std::move(packed));
  PinholeCamera cam;
  cam.width = 64, cam.height = 48;
  const Image ia = Renderer(sa).render(cam, Pose()), ib = Renderer(sp).render(cam, Pose());
  EXPECT_EQ(ia.data(), ib.data());
  // Bee views, bilinear and ray-cone filtered (mip levels of a packed texture are RGBA words).
  std::vector<beeview::eye::Direction> dirs;
  for (int k = 0; k < 40; ++k) dirs.push_back({-25.0 + 1.3 * k, -20.0 + k});
  const CompoundEye eye(dirs, 3.0);
  const Sampler sampler(SamplerKind::Disk, 50);
  for (TextureFilter f : {TextureFilter::Bilinear, TextureFilter::Filtered}) {
    Scene fa = plane(Texture(w, h, rgb));
    Texture pk(Texture::Storage::Packed, w, h);
    for (int j = 0; j < h; ++j) pk.set_row(j, &rgb[3 * static_cast<std::size_t>(j) * w]);
    Scene fp = plane(std::move(pk));
    fa.set_filter(f);
    fp.set_filter(f);
    const std::vector<Rgb> ca = Renderer(fa).render(eye, sampler, Pose()), cp = Renderer(fp).render(eye, sampler, Pose());
    ASSERT_EQ(ca.size(), cp.size());
    for (std::size_t k = 0; k < ca.size(); ++k) {
      EXPECT_EQ(ca[k].r, cp[k].r) << to_string(f) << " " << k;
      EXPECT_EQ(ca[k].b, cp[k].b) << to_string(f) << " " << k;
    }
  }
}
