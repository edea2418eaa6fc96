// beeview session: where the camera is and where it looks, from the pose
// options (position or a georeferenced place, height above the ground,
// direction, heading, yaw/pitch/roll).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "beeview/geo/georeference.h"
#include "beeview/render/camera.h"
#include "beeview/render/scene.h"
#include "beeview/session/view_options.h"

namespace beeview::session {

// The scene's unit up vector: the georeference's, else +y (georef may be null).
Eigen::Vector3d scene_up(const geo::GeoReference* georef);
// The highest point of the scene's bounding box along the unit vector `up`
// (scene metres).
double highest_along(const render::Scene& scene, const Eigen::Vector3d& up);

// The point above (or below) `position_m` that is `height_m` (>= 0, finite)
// above the ground, measured with a ray down the scene's up axis (the
// georeference's, else +y). Throws InputError (field `field`) when there is
// no ground below.
Eigen::Vector3d above_ground(const render::Scene& scene, const geo::GeoReference* georef,
                             const Eigen::Vector3d& position_m, double height_m, const std::string& field);

// The camera pose. Position: position, at_lla, at_utm or at_radar, else the
// scene's centre (x, z); height: with height_above_ground_m (default
// kDefaultViewHeight_m when no position is given) measured with a downward
// ray. Direction: look_at, else direction, else heading_deg, else -z; then
// yaw, pitch and roll about the camera's own axes. `notes` (optional)
// receives what the user should know: an option that replaced part of
// another (a height above the ground replacing the h of at_lla), a camera far
// outside the scene.
render::Pose make_pose(const ViewOptions& o, const render::Scene& scene, const geo::GeoReference* georef,
                       std::vector<std::string>* notes = nullptr);

// The pose as the user gave it, for log lines: "lat 50.81570, lon 8.87860,
// 5 m above the ground (scene 1.2,250.0,-3.4), heading 135 deg" or the scene
// coordinates for a position.
std::string describe_pose(const ViewOptions& o, const render::Pose& pose, const geo::GeoReference* georef);

}  // namespace beeview::session
