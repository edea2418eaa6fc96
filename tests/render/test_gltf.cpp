// glTF scenes (render/gltf.h): the loader against the equivalent OBJ scene,
// CompoundRay's compound-eye placement and simple_sky, and the exact errors.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>

#include "beeview/core/angles.h"
#include "beeview/core/input_error.h"
#include "beeview/eyemodel/eye_file.h"
#include "beeview/render/compound_eye.h"
#include "beeview/render/gltf.h"
#include "beeview/render/image.h"
#include "beeview/render/renderer.h"
#include "beeview/render/sampler.h"
#include "gltf_writer.h"
#include "test_util.h"

namespace {

using namespace beeview;
using beeview::test::GltfWriter;
using beeview::test::TempDir;
using beeview::test::write_text;

using beeview::kPi;

// A 4 x 4 texture of distinct colours, written as PNG.
void write_texture(const std::string& path) {
  render::Image img(4, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      img.at(x, y, 0) = (40 + 50 * x) / 255.0f;
      img.at(x, y, 1) = (30 + 60 * y) / 255.0f;
      img.at(x, y, 2) = ((x + y) % 2 ? 200 : 20) / 255.0f;
    }
  render::write_image(img, path);
}

// The quad's corners (local to its node) and their glTF uvs (v down from the top).
const float kQuad[12] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
const float kUv[8] = {0, 1, 1, 1, 1, 0, 0, 0};

// The test's own world transforms: parent = translation (0.4, -0.2, -3) and
// 25 degrees about +y; child = scale 1.5 by a matrix, then moved 0.1 along z.
Eigen::Matrix4d parent_transform() {
  Eigen::Affine3d t = Eigen::Translation3d(0.4, -0.2, -3) * Eigen::AngleAxisd(25 * kPi / 180, Eigen::Vector3d::UnitY());
  return t.matrix();
}
Eigen::Matrix4d child_transform() {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() *= 1.5;
  m(2, 3) = 0.1;
  return m;
}

// A textured quad under a two-node hierarchy and a compound-eye camera.
std::string quad_scene(GltfWriter& w, const nlohmann::json& camera_extras, const std::string& image_uri = "tex.png") {
  const int pos = w.floats(std::vector<float>(kQuad, kQuad + 12), "VEC3", 3);
  const int uv = w.floats(std::vector<float>(kUv, kUv + 8), "VEC2", 2);
  const int idx = w.indices({0, 1, 2, 0, 2, 3});
  w.push("images", {{"uri", image_uri}});
  w.push("samplers", {{"magFilter", 9729}, {"wrapS", 33071}, {"wrapT", 33071}});
  w.push("textures", {{"source", 0}, {"sampler", 0}});
  w.push("materials", {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});
  const int mesh = w.mesh({{"POSITION", pos}, {"TEXCOORD_0", uv}}, idx, 0);
  std::vector<double> m(16);
  const Eigen::Matrix4d c = child_transform();
  for (int k = 0; k < 16; ++k) m[k] = c(k % 4, k / 4);
  const int child = w.node({{"mesh", mesh}, {"matrix", m}}, false);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(25 * kPi / 180, Eigen::Vector3d::UnitY()));
  w.node({{"translation", {0.4, -0.2, -3}}, {"rotation", {q.x(), q.y(), q.z(), q.w()}}, {"children", {child}}}, true);
  w.push("cameras", {{"name", "bee"}, {"type", "perspective"},
                     {"perspective", {{"yfov", 0.8}, {"znear", 0.01}}}, {"extras", camera_extras}});
  // The camera: at (0.2, 0.1, 0.5), turned 5 degrees right and 4 down, scaled 2 (uniformly).
  const Eigen::Quaterniond qc(Eigen::AngleAxisd(-5 * kPi / 180, Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(-4 * kPi / 180, Eigen::Vector3d::UnitX()));
  w.node({{"camera", 0}, {"translation", {0.2, 0.1, 0.5}}, {"rotation", {qc.x(), qc.y(), qc.z(), qc.w()}},
          {"scale", {2, 2, 2}}},
         true);
  return w.gltf();
}

// A CompoundRay .eye file: in ITS frame +z is the camera's viewing direction.
// Ommatidia of both eyes look forward (+z) within 12 degrees (at the quad).
std::vector<std::array<double, 8>> eye_records() {
  std::vector<std::array<double, 8>> r;
  for (int i = 0; i < 20; ++i) {
    const double side = i < 10 ? -1 : 1;
    const double a = (i % 10 - 4.5) * 2.5 * kPi / 180, e = ((i * 7) % 5 - 2) * 3 * kPi / 180;
    const Eigen::Vector3d d(std::sin(a) * std::cos(e), std::sin(e), std::cos(a) * std::cos(e));
    r.push_back({side * 0.01 + 0.001 * (i % 3), 0.002 * (i % 4), 0.003, d.x(), d.y(), d.z(), 0.02, 0.004});
  }
  return r;
}
std::string eye_text(const std::vector<std::array<double, 8>>& records, bool flip_z, double scale) {
  std::string s;
  char buf[300];
  for (const auto& r : records) {
    const double z = flip_z ? -1 : 1;
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", scale * r[0], scale * r[1],
                  z * scale * r[2], r[3], r[4], z * r[5], r[6], scale * r[7]);
    s += buf;
  }
  return s;
}

// The OBJ of the same quad, its vertices moved to the world by the test's transforms.
void write_obj_quad(const TempDir& dir) {
  const Eigen::Matrix4d world = parent_transform() * child_transform();
  std::string obj = "mtllib quad.mtl\n";
  char buf[200];
  for (int v = 0; v < 4; ++v) {
    const Eigen::Vector4d p = world * Eigen::Vector4d(kQuad[3 * v], kQuad[3 * v + 1], kQuad[3 * v + 2], 1);
    std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g\n", p.x(), p.y(), p.z());
    obj += buf;
  }
  for (int v = 0; v < 4; ++v) {
    std::snprintf(buf, sizeof buf, "vt %.17g %.17g\n", kUv[2 * v], 1.0 - kUv[2 * v + 1]);  // OBJ's v runs up
    obj += buf;
  }
  obj += "usemtl tex\nf 1/1 2/2 3/3 4/4\n";
  write_text(dir.file("quad.obj"), obj);
  write_text(dir.file("quad.mtl"), "newmtl tex\nKd 1 1 1\nmap_Kd -clamp on tex.png\n");
}

TEST(Gltf, CompoundEyeCameraSeesWhatTheObjSceneSeesThroughTheEyeFileAtTheNodesPose) {
  TempDir dir;
  write_texture(dir.file("tex.png"));
  GltfWriter w;
  write_text(dir.file("scene.gltf"),
             quad_scene(w, {{"compound-eye", "true"}, {"compound-structure", "eyes/bee.eye"},
                            {"compound-projection", "spherical_orientationwise"}}));
  std::filesystem::create_directory(dir.file("eyes"));
  write_text(dir.file("eyes/bee.eye"), eye_text(eye_records(), false, 1));
  write_obj_quad(dir);

  const render::GltfScene g = render::load_gltf(dir.file("scene.gltf"));
  ASSERT_EQ(g.cameras.size(), 1u);
  const render::GltfCamera& cam = g.cameras[0];
  EXPECT_EQ(cam.name, "bee");
  EXPECT_TRUE(cam.compound_eye);
  EXPECT_EQ(cam.compound_projection, "spherical_orientationwise");
  EXPECT_EQ(cam.eye_path, dir.file("eyes/bee.eye"));
  EXPECT_NEAR(cam.scale_factor, 2, 1e-12);
  const render::CompoundEye eye = render::CompoundEye::from_eye_file(
      render::compoundray_eye_records(eye::load_eye_file(cam.eye_path), cam.scale_factor), 1.0, cam.eye_path);
  render::Pose pose;
  pose.set_position(cam.position_m);
  pose.set_rotation(cam.rotation);

  // The same view by hand: the OBJ scene, the .eye file in beeview's frame
  // (z negated: beeview's -z is forward, CompoundRay's +z), lengths times the
  // node's scale, and the pose the camera node implies.
  write_text(dir.file("beeview.eye"), eye_text(eye_records(), true, 2));
  const render::Scene obj = render::Scene::load_obj(dir.file("quad.obj"));
  const render::CompoundEye obj_eye = render::load_eye_file_eye(dir.file("beeview.eye"), 1.0);
  render::Pose obj_pose;
  obj_pose.set_position({0.2, 0.1, 0.5});
  obj_pose.set_rotation((Eigen::AngleAxisd(-5 * kPi / 180, Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(-4 * kPi / 180, Eigen::Vector3d::UnitX()))
                            .toRotationMatrix());

  const render::Sampler sampler(render::SamplerKind::Vogel, 64);
  render::Renderer r1(g.scene), r2(obj);
  r1.set_background({0, 0, 0});
  r2.set_background({0, 0, 0});
  const std::vector<render::Rgb> a = r1.render(eye, sampler, pose), b = r2.render(obj_eye, sampler, obj_pose);
  ASSERT_EQ(a.size(), 20u);
  ASSERT_EQ(b.size(), a.size());
  int on_quad = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].r, b[i].r, 1e-5) << "ommatidium " << i;
    EXPECT_NEAR(a[i].g, b[i].g, 1e-5) << "ommatidium " << i;
    EXPECT_NEAR(a[i].b, b[i].b, 1e-5) << "ommatidium " << i;
    on_quad += a[i].r + a[i].g + a[i].b > 0.1f;
  }
  // The eye looks along CompoundRay's +z: at the quad in front, not behind.
  EXPECT_EQ(on_quad, 20);
}

TEST(Gltf, GlbWithEmbeddedImageReadsTheSameTrianglesAndTexels) {
  TempDir dir;
  write_texture(dir.file("tex.png"));
  GltfWriter text;
  write_text(dir.file("a.gltf"), quad_scene(text, {}));
  GltfWriter bin;
  quad_scene(bin, {}, "");
  bin.doc["images"][0] = {{"bufferView", bin.bytes_view(beeview::test::read_text(dir.file("tex.png")))},
                          {"mimeType", "image/png"}};
  write_text(dir.file("b.GLB"), bin.glb());
  const render::GltfScene a = render::load_gltf(dir.file("a.gltf")), b = render::load_gltf(dir.file("b.GLB"));
  EXPECT_TRUE(render::is_gltf_path(dir.file("b.GLB")));
  EXPECT_EQ(a.scene.triangle_count(), 2u);
  EXPECT_EQ(b.scene.triangle_count(), 2u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.scene.bounds_min()[k], b.scene.bounds_min()[k], 0);
  ASSERT_EQ(b.scene.textures().size(), 1u);
  EXPECT_NEAR(b.scene.textures()[0].texel(2, 3).g, (30 + 60 * 3) / 255.0f, 1e-6);
  EXPECT_EQ(b.scene.materials()[0].wrap, render::TextureWrap::Clamp);
  EXPECT_EQ(a.declared_filter, render::TextureFilter::Bilinear);
}

TEST(Gltf, BaseColorFactorTintsTexelsAndColour0IsInterpolated) {
  TempDir dir;
  write_texture(dir.file("tex.png"));
  GltfWriter w;
  quad_scene(w, {});
  w.doc["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = {0.5, 1.0, 0.25, 1.0};
  // A second mesh: a triangle with unorm8 vertex colours and a factor material.
  const float tri[9] = {5, 0, 0, 6, 0, 0, 5, 1, 0};
  const int pos = w.floats(std::vector<float>(tri, tri + 9), "VEC3", 3);
  const std::string rgba = std::string("\xff\x00\x00\xff\x00\xff\x00\xff\x00\x00\xff\xff", 12);
  const int view = w.bytes_view(rgba);
  w.doc["accessors"].push_back({{"bufferView", view}, {"componentType", 5121}, {"normalized", true}, {"count", 3}, {"type", "VEC4"}});
  const int col = static_cast<int>(w.doc["accessors"].size()) - 1;
  const int mat = w.push("materials", {{"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.5, 0.5, 1}}}}});
  w.node({{"mesh", w.mesh({{"POSITION", pos}, {"COLOR_0", col}}, -1, mat)}}, true);
  write_text(dir.file("s.gltf"), w.gltf());
  const render::GltfScene g = render::load_gltf(dir.file("s.gltf"));
  ASSERT_EQ(g.scene.textures().size(), 1u);
  const render::Rgb t = g.scene.textures()[0].texel(1, 2);
  EXPECT_NEAR(t.r, std::round(90 * 0.5) / 255, 1e-6);
  EXPECT_NEAR(t.g, 150 / 255.0, 1e-6);
  EXPECT_NEAR(t.b, std::round(200 * 0.25) / 255, 1e-6);
  // The triangle is mesh 1 (geometry 1); barycentrics (0.25, 0.5) weigh the corners 0.25, 0.25, 0.5.
  const render::Rgb c = g.scene.shade(1, 0, 0.25f, 0.5f);
  EXPECT_NEAR(c.r, 0.5 * 0.25, 1e-6);
  EXPECT_NEAR(c.g, 0.5 * 0.25, 1e-6);
  EXPECT_NEAR(c.b, 0.5 * 0.5, 1e-6);
}

TEST(Gltf, SimpleSkyMissesEqualCompoundRaysFormulaWithin1Over255) {
  TempDir dir;
  GltfWriter w;
  const float tri[9] = {0, -5000, 0, 0.001f, -5000, 0, 0, -5000, 0.001f};  // far below: no ray meets it
  w.node({{"mesh", w.mesh({{"POSITION", w.floats(std::vector<float>(tri, tri + 9), "VEC3", 3)}}, -1, -1)}}, true);
  w.doc["scenes"][0]["extras"] = {{"background-shader", "simple_sky"}};
  write_text(dir.file("sky.gltf"), w.gltf());
  const render::GltfScene g = render::load_gltf(dir.file("sky.gltf"));
  EXPECT_EQ(g.background_shader, "simple_sky");
  // The formula itself: below the horizon lower, at the zenith upper.
  const render::Rgb below = render::simple_sky_colour({1, -0.3, 0}), zenith = render::simple_sky_colour({0, 2, 0});
  EXPECT_NEAR(below.g, 179 / 255.0 * 0.8, 1e-6);
  EXPECT_NEAR(zenith.b, 117 / 255.0, 1e-6);
  const render::Rgb mid = render::simple_sky_colour({1, 1, 0});  // 45 degrees: mix 0.5
  EXPECT_NEAR(mid.r, 0.5 * (143 / 255.0 * 0.8) + 0.5 / 255.0, 1e-6);

  const render::Skydome sky = render::simple_sky_skydome();
  render::Renderer r(g.scene);
  r.set_background({1, 0, 1});
  r.set_skydome(&sky);
  render::Pose pose;
  pose.set_position({3, 2, 1});
  pose.set_rotation(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix());
  auto expect_sky = [&](const Eigen::Vector3d& world_dir, const render::Rgb& got, const std::string& what) {
    const render::Rgb want = render::simple_sky_colour(world_dir);
    EXPECT_NEAR(got.r, want.r, 1 / 255.0) << what;
    EXPECT_NEAR(got.g, want.g, 1 / 255.0) << what;
    EXPECT_NEAR(got.b, want.b, 1 / 255.0) << what;
  };
  // Panoramic and pinhole: every pixel.
  render::PanoramicCamera pano;
  pano.width = 72;
  const render::Image pi = r.render(pano, pose);
  for (int y = 0; y < pano.height(); ++y)
    for (int x = 0; x < pano.width; ++x)
      expect_sky(pose.rotation() * pano.direction(x, y), {pi.at(x, y, 0), pi.at(x, y, 1), pi.at(x, y, 2)},
                 "panoramic " + std::to_string(x) + "," + std::to_string(y));
  render::PinholeCamera pin;
  pin.width = 40, pin.height = 30, pin.vfov_deg = 100;
  render::Pose up = pose;
  up.set_direction({0.05, 1, 0.02});  // near the zenith
  const render::Image ph = r.render(pin, up);
  for (int y = 0; y < pin.height; ++y)
    for (int x = 0; x < pin.width; ++x)
      expect_sky(up.rotation() * pin.direction(x, y), {ph.at(x, y, 0), ph.at(x, y, 1), ph.at(x, y, 2)},
                 "pinhole " + std::to_string(x) + "," + std::to_string(y));
  // A bee eye with narrow cones: below the horizon, at it, above it, near the zenith.
  const std::vector<eye::Direction> dirs = {{0, -60}, {10, -0.5}, {20, 0}, {30, 0.5}, {40, 20}, {50, 45}, {60, 89.5}};
  const render::CompoundEye eye(dirs, 0.01);
  render::Pose level;
  level.set_position({3, 2, 1});
  const std::vector<render::Rgb> c = r.render(eye, render::Sampler(render::SamplerKind::Vogel, 16), level);
  std::size_t k = 0;
  for (int e = 0; e < 2; ++e)
    for (std::size_t i = 0; i < eye.ommatidia(e).size(); ++i, ++k)
      expect_sky(eye.direction(e, i), c[k], "ommatidium " + std::to_string(k));
}

TEST(Gltf, UnsupportedAndMissingContentIsAnExactInputError) {
  TempDir dir;
  const std::string f = dir.file("s.gltf");
  auto error = [&](const std::string& text) {
    write_text(f, text);
    return beeview::test::error_message([&] { render::load_gltf(f); });
  };
  auto triangle = [](GltfWriter& w) {
    const float tri[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    return w.mesh({{"POSITION", w.floats(std::vector<float>(tri, tri + 9), "VEC3", 3)}}, -1, -1);
  };
  {  // A buffer file that is not there.
    GltfWriter w;
    w.node({{"mesh", triangle(w)}}, true);
    EXPECT_EQ(error(w.gltf("missing.bin")), f + ": buffers[0]: cannot read buffer 'missing.bin': no such file next to the glTF file");
  }
  {  // An image file that is not there.
    GltfWriter w;
    const int m = triangle(w);
    w.doc["meshes"][m]["primitives"][0]["material"] = 0;
    w.push("images", {{"uri", "gone.png"}});
    w.push("textures", {{"source", 0}});
    w.push("materials", {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});
    w.node({{"mesh", m}}, true);
    EXPECT_EQ(error(w.gltf()), f + ": images[0]: cannot read image 'gone.png': no such file next to the glTF file");
  }
  {  // Draco compression, required.
    GltfWriter w;
    w.node({{"mesh", triangle(w)}}, true);
    w.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    w.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    EXPECT_EQ(error(w.gltf()), f + ": extensionsRequired[0]: extension 'KHR_draco_mesh_compression' is required by "
                                   "the file but not supported (compressed meshes: write the file without mesh "
                                   "compression)");
  }
  {  // Indices beyond the vertices.
    GltfWriter w;
    const int m = triangle(w);
    w.doc["meshes"][m]["primitives"][0]["indices"] = w.indices({0, 1, 3});
    w.node({{"mesh", m}}, true);
    EXPECT_EQ(error(w.gltf()), f + ": meshes[0].primitives[0].indices: index 3 (element 2) is out of range: the "
                                   "primitive has 3 vertices");
  }
  {  // An accessor reaching past its bufferView.
    GltfWriter w;
    const int m = triangle(w);
    w.doc["accessors"][0]["count"] = 4;
    w.node({{"mesh", m}}, true);
    EXPECT_EQ(error(w.gltf()), f + ": accessors[0]: out of range: 4 elements from byte 0 do not fit bufferViews[0] "
                                   "(36 bytes)");
  }
  {  // Sparse accessors.
    GltfWriter w;
    const int m = triangle(w);
    w.doc["accessors"][0]["sparse"] = {{"count", 1}, {"indices", {{"bufferView", 0}, {"componentType", 5125}}},
                                       {"values", {{"bufferView", 0}}}};
    w.node({{"mesh", m}}, true);
    EXPECT_EQ(error(w.gltf()), f + ": accessors[0]: sparse accessors are not supported (used by "
                                   "meshes[0].primitives[0].attributes.POSITION)");
  }
}

TEST(Gltf, LinesAreSkippedWithAWarningAndStripsBecomeTriangles) {
  TempDir dir;
  GltfWriter w;
  const float pts[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
  const int pos = w.floats(std::vector<float>(pts, pts + 12), "VEC3", 3);
  const int mesh = w.mesh({{"POSITION", pos}}, -1, -1);
  w.doc["meshes"][mesh]["primitives"][0]["mode"] = 5;  // TRIANGLE_STRIP: 2 triangles
  w.doc["meshes"][mesh]["primitives"].push_back({{"attributes", {{"POSITION", pos}}}, {"mode", 1}});
  w.node({{"mesh", mesh}}, true);
  write_text(dir.file("s.gltf"), w.gltf());
  const render::GltfScene g = render::load_gltf(dir.file("s.gltf"));
  EXPECT_EQ(g.scene.triangle_count(), 2u);
  ASSERT_EQ(g.scene.warnings().size(), 1u);
  EXPECT_EQ(g.scene.warnings()[0], dir.file("s.gltf") + ": meshes[0].primitives[1]: mode 1 (points or lines) "
                                                        "skipped: only triangles are rendered");
}

}  // namespace
