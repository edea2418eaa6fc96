// PLY scenes (Scene::load_ply): each test writes its own small PLY files into
// a fresh temporary folder; what is seen is computed here from the geometry
// and the file's values.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "beeview/core/input_error.h"
#include "beeview/render/image.h"
#include "beeview/render/renderer.h"
#include "scene_util.h"
#include "test_util.h"

using namespace beeview::render;
using beeview::InputError;
using beeview::test::input_error_of;
using beeview::test::intersect;
using beeview::test::TempDir;
using beeview::test::write_text;

namespace {

// The triangle every colour test renders: at z = -2, seen head on.
const Eigen::Vector3d kA(-1, -1, -2), kB(1, -1, -2), kC(0, 1, -2);

// Binary records, little- or big-endian.
struct Bytes {
  bool big = false;
  std::string s;
  template <class T>
  Bytes& put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof v);
    if (big) std::reverse(b, b + sizeof b);
    s.append(b, sizeof b);
    return *this;
  }
};

std::string header(const std::string& format, int vertices, int faces, const std::string& vertex_properties,
                   const std::string& face_properties = "property list uchar int vertex_indices\n",
                   const std::string& comments = "") {
  return "ply\nformat " + format + " 1.0\n" + comments + "element vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\n" + vertex_properties + "element face " +
         std::to_string(faces) + "\n" + face_properties + "end_header\n";
}

// kA, kB, kC with uchar colours, one triangle.
const std::uint8_t kRgb[3][3] = {{200, 17, 3}, {5, 250, 128}, {90, 40, 222}};
const char* const kUcharColours = "property uchar red\nproperty uchar green\nproperty uchar blue\n";

std::string ascii_uchar_triangle() {
  std::string s = header("ascii", 3, 1, kUcharColours);
  const Eigen::Vector3d* p[3] = {&kA, &kB, &kC};
  for (int i = 0; i < 3; ++i)
    s += std::to_string(static_cast<int>(p[i]->x())) + " " + std::to_string(static_cast<int>(p[i]->y())) + " " +
         std::to_string(static_cast<int>(p[i]->z())) + " " + std::to_string(kRgb[i][0]) + " " +
         std::to_string(kRgb[i][1]) + " " + std::to_string(kRgb[i][2]) + "\n";
  return s + "3 0 1 2\n";
}

std::string binary_uchar_triangle(bool big_endian) {
  Bytes b;
  b.big = big_endian;
  const Eigen::Vector3d* p[3] = {&kA, &kB, &kC};
  for (int i = 0; i < 3; ++i)
    b.put(static_cast<float>(p[i]->x()))
        .put(static_cast<float>(p[i]->y()))
        .put(static_cast<float>(p[i]->z()))
        .put(kRgb[i][0])
        .put(kRgb[i][1])
        .put(kRgb[i][2]);
  b.put(std::uint8_t{3}).put(std::int32_t{0}).put(std::int32_t{1}).put(std::int32_t{2});
  return header(big_endian ? "binary_big_endian" : "binary_little_endian", 3, 1, kUcharColours) + b.s;
}

Image pinhole_view(const Scene& scene, PinholeCamera& cam) {
  Renderer r(scene);
  r.set_background({0, 0, 0});
  cam.width = 64, cam.height = 48, cam.vfov_deg = 70;
  return r.render(cam, Pose());
}

// Every pixel centre that sees the triangle (away from its edges: float
// ray-edge ties) shows the barycentric mix of the corner colours, computed in
// double from the pixel's ray.
void expect_barycentric_colours(const Scene& scene, const double rgb[3][3]) {
  PinholeCamera cam;
  const Image img = pinhole_view(scene, cam);
  int checked = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      double t, u, v;
      if (!intersect(Eigen::Vector3d::Zero(), cam.direction(x, y), kA, kB, kC, t, u, v)) continue;
      if (u < 0.02 || v < 0.02 || u + v > 0.98) continue;
      for (int c = 0; c < 3; ++c)
        ASSERT_NEAR(img.at(x, y, c), (1 - u - v) * rgb[0][c] + u * rgb[1][c] + v * rgb[2][c], 2e-5)
            << "pixel " << x << "," << y << " channel " << c;
      ++checked;
    }
  EXPECT_GT(checked, 300);
}

void expect_uchar_colours(const Scene& scene) {
  double rgb[3][3];
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 3; ++c) rgb[i][c] = kRgb[i][c] / 255.0;
  expect_barycentric_colours(scene, rgb);
}

// A 4 x 4 texture of 16 distinct colours, texel (i, j) (column, row from the top).
Image texel_image() {
  Image img(4, 4);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      img.at(i, j, 0) = (40 + 50 * i) / 255.0f;
      img.at(i, j, 1) = (30 + 60 * j) / 255.0f;
      img.at(i, j, 2) = (10 + 13 * i + 29 * j) / 255.0f;
    }
  return img;
}

// A textured triangle (corners a, b, c with uvs ta, tb, tc) seen through the
// pinhole with nearest lookups: every pixel centre on it (away from texel
// and triangle edges) shows exactly the texel its interpolated uv falls in
// (u = 0 left, v = 0 bottom: texture.h).
int expect_texels(const Image& img, const PinholeCamera& cam, const Image& tex, const std::array<Eigen::Vector3d, 3>& p,
                  const std::array<Eigen::Vector2d, 3>& uv) {
  int checked = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      double t, u, v;
      if (!intersect(Eigen::Vector3d::Zero(), cam.direction(x, y), p[0], p[1], p[2], t, u, v)) continue;
      if (u < 0.02 || v < 0.02 || u + v > 0.98) continue;
      const Eigen::Vector2d st = (1 - u - v) * uv[0] + u * uv[1] + v * uv[2];
      const double tx = st.x() * tex.width(), ty = (1 - st.y()) * tex.height();
      if (std::fabs(tx - std::round(tx)) < 0.05 || std::fabs(ty - std::round(ty)) < 0.05) continue;
      const int i = static_cast<int>(std::floor(tx)), j = static_cast<int>(std::floor(ty));
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(img.at(x, y, c), tex.at(i, j, c), 1e-6) << x << "," << y << " channel " << c;
      ++checked;
    }
  return checked;
}

}  // namespace

// uchar colours c give c / 255 at the corners (PLY's colour convention as
// Assimp reads it), interpolated with the hit's barycentrics; the same in
// ASCII, binary little-endian and binary big-endian files.
TEST(Ply, UcharVertexColoursAreInterpolatedInAsciiAndBinaryFiles) {
  TempDir dir;
  write_text(dir.file("ascii.ply"), ascii_uchar_triangle());
  write_text(dir.file("le.ply"), binary_uchar_triangle(false));
  write_text(dir.file("be.ply"), binary_uchar_triangle(true));
  for (const char* name : {"ascii.ply", "le.ply", "be.ply"}) {
    SCOPED_TRACE(name);
    const Scene scene = Scene::load_ply(dir.file(name));
    EXPECT_EQ(scene.triangle_count(), 1u);
    EXPECT_TRUE(scene.warnings().empty());
    expect_uchar_colours(scene);
  }
}

// float colours are taken as they are (0 to 1).
TEST(Ply, FloatVertexColoursAreTakenAsTheyAre) {
  TempDir dir;
  const double rgb[3][3] = {{0.25, 0.5, 0.75}, {0.1, 0.9, 0.3}, {1, 0.05, 0.6}};
  std::string s = header("ascii", 3, 1, "property float red\nproperty float green\nproperty float blue\n");
  s += "-1 -1 -2 0.25 0.5 0.75\n1 -1 -2 0.1 0.9 0.3\n0 1 -2 1 0.05 0.6\n3 0 1 2\n";
  write_text(dir.file("f.ply"), s);
  expect_barycentric_colours(Scene::load_ply(dir.file("f.ply")), rgb);
  // Out of [0, 1]: an error naming the vertex's line and the property.
  std::string bad = s;
  bad.replace(bad.find("0.1 0.9"), 3, "1.5");
  write_text(dir.file("bad.ply"), bad);
  const InputError e = input_error_of([&] { Scene::load_ply(dir.file("bad.ply")); });
  EXPECT_EQ(e.line(), 14);
  EXPECT_EQ(e.field(), "red");
  EXPECT_EQ(e.reason(), "vertex 1 (counting from 0): colour 1.500000 is outside [0, 1]");
}

// A quad (one 4-corner face, triangulated) with per-vertex uvs, the texture
// named by "comment TextureFile": every pixel shows the texel its uv falls in.
// Both uv spellings (texture_u/texture_v and s/t).
TEST(Ply, TexturedPlyShowsTheTexelTheUvsPutThere) {
  TempDir dir;
  const Image tex = texel_image();
  write_image(tex, dir.file("tex.png"));
  const std::array<Eigen::Vector3d, 4> p = {Eigen::Vector3d(-1, -1, -2), {1, -1, -2}, {1, 1, -2}, {-1, 1, -2}};
  // A uv map that is not the identity: u across from 0.1 to 0.9, v from 0.8 down to 0.05.
  const std::array<Eigen::Vector2d, 4> uv = {Eigen::Vector2d(0.1, 0.8), {0.9, 0.8}, {0.9, 0.05}, {0.1, 0.05}};
  for (const char* names : {"texture_u texture_v", "s t"}) {
    SCOPED_TRACE(names);
    const std::string un(names, std::strchr(names, ' ')), vn(std::strchr(names, ' ') + 1);
    std::string s = header("ascii", 4, 1, "property float " + un + "\nproperty float " + vn + "\n",
                           "property list uchar int vertex_indices\n", "comment TextureFile tex.png\n");
    for (int i = 0; i < 4; ++i)
      s += std::to_string(p[i].x()) + " " + std::to_string(p[i].y()) + " " + std::to_string(p[i].z()) + " " +
           std::to_string(uv[i].x()) + " " + std::to_string(uv[i].y()) + "\n";
    s += "4 0 1 2 3\n";
    write_text(dir.file("quad.ply"), s);
    SceneOptions o;
    o.filter = TextureFilter::Nearest;
    const Scene scene = Scene::load_ply(dir.file("quad.ply"), o);
    EXPECT_EQ(scene.triangle_count(), 2u);
    PinholeCamera cam;
    const Image img = pinhole_view(scene, cam);
    // Whichever diagonal the triangulation took, the quad's uv is the same
    // affine map on both halves (the four corners are a parallelogram in uv).
    const int n = expect_texels(img, cam, tex, {p[0], p[1], p[2]}, {uv[0], uv[1], uv[2]}) +
                  expect_texels(img, cam, tex, {p[0], p[2], p[3]}, {uv[0], uv[2], uv[3]});
    EXPECT_GT(n, 600);
  }
}

// Per-face ("wedge") texture coordinates, as Meshlab and Agisoft write them:
// two triangles share an edge whose vertices have different uvs in each
// (a seam of a texture atlas); each triangle shows its own part of the
// texture, in a binary file too.
TEST(Ply, PerFaceTextureCoordinatesKeepEachFacesOwnUvsAtASeam) {
  TempDir dir;
  const Image tex = texel_image();
  write_image(tex, dir.file("atlas.png"));
  const std::array<Eigen::Vector3d, 4> p = {Eigen::Vector3d(-1, -1, -2), {1, -1, -2}, {1, 1, -2}, {-1, 1, -2}};
  // Face 0 (0 1 2) maps into the left half, face 1 (0 2 3) into the right half,
  // turned: vertices 0 and 2 have different uvs in the two faces.
  const std::array<Eigen::Vector2d, 3> uv0 = {Eigen::Vector2d(0.05, 0.05), {0.45, 0.05}, {0.45, 0.95}};
  const std::array<Eigen::Vector2d, 3> uv1 = {Eigen::Vector2d(0.95, 0.95), {0.55, 0.05}, {0.95, 0.05}};
  const std::string faces = "property list uchar int vertex_indices\nproperty list uchar float texcoord\n";
  const std::string comment = "comment TextureFile atlas.png\n";
  std::string ascii = header("ascii", 4, 2, "", faces, comment);
  for (const auto& q : p) ascii += std::to_string(q.x()) + " " + std::to_string(q.y()) + " " + std::to_string(q.z()) + "\n";
  auto uvs = [](const std::array<Eigen::Vector2d, 3>& t) {
    std::string s = "6";
    for (const auto& c : t) s += " " + std::to_string(c.x()) + " " + std::to_string(c.y());
    return s;
  };
  ascii += "3 0 1 2 " + uvs(uv0) + "\n3 0 2 3 " + uvs(uv1) + "\n";
  write_text(dir.file("ascii.ply"), ascii);
  Bytes b;
  for (const auto& q : p) b.put(static_cast<float>(q.x())).put(static_cast<float>(q.y())).put(static_cast<float>(q.z()));
  const std::array<std::array<std::int32_t, 3>, 2> tri = {{{0, 1, 2}, {0, 2, 3}}};
  for (int f = 0; f < 2; ++f) {
    b.put(std::uint8_t{3});
    for (std::int32_t v : tri[f]) b.put(v);
    b.put(std::uint8_t{6});
    for (const auto& c : f == 0 ? uv0 : uv1) b.put(static_cast<float>(c.x())).put(static_cast<float>(c.y()));
  }
  write_text(dir.file("binary.ply"), header("binary_little_endian", 4, 2, "", faces, comment) + b.s);
  for (const char* name : {"ascii.ply", "binary.ply"}) {
    SCOPED_TRACE(name);
    SceneOptions o;
    o.filter = TextureFilter::Nearest;
    const Scene scene = Scene::load_ply(dir.file(name), o);
    PinholeCamera cam;
    const Image img = pinhole_view(scene, cam);
    EXPECT_GT(expect_texels(img, cam, tex, {p[0], p[1], p[2]}, uv0), 300);
    EXPECT_GT(expect_texels(img, cam, tex, {p[0], p[2], p[3]}, uv1), 300);
  }
}

// --axes as for OBJ files: z-up maps (x, y, z) to (x, z, -y), left-handed to (x, y, -z).
TEST(Ply, AxisConventionsMapThePointsAsForObjFiles) {
  TempDir dir;
  write_text(dir.file("t.ply"), header("ascii", 3, 1, "") + "1 2 3\n4 5 6\n7 8 10\n3 0 1 2\n");
  const std::pair<AxisConvention, std::array<double, 6>> cases[] = {
      {AxisConvention::YUpRightHanded, {1, 2, 3, 7, 8, 10}},
      {AxisConvention::ZUpRightHanded, {1, 3, -8, 7, 10, -2}},
      {AxisConvention::YUpLeftHanded, {1, 2, -10, 7, 8, -3}}};
  for (const auto& [axes, box] : cases) {
    SceneOptions o;
    o.axes = axes;
    const Scene s = Scene::load_ply(dir.file("t.ply"), o);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(s.bounds_min()[k], box[k]) << static_cast<int>(axes) << " axis " << k;
      EXPECT_EQ(s.bounds_max()[k], box[3 + k]) << static_cast<int>(axes) << " axis " << k;
    }
  }
}

// A face index beyond the vertex list: Assimp keeps it without a word; the
// error names the file, the face (PLY counts from 0), the corner and, in
// ASCII files, the line.
TEST(Ply, OutOfRangeIndexNamesTheFileAndTheFace) {
  TempDir dir;
  const std::string path = dir.file("quad.ply");
  write_text(path, header("ascii", 4, 2, "") + "0 0 -2\n1 0 -2\n1 1 -2\n0 1 -2\n3 0 1 2\n3 0 2 7\n");
  InputError e = input_error_of([&] { Scene::load_ply(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.line(), 15);
  EXPECT_EQ(e.field(), "vertex_indices");
  EXPECT_EQ(e.reason(), "face 1 (counting from 0), corner 2 (also from 0): vertex 7 does not exist: the file has 4 vertices (0 to 3)");
  // Negative indices too, and in a binary file (no lines there).
  Bytes b;
  for (int i = 0; i < 3; ++i) b.put(float(i)).put(0.0f).put(-2.0f);
  b.put(std::uint8_t{3}).put(std::int32_t{0}).put(std::int32_t{-1}).put(std::int32_t{2});
  write_text(path, header("binary_little_endian", 3, 1, "") + b.s);
  e = input_error_of([&] { Scene::load_ply(path); });
  EXPECT_EQ(e.what(), path + ": vertex_indices: face 0 (counting from 0), corner 1 (also from 0): vertex -1 does not exist: the "
                             "file has 3 vertices (0 to 2)");
}

// A binary file cut anywhere in its records: Assimp reads on past the end
// (the missing bytes become vertices and indices); beeview names the file
// and the record where it ends.
TEST(Ply, TruncatedBinaryFileIsAnErrorNamingTheFile) {
  TempDir dir;
  const std::string path = dir.file("cut.ply");
  const std::string full = binary_uchar_triangle(false);
  const std::size_t body = full.find("end_header\n") + 11;
  for (std::size_t n = body; n < full.size(); ++n) {
    write_text(path, full.substr(0, n));
    const InputError e = input_error_of([&] { Scene::load_ply(path); });
    EXPECT_EQ(e.file(), path) << n;
    EXPECT_NE(e.reason().find("the file is truncated"), std::string::npos) << n << ": " << e.what();
  }
  write_text(path, full.substr(0, full.size() - 4));  // the last index missing
  EXPECT_EQ(input_error_of([&] { Scene::load_ply(path); }).what(),
            path + ": face: the file is truncated: it ends inside face 0 (counting from 0) of the 1 face records the "
                   "header declares");
  write_text(path, full.substr(0, body + 15));  // inside the vertices (15 bytes each)
  EXPECT_EQ(input_error_of([&] { Scene::load_ply(path); }).what(),
            path + ": vertex: the file is truncated: it ends after 1 of the 3 vertex records the header declares");
}

// An ASCII file with fewer records than its header says: Assimp repeats the
// last one; beeview names the line where the file ends.
TEST(Ply, AsciiFileWithFewerRecordsThanDeclaredIsAnError) {
  TempDir dir;
  const std::string path = dir.file("short.ply");
  write_text(path, header("ascii", 3, 2, "") + "0 0 -2\n1 0 -2\n0 1 -2\n3 0 1 2\n");
  EXPECT_EQ(input_error_of([&] { Scene::load_ply(path); }).what(),
            path + ":13: face: the file is truncated: it ends after 1 of the 2 face records the header declares");
}

// Bad values and headers: each an InputError with the file, line and field.
TEST(Ply, MalformedFilesNameFileLineAndField) {
  TempDir dir;
  const std::string path = dir.file("bad.ply");
  struct Case {
    std::string text, message;
  };
  const std::string tri = "3 0 1 2\n";
  const Case cases[] = {
      {header("ascii", 3, 1, "") + "0 0 nan\n1 0 0\n0 1 0\n" + tri,
       ":10: z: vertex 0 (counting from 0): 'nan' is not a finite number"},
      {header("ascii", 3, 1, "") + "0 0 0\n1 abc 0\n0 1 0\n" + tri, ":11: y: vertex 1 (counting from 0): 'abc' is not a number"},
      {header("ascii", 3, 1, "") + "0 0 0\n1 0 1e39\n0 1 0\n" + tri,
       ":11: z: vertex 1 (counting from 0): 1e39 is beyond the float range (PLY values are read as floats)"},
      {header("ascii", 3, 1, "") + "0 0 0\n1 0 0 5\n0 1 0\n" + tri,
       ":11: vertex: vertex 1 (counting from 0): 1 values after the last property (one record per line)"},
      {header("ascii", 3, 1, "") + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n",
       ":13: vertex_indices: face 0 (counting from 0): the list has 3 items, the line only 2"},
      {header("ascii", 3, 1, "") + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
       ":13: vertex_indices: face 0 (counting from 0): a face needs at least 3 corners, got 2"},
      {header("ascii", 3, 0, "") + "0 0 0\n1 0 0\n0 1 0\n", ": face: no faces: the scene has no triangles to render"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 "
       "0\n1 0 0\n0 1 0\n",
       ": face: no faces: the scene has no triangles to render"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n",
       ":3: vertex: the vertex element has no property 'z'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty quux x\n", ":4: property: unknown type 'quux'"},
      {"ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\nelement vertex 3\nproperty float "
       "x\nproperty float y\nproperty float z\nend_header\n3 0 1 2\n0 0 0\n1 0 0\n0 1 0\n",
       ":3: face: the face element comes before the vertex element"},
      {"ply\nformat text 1.0\n", ":2: format: unknown format 'text' (ascii, binary_little_endian or binary_big_endian)"},
      {"solid obj\n", ":1: not a PLY file: the first line is not 'ply'"},
      {"ply\nformat ascii 1.0\nelement vertex 3\n", ":3: the header has no end_header line"},
      {header("ascii", 3, 1, "", "property list uchar int vertex_indices\n", "comment TextureFile a.png\ncomment TextureFile b.png\n"),
       ":4: TextureFile: a second texture (the first is on line 3): beeview reads PLY files with one texture"},
  };
  for (const Case& c : cases) {
    write_text(path, c.text);
    EXPECT_EQ(input_error_of([&] { Scene::load_ply(path); }).what(), path + c.message) << c.text;
  }
  // Binary NaN coordinates (no lines in a binary file).
  Bytes b;
  b.put(0.0f).put(0.0f).put(std::numeric_limits<float>::quiet_NaN());
  for (int i = 1; i < 3; ++i) b.put(float(i)).put(0.0f).put(0.0f);
  b.put(std::uint8_t{3}).put(std::int32_t{0}).put(std::int32_t{1}).put(std::int32_t{2});
  write_text(path, header("binary_little_endian", 3, 1, "") + b.s);
  EXPECT_EQ(input_error_of([&] { Scene::load_ply(path); }).what(),
            path + ": z: vertex 0 (counting from 0): the coordinate is not finite");
  EXPECT_EQ(input_error_of([&] { Scene::load_ply(dir.file("none.ply")); }).what(),
            dir.file("none.ply") + ": no such scene file");
}

// The texture a TextureFile comment names must exist (relative to the PLY);
// the error names the comment's line.
TEST(Ply, MissingTextureFileNamesTheCommentsLine) {
  TempDir dir;
  const std::string path = dir.file("t.ply");
  write_text(path, header("ascii", 3, 1, "property float s\nproperty float t\n", "property list uchar int vertex_indices\n",
                          "comment made by a test\ncomment TextureFile missing.png\n") +
                       "0 0 -2 0 0\n1 0 -2 1 0\n0 1 -2 0 1\n3 0 1 2\n");
  EXPECT_EQ(input_error_of([&] { Scene::load_ply(path); }).what(),
            path + ":4: TextureFile: no such texture file 'missing.png' (looked in " + dir.path() + ")");
}

// Coordinates far from the origin are read as floats (Assimp): the scene says
// how coarse they are.
TEST(Ply, FarCoordinatesWarnOfSinglePrecision) {
  TempDir dir;
  write_text(dir.file("utm.ply"), header("ascii", 3, 1, "") + "500000 5400000 0\n500001 5400000 0\n500000 5400001 0\n3 0 1 2\n");
  const Scene s = Scene::load_ply(dir.file("utm.ply"));
  ASSERT_EQ(s.warnings().size(), 1u);
  EXPECT_EQ(s.warnings()[0], dir.file("utm.ply") + ": coordinates up to 5400001 m are read as floats, 0.5 m apart "
                                                   "there: shift the mesh nearer to its origin for finer positions");
}
