#include "beeview/session/pose.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "beeview/core/angles.h"
#include "beeview/core/input_error.h"

namespace beeview::session {

Eigen::Vector3d scene_up(const geo::GeoReference* georef) {
  return georef ? georef->up() : Eigen::Vector3d(0, 1, 0);
}

double highest_along(const render::Scene& scene, const Eigen::Vector3d& up) {
  const Eigen::Vector3d lo = scene.bounds_min(), hi = scene.bounds_max();
  double top = -std::numeric_limits<double>::infinity();
  for (int c = 0; c < 8; ++c)
    top = std::max(top, Eigen::Vector3d(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(), c & 4 ? hi.z() : lo.z()).dot(up));
  return top;
}

Eigen::Vector3d above_ground(const render::Scene& scene, const geo::GeoReference* georef,
                             const Eigen::Vector3d& p, double height_m, const std::string& field) {
  if (!std::isfinite(height_m) || height_m < 0) throw InputError("", 0, field, "must be a finite height >= 0 m");
  // A ray down the scene's up axis (from the georeference; default +y).
  const Eigen::Vector3d up = scene_up(georef);
  const Eigen::Vector3d above = p - p.dot(up) * up + (highest_along(scene, up) + 10) * up;
  const auto d = scene.distance(above, -up);
  if (!d && field.rfind("--", 0) == 0)
    throw OptionError(field, "no ground below the camera position (a hole or the edge of the scene: give --position "
                             "x,y,z, or --at-crs/--at-lla on a georeferenced scene, where there is ground)");
  if (!d) throw InputError("", 0, field, "no ground below the camera position");
  return above - (*d - height_m) * up;
}

render::Pose make_pose(const ViewOptions& o, const render::Scene& scene, const geo::GeoReference* georef,
                       std::vector<std::string>* notes) {
  check_view_options(o, georef);  // also names the option when no georeference is there
  auto note = [&](const std::string& text) {
    if (notes) notes->push_back(text);
  };
  render::Pose pose;
  Eigen::Vector3d p;
  const bool hag_given = o.height_above_ground_m.has_value();
  std::optional<double> hag = o.height_above_ground_m;  // the height above the ground to place the camera at
  char buf[200];
  auto replaced = [&](const char* option, double h_m) {
    std::snprintf(buf, sizeof buf, "--height-above-ground %g replaces the height %g m of %s", *hag, h_m, option);
    note(buf);
  };
  if (!o.position.empty()) {
    p = vec3(o.position, "--position");
    if (hag_given) {
      std::snprintf(buf, sizeof buf, "--height-above-ground %g replaces the height of --position (%g along the up axis)",
                    *hag, p.dot(scene_up(georef)));
      note(buf);
    }
  } else if (!o.at_lla.empty()) {
    const Eigen::Vector3d v = vec3(o.at_lla, "--at-lla");
    p = georef->scene_from_lla({v.x(), v.y(), v.z()});
    if (hag_given) replaced("--at-lla", v.z());
  } else if (o.at_utm) {
    double h = 0;
    const geo::UtmPosition u = parse_at_utm(*o.at_utm, h);
    p = georef->scene_from_lla(geo::lla_from_utm(u, h));
    if (hag_given) replaced("--at-utm", h);
  } else if (o.at_crs) {
    bool has_h = false;
    const geo::LatLonHeight lla = parse_at_crs(*o.at_crs, has_h);
    p = georef->scene_from_lla(lla);
    // Outside the scene (the DEM's extent, or a nodata hole): no ground on the vertical through it.
    const Eigen::Vector3d up = scene_up(georef);
    const Eigen::Vector3d above = p - p.dot(up) * up + (highest_along(scene, up) + 10) * up;
    if (!scene.distance(above, -up))
      throw OptionError("--at-crs", "the point " + o.at_crs->substr(o.at_crs->find(',') + 1) +
                                        " has no ground on its vertical (outside the scene, or over a hole in it)");
    if (!has_h && !hag_given) hag = kDefaultViewHeight_m;  // no height given: above the ground
    if (has_h && hag_given) replaced("--at-crs", lla.height_m);
  } else if (!o.at_radar.empty()) {
    p = georef->scene_from_radar(o.at_radar[0], o.at_radar[1], o.at_radar.size() > 2 ? o.at_radar[2] : 0);
    if (o.at_radar.size() == 2 && !hag_given) hag = kDefaultViewHeight_m;  // no height given: above the ground
    if (o.at_radar.size() > 2 && hag_given) replaced("--at-radar", o.at_radar[2]);
  } else {
    const Eigen::Vector3d c = (scene.bounds_min() + scene.bounds_max()) / 2;
    // The demo world and a DEM have their origin at their centre.
    p = {o.scene ? c.x() : 0.0, c.y(), o.scene ? c.z() : 0.0};
    if (!hag_given) hag = kDefaultViewHeight_m;
  }
  // Named after what the user gave: the height, the place, else the scene whose centre has no ground.
  const char* place = hag_given        ? "--height-above-ground"
                      : o.at_crs       ? "--at-crs"
                      : !o.at_radar.empty() ? "--at-radar"
                      : o.dem          ? "--dem"
                                       : "--scene";
  if (hag) {
    p = above_ground(scene, georef, p, *hag, place);
  } else {
    // A height given outright (--position, --at-lla, --at-utm, a height in
    // --at-crs or --at-radar) that puts the camera under the ground: surface
    // above, none below. Usually a datum mix-up (ellipsoidal vs geoid heights).
    const Eigen::Vector3d up = scene_up(georef);
    const auto above_m = scene.distance(p, up);
    if (above_m && !scene.distance(p, -up)) {
      std::snprintf(buf, sizeof buf,
                    "the camera is under the ground: a surface %.4g m above it and none below (check the height "
                    "and its datum, or use --height-above-ground)",
                    *above_m);
      note(buf);
    }
  }
  pose.set_position(p);
  if (!o.look_at.empty())
    pose.look_at(vec3(o.look_at, "--look-at"), vec3(o.up, "--up"));
  else if (!o.direction.empty())
    pose.set_direction(vec3(o.direction, "--direction"), vec3(o.up, "--up"));
  else if (o.heading_deg)
    pose.set_direction(georef->direction_from_heading(*o.heading_deg), georef->up());
  else
    pose.set_direction(Eigen::Vector3d(0, 0, -1), vec3(o.up, "--up"));
  pose.yaw(o.yaw_deg);
  pose.pitch(o.pitch_deg);
  pose.roll(o.roll_deg);
  // A camera far outside the scene sees little but the sky: say so.
  const Eigen::Vector3d lo = scene.bounds_min(), hi = scene.bounds_max();
  const double outside_m = (p.cwiseMax(lo).cwiseMin(hi) - p).norm();
  if (outside_m > std::max(100.0, (hi - lo).norm())) {
    std::snprintf(buf, sizeof buf,
                  "the camera is %.3g km outside the scene's bounds (%.4g..%.4g, %.4g..%.4g, %.4g..%.4g m): it will "
                  "see little but the sky or background",
                  outside_m / 1000, lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z());
    note(buf);
  }
  return pose;
}

std::string describe_pose(const ViewOptions& o, const render::Pose& pose, const geo::GeoReference* georef) {
  char buf[320];
  const Eigen::Vector3d& p = pose.position();
  if (o.gltf_camera) {
    std::snprintf(buf, sizeof buf, "glTF camera '%s' (scene %.6g,%.6g,%.6g)", o.gltf_camera->c_str(), p.x(), p.y(), p.z());
    return buf;
  }
  std::string where;
  if (georef && o.position.empty()) {
    const geo::LatLonHeight lla = georef->lla_from_scene(p);
    std::snprintf(buf, sizeof buf, "lat %.6f, lon %.6f, h %.2f m", lla.lat_deg, lla.lon_deg, lla.height_m);
    where = buf;
  }
  const bool crs_without_h = o.at_crs && std::count(o.at_crs->begin(), o.at_crs->end(), ',') == 2;
  if (o.height_above_ground_m || (o.position.empty() && o.at_lla.empty() && !o.at_utm &&
                                  (o.at_radar.empty() || o.at_radar.size() == 2) && (!o.at_crs || crs_without_h))) {
    const double h = o.height_above_ground_m.value_or(kDefaultViewHeight_m);
    std::snprintf(buf, sizeof buf, "%s%g m above the ground", where.empty() ? "" : ", ", h);
    where += buf;
  }
  std::snprintf(buf, sizeof buf, "%sscene %.6g,%.6g,%.6g", where.empty() ? "" : " (", p.x(), p.y(), p.z());
  where += buf;
  if (where.find(" (") != std::string::npos) where += ")";
  if (georef) {
    const Eigen::Vector3d d = pose.forward();
    const Eigen::Vector3d up = georef->up();
    const Eigen::Vector3d north = georef->direction_from_heading(0), east = georef->direction_from_heading(90);
    const Eigen::Vector3d level = d - d.dot(up) * up;
    if (level.norm() > 1e-9) {
      double heading = std::atan2(level.dot(east), level.dot(north)) * 180 / kPi;
      if (heading < 0) heading += 360;
      if (heading >= 359.95) heading = 0;
      std::snprintf(buf, sizeof buf, ", heading %.1f deg", heading + 0.0);
      where += buf;
    }
  }
  return where;
}

}  // namespace beeview::session
