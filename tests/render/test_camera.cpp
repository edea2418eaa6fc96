// Camera pose and the pinhole / panoramic ray directions.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "beeview/core/input_error.h"
#include "beeview/render/camera.h"
#include "beeview/render/directions.h"

using namespace beeview::render;

namespace {
constexpr double kDeg = M_PI / 180;

void expect_rotation(const Pose& p) {
  const Eigen::Matrix3d& r = p.rotation();
  ASSERT_TRUE(r.allFinite());
  EXPECT_TRUE((r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
}

// Random proper rotations (uniform quaternions), deterministic.
std::vector<Eigen::Matrix3d> random_rotations(int n) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  std::vector<Eigen::Matrix3d> out;
  for (int i = 0; i < n; ++i) out.push_back(Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix());
  return out;
}
}  // namespace

TEST(Pose, DefaultLooksDownMinusZWithYUp) {
  const Pose p;
  EXPECT_EQ(p.forward(), Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(p.up(), Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(p.right(), Eigen::Vector3d(1, 0, 0));
}

TEST(Pose, LookingStraightDownAndUpWorks) {
  Pose p;
  p.set_position({1, 10, 2});
  p.look_at({1, 0, 2});
  expect_rotation(p);
  EXPECT_LT((p.forward() - Eigen::Vector3d(0, -1, 0)).norm(), 1e-15);
  // The previous up (+y) is parallel, so the previous camera up... falls back to
  // the current up vector of the pose (+y) -> parallel -> world -z: top of the
  // image points north.
  EXPECT_LT((p.up() - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  p.set_direction({0, 1, 0});
  expect_rotation(p);
  EXPECT_LT((p.forward() - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);
  // Rolling while looking straight up keeps the viewing direction.
  p.roll(30);
  expect_rotation(p);
  EXPECT_LT((p.forward() - Eigen::Vector3d(0, 1, 0)).norm(), 1e-12);
}

TEST(Pose, RotationsAreAboutTheCamerasOwnAxes) {
  Pose p;
  p.pitch(90);  // look up
  EXPECT_LT((p.forward() - Eigen::Vector3d(0, 1, 0)).norm(), 1e-12);
  EXPECT_LT((p.up() - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  p.yaw(90);  // about the camera's up (+z now): forward turns to the left (-x)
  EXPECT_LT((p.forward() - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);
  expect_rotation(p);

  Pose q;
  q.yaw(-90);  // turn right: look along +x
  EXPECT_LT((q.forward() - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
  q.pitch(30);  // about the camera's right (now +z... i.e. -(-z)): looks up 30 degrees
  EXPECT_NEAR(q.forward().y(), std::sin(30 * kDeg), 1e-12);
  q.roll(90);  // right side goes down: right becomes -up of before
  EXPECT_NEAR(q.right().y(), -std::cos(30 * kDeg), 1e-12);
  expect_rotation(q);
}

TEST(Pose, BadInputIsRejected) {
  Pose p;
  p.set_position({1, 2, 3});
  EXPECT_THROW(p.look_at({1, 2, 3}), beeview::InputError);
  EXPECT_THROW(p.set_direction({0, 0, 0}), beeview::InputError);
  EXPECT_THROW(p.set_position({NAN, 0, 0}), beeview::InputError);
  EXPECT_THROW(p.yaw(INFINITY), beeview::InputError);
  EXPECT_EQ(p.position(), Eigen::Vector3d(1, 2, 3));
}

// Panoramic pixel (x, y) looks at azimuth -hfov/2 + (x + 1/2) dh to the right
// and elevation vfov/2 - (y + 1/2) dv up, relative to the camera, for any
// orientation (the thesis applied the rotation twice, thesis §5.1.2, Camera; docs/clean-vs-thesis.md).
TEST(PanoramicCamera, DirectionsFollowTheCameraForAnyOrientation) {
  PanoramicCamera cam;
  cam.width = 72;
  cam.hfov_deg = 300;
  cam.vfov_deg = 150;
  ASSERT_EQ(cam.height(), 36);
  for (const auto& r : random_rotations(20)) {
    Pose pose;
    pose.set_rotation(r);
    for (int y = 0; y < cam.height(); y += 5)
      for (int x = 0; x < cam.width; x += 7) {
        const double az = (-150 + (x + 0.5) * 300.0 / 72) * kDeg, el = (75 - (y + 0.5) * 150.0 / 36) * kDeg;
        const Eigen::Vector3d d = pose.rotation() * cam.direction(x, y);
        EXPECT_NEAR(d.dot(pose.forward()), std::cos(el) * std::cos(az), 1e-12);
        EXPECT_NEAR(d.dot(pose.right()), std::cos(el) * std::sin(az), 1e-12);
        EXPECT_NEAR(d.dot(pose.up()), std::sin(el), 1e-12);
      }
  }
  EXPECT_NEAR(cam.azimuth_deg(0), -150 + 300.0 / 72 / 2, 1e-12);  // column 0: left edge + half a step
  EXPECT_NEAR(cam.elevation_deg(0), 75 - 150.0 / 36 / 2, 1e-12);  // row 0: top
}

TEST(PinholeCamera, RaysPassThroughPixelCentres) {
  PinholeCamera cam;
  cam.width = 101;
  cam.height = 51;
  cam.hfov_deg = 90;
  const Eigen::Vector3d c = cam.direction(50, 25);
  EXPECT_LT((c - Eigen::Vector3d(0, 0, -1)).norm(), 1e-15);
  // The left edge of pixel 0 is at 45 degrees: its centre half a pixel inside.
  const Eigen::Vector3d l = cam.direction(0, 25);
  EXPECT_NEAR(-l.x() / -l.z(), 1.0 - 1.0 / 101, 1e-12);
  const Eigen::Vector3d t = cam.direction(50, 0);  // top row looks up
  EXPECT_NEAR(t.y() / -t.z(), (51.0 / 101) * (1.0 - 1.0 / 51), 1e-12);
  PinholeCamera bad;
  bad.width = 0;
  EXPECT_THROW(bad.validate(), beeview::InputError);
  bad.width = 10;
  bad.vfov_deg = 180;
  EXPECT_THROW(bad.validate(), beeview::InputError);
}
