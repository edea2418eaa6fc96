// Viewing directions of ommatidia in the camera frame.
//
// Camera frame (right-handed): +x to the camera's right, +y up, -z forward.
// An ommatidium at azimuth a (degrees, positive to the right, i.e. towards the
// right eye's lateral side) and elevation e (degrees, positive up) looks along
//   d = (cos e sin a, sin e, -cos e cos a),  |d| = 1.
// The left eye is the mirror image of the right eye: a -> -a.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace beeview::render {

// Unit viewing direction of (azimuth_deg, elevation_deg) in the camera frame.
// Any finite angles are accepted (periodic); non-finite input gives NaN components.
Eigen::Vector3d direction_from_angles(double azimuth_deg, double elevation_deg);

// Great-circle angle (radians, [0, pi]) between two non-zero vectors.
double angle_between_rad(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

// Inverse of direction_from_angles for a non-zero d: azimuth in (-180, 180],
// elevation in [-90, 90] (degrees). At the poles the azimuth is 0.
void angles_from_direction(const Eigen::Vector3d& d, double& azimuth_deg, double& elevation_deg);

}  // namespace beeview::render
