// Camera pose and the pinhole and panoramic cameras.
//
// World: right-handed, +y up (metres). Camera frame: +x right, +y up, -z
// forward (the viewing direction). A Pose is a position and a rotation whose
// columns are the camera's right, up and backward axes in world coordinates,
// so any orientation (also straight up or down) is representable: there is
// no gimbal lock.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace beeview::render {

// Largest coordinate (metres, any axis) of a camera or ray origin: far beyond
// any geographic scene (ECEF and UTM coordinates are below 1e7 m), and well
// inside the float range Embree accepts for ray origins (about 1.8e18).
constexpr double kMaxCoordinate_m = 1e9;

// v / |v| for any finite non-zero v, also when |v|² overflows or underflows
// (components up to 1.8e308 or down to subnormals). Zero for a zero v.
Eigen::Vector3d unit_vector(const Eigen::Vector3d& v);

class Pose {
 public:
  Pose() = default;  // at the origin, looking along -z, up +y

  const Eigen::Vector3d& position() const { return position_; }
  const Eigen::Matrix3d& rotation() const { return rotation_; }  // camera -> world
  Eigen::Vector3d forward() const { return -rotation_.col(2); }
  Eigen::Vector3d right() const { return rotation_.col(0); }
  Eigen::Vector3d up() const { return rotation_.col(1); }

  // Throws beeview::InputError on non-finite input or a coordinate beyond
  // kMaxCoordinate_m.
  void set_position(const Eigen::Vector3d& position_m);
  // Looks along `direction` (any non-zero length) with `up` as the up hint.
  // When direction is (anti)parallel to the hint, the current up vector (then
  // the world -z / +x axes) is used as the hint, so straight up/down works.
  // Throws InputError for a zero or non-finite direction.
  void set_direction(const Eigen::Vector3d& direction, const Eigen::Vector3d& up = Eigen::Vector3d::UnitY());
  // Looks at a world point; the target must differ from the position.
  void look_at(const Eigen::Vector3d& target_m, const Eigen::Vector3d& up = Eigen::Vector3d::UnitY());
  // Rotations about the camera's own axes (degrees, right-hand rule):
  // yaw about up (positive turns left), pitch about right (positive looks up),
  // roll about forward (positive rolls clockwise as seen by the camera,
  // i.e. the right side goes down).
  void yaw(double degrees);
  void pitch(double degrees);
  void roll(double degrees);
  // Sets the rotation directly (columns right, up, backward); must be a rotation.
  void set_rotation(const Eigen::Matrix3d& camera_to_world);

 private:
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();
};

// Pinhole camera: width x height pixels, rays through pixel centres.
struct PinholeCamera {
  int width = 500, height = 400;
  double hfov_deg = 0;  // horizontal field of view; if 0, vfov_deg is used
  double vfov_deg = 50;
  // Throws InputError for sizes < 1 or fields of view outside (0, 180).
  void validate() const;
  // tan of half the horizontal / vertical field of view.
  double tan_half_h() const;
  double tan_half_v() const;
  // Unit ray direction of pixel (x, y) (x right, y down) in the camera frame.
  Eigen::Vector3d direction(int x, int y) const;
};

// Panoramic (equirectangular) camera: column 0 is the left edge (azimuth
// -hfov/2), row 0 the top (elevation +vfov/2), pixel centres at half steps;
// positive azimuth to the camera's right. height = round(width vfov / hfov).
struct PanoramicCamera {
  int width = 1000;
  double hfov_deg = 360, vfov_deg = 180;
  void validate() const;  // width >= 1, hfov in (0, 360], vfov in (0, 180]
  int height() const;
  double azimuth_deg(int x) const;
  double elevation_deg(int y) const;
  Eigen::Vector3d direction(int x, int y) const;  // camera frame, unit
};

}  // namespace beeview::render
