// beeview render with glTF scenes and their cameras (docs/gltf.md), as a user runs it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "cli_util.h"
#include "gltf_writer.h"
#include "test_util.h"

namespace {

using beeview::test::CliRun;
using beeview::test::files_in;
using beeview::test::GltfWriter;
using beeview::test::png_size;
using beeview::test::read_text;
using beeview::test::run_cli;
using beeview::test::TempDir;
using beeview::test::write_text;

// A ground quad, a compound-eye camera, a panoramic camera and simple_sky, as a GLB.
void write_scene(const TempDir& dir) {
  GltfWriter w;
  const std::vector<float> pos = {-20, 0, -20, 20, 0, -20, 20, 0, 20, -20, 0, 20};
  const int mat = w.push("materials", {{"pbrMetallicRoughness", {{"baseColorFactor", {0.2, 0.6, 0.1, 1}}}}});
  w.node({{"mesh", w.mesh({{"POSITION", w.floats(pos, "VEC3", 3)}}, w.indices({0, 1, 2, 0, 2, 3}), mat)}}, true);
  w.push("cameras", {{"name", "bee"}, {"type", "perspective"}, {"perspective", {{"yfov", 1}, {"znear", 0.01}}},
                     {"extras", {{"compound-eye", "true"}, {"compound-structure", "bee.eye"},
                                 {"compound-projection", "spherical_orientationwise"}}}});
  w.push("cameras", {{"name", "all round"}, {"type", "perspective"}, {"perspective", {{"yfov", 1}, {"znear", 0.01}}},
                     {"extras", {{"panoramic", "true"}}}});
  w.node({{"camera", 0}, {"translation", {0, 1, 0}}}, true);
  w.node({{"camera", 1}, {"translation", {0, 1, 0}}}, true);
  w.doc["scenes"][0]["extras"] = {{"background-shader", "simple_sky"}};
  write_text(dir.file("scene.glb"), w.glb());
  std::string eye;
  for (int i = 0; i < 40; ++i) {
    const double a = (i % 20) * 0.15 - 1.5, e = (i % 5) * 0.2 - 0.4, side = i < 20 ? -1 : 1;
    char buf[200];
    std::snprintf(buf, sizeof buf, "%g 0 0 %g %g %g 0.05 0\n", side * 0.001, side * std::fabs(std::sin(a)) * std::cos(e),
                  std::sin(e), std::cos(a) * std::cos(e));
    eye += buf;
  }
  write_text(dir.file("bee.eye"), eye);
}

TEST(CliGltf, CompoundEyeCameraRendersTheBeeViewAndItsAgentRecords) {
  TempDir dir;
  write_scene(dir);
  const CliRun r = run_cli("render --scene scene.glb --gltf-camera bee --samples 4 -o bee.png --agent a.csv", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("compound-projection 'spherical_orientationwise': beeview draws the eye in its own panels "
                       "layout"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("bee camera at glTF camera 'bee' (scene 0,1,0)"), std::string::npos) << r.err;
  const std::string csv = read_text(dir.file("a.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 41);  // header + 40 ommatidia
}

TEST(CliGltf, PanoramicCameraWithSimpleSky) {
  TempDir dir;
  write_scene(dir);
  const CliRun r = run_cli("render --scene scene.glb --gltf-camera 'all round' --width 64 -o p.png", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(png_size(read_text(dir.file("p.png"))), std::make_pair(64, 32));
}

TEST(CliGltf, PoseOptionsAndOtherCamerasWithGltfCameraAreErrorsThatWriteNothing) {
  TempDir dir;
  write_scene(dir);
  const auto before = files_in(dir.path());
  for (const char* args : {"--gltf-camera bee --position 0,1,0", "--gltf-camera bee --camera pinhole",
                           "--gltf-camera 'all round' --ommatidium-px 3", "--gltf-camera nobody"}) {
    const CliRun r = run_cli(std::string("render --scene scene.glb ") + args + " -o out.png", dir.path());
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(files_in(dir.path()), before) << args;
  }
  const CliRun r = run_cli("render --scene scene.glb --gltf-camera nobody -o out.png", dir.path());
  EXPECT_NE(r.err.find("--gltf-camera: 'nobody' is not in scene.glb; the file's cameras: bee, all round"),
            std::string::npos)
      << r.err;
}

}  // namespace
