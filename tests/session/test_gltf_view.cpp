// glTF cameras as views (session/gltf_view.h): the perspective camera's pinhole
// view, the errors for a camera the file does not have and an .eye file that
// does not resolve, and the options --gltf-camera excludes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "beeview/core/angles.h"
#include "beeview/core/input_error.h"
#include "beeview/render/renderer.h"
#include "beeview/session/gltf_view.h"
#include "beeview/session/view_setup.h"
#include "gltf_writer.h"
#include "test_util.h"

namespace {

using namespace beeview;
using beeview::test::GltfWriter;
using beeview::test::TempDir;
using beeview::test::write_text;

using beeview::kPi;

// A white quad whose left edge is at x = 0.3 in the frame of a camera at
// (1, 2, 3) turned 30 degrees about +y; the quad is 5 m in front of it.
std::string edge_scene(GltfWriter& w, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position) {
  std::vector<float> pos;
  for (const auto& c : {Eigen::Vector3d(0.3, -3, -5), Eigen::Vector3d(4, -3, -5), Eigen::Vector3d(4, 3, -5),
                        Eigen::Vector3d(0.3, 3, -5)}) {
    const Eigen::Vector3d p = position + rotation * c;
    pos.insert(pos.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
  }
  w.node({{"mesh", w.mesh({{"POSITION", w.floats(pos, "VEC3", 3)}}, w.indices({0, 1, 2, 0, 2, 3}), -1)}}, true);
  const Eigen::Quaterniond q(rotation);
  w.push("cameras", {{"name", "front"}, {"type", "perspective"},
                     {"perspective", {{"yfov", 40 * kPi / 180}, {"aspectRatio", 1.5}, {"znear", 0.01}}}});
  w.push("cameras", {{"name", "bee"}, {"type", "perspective"}, {"perspective", {{"yfov", 1}, {"znear", 0.01}}},
                     {"extras", {{"compound-eye", true}, {"compound-structure", "none.eye"}}}});
  w.node({{"camera", 0}, {"translation", {position.x(), position.y(), position.z()}},
          {"rotation", {q.x(), q.y(), q.z(), q.w()}}},
         true);
  w.node({{"camera", 1}}, true);
  return w.gltf();
}

TEST(GltfView, PerspectiveCameraIsAPinholeViewWithItsYfovAndAspect) {
  TempDir dir;
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(30 * kPi / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d at(1, 2, 3);
  GltfWriter w;
  write_text(dir.file("s.gltf"), edge_scene(w, rot, at));
  session::ViewOptions o;
  o.scene = dir.file("s.gltf");
  o.gltf_camera = "front";
  const session::LoadedScene scene = session::load_scene(o);
  const session::GltfView v = session::make_gltf_view(o, scene, 120, 0);
  ASSERT_EQ(v.kind, session::GltfView::Kind::Pinhole);
  EXPECT_EQ(v.pinhole.width, 120);
  EXPECT_EQ(v.pinhole.height, 80);  // 120 / 1.5
  EXPECT_NEAR(v.pinhole.vfov_deg, 40, 1e-9);
  EXPECT_NEAR((v.pose.position() - at).norm(), 0, 1e-12);
  render::Renderer r(*scene.scene);
  r.set_background({0, 0, 0});
  const render::Image img = r.render(v.pinhole, v.pose);
  // The columns whose centre's ray passes right of x = 0.3 at 5 m: tan(half
  // hfov) = tan(20 deg) x 120 / 80.
  const double tan_h = std::tan(20 * kPi / 180) * 1.5;
  int first = -1;
  for (int i = 0; i < 120 && first < 0; ++i)
    if ((2 * (i + 0.5) / 120 - 1) * tan_h * 5 > 0.3) first = i;
  ASSERT_GT(first, 60);
  for (int i = 0; i < 120; ++i) EXPECT_EQ(img.at(i, 40, 0) > 0.5f, i >= first) << "column " << i;
}

TEST(GltfView, UnknownCameraAndUnresolvableEyeFileAreExactErrors) {
  TempDir dir;
  GltfWriter w;
  write_text(dir.file("s.gltf"), edge_scene(w, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()));
  session::ViewOptions o;
  o.scene = dir.file("s.gltf");
  o.gltf_camera = "side";
  const session::LoadedScene scene = session::load_scene(o);
  EXPECT_EQ(beeview::test::error_message([&] { session::make_gltf_view(o, scene, 0, 0); }),
            "--gltf-camera: 'side' is not in " + dir.file("s.gltf") + "; the file's cameras: front, bee");
  o.gltf_camera = "bee";
  EXPECT_EQ(beeview::test::error_message([&] { session::make_gltf_view(o, scene, 0, 0); }),
            dir.file("s.gltf") + ": cameras[1].extras.compound-structure: no such .eye file 'none.eye' (looked for " +
                dir.file("none.eye") + ")");
  o.position = {0, 0, 1};
  EXPECT_EQ(beeview::test::error_message([&] { session::check_view_options(o, nullptr); }),
            "--position: the view of --gltf-camera comes from the file's camera (its node's pose, its eye): give "
            "--position or --gltf-camera, not both");
}

}  // namespace
