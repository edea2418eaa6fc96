// Georeference of a scene: where the scene's axes sit on the WGS84 ellipsoid.
//
// A scene (right-handed, metres, +y up by beeview's convention) is tied to a
// WGS84 origin (latitude, longitude in degrees, ellipsoidal height in metres)
// and a rotation from scene axes to the local east-north-up (ENU) frame at
// that origin. Default mapping: x east, y up, z south (north = -z).
// Conversions use GeographicLib (LocalCartesian, UTMUPS) in double precision.
// Headings are degrees clockwise from true north (at the origin).
//
// The sidecar JSON (e.g. scene.georef.json next to scene.obj):
//   {"origin": {"lat_deg": 50.8153, "lon_deg": 8.8782, "height_m": 200},
//    "axes": {"x": "east", "y": "up", "z": "south"},          (optional)
//    "radar": {"lat_deg": ..., "lon_deg": ..., "height_m": ...}} (optional)
// "axes" names where each scene axis points (east/west/north/south/up/down);
// alternatively "scene_to_enu": 3x3 rows. It must be a proper rotation.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "beeview/geo/local_frame.h"

namespace beeview::geo {

struct UtmPosition {
  int zone;    // 1..60; 0 = UPS (polar)
  bool north;  // hemisphere
  double easting_m, northing_m;
};

// Geodetic <-> UTM/UPS (GeographicLib::UTMUPS, standard zone unless `zone`
// is given). Throws beeview::InputError for out-of-range input.
UtmPosition utm_from_lla(double lat_deg, double lon_deg, int zone = -1);
LatLonHeight lla_from_utm(const UtmPosition& utm, double height_m);
// "32n" style zone strings (GeographicLib::UTMUPS::DecodeZone); throws InputError.
void parse_utm_zone(const std::string& text, int& zone, bool& north);

class GeoReference {
 public:
  // scene_to_enu: columns are the ENU directions of the scene's x, y, z axes;
  // must be a proper rotation (checked to 1e-9). Throws InputError.
  GeoReference(const LatLonHeight& origin, const Eigen::Matrix3d& scene_to_enu,
               std::optional<LatLonHeight> radar = std::nullopt);
  // x east, y up, z south.
  static Eigen::Matrix3d default_axes();

  // Parses / loads the sidecar JSON; errors name the file and field.
  static GeoReference parse_json(const std::string& text, const std::string& label);
  static GeoReference load(const std::string& path);
  // A field site's sidecar (<dem>.georef.json): only {"radar": {"lat_deg",
  // "lon_deg", "height_m"}}, since the DEM gives the origin and the axes
  // (an "origin", "axes" or "scene_to_enu" there is an error saying so).
  static LatLonHeight load_radar(const std::string& path);
  std::string to_json() const;

  const LatLonHeight& origin() const { return frame_.origin(); }
  const std::optional<LatLonHeight>& radar() const { return radar_; }
  const Eigen::Matrix3d& scene_to_enu() const { return scene_to_enu_; }

  // Scene metres <-> geodetic. Throw InputError on non-finite input.
  LatLonHeight lla_from_scene(const Eigen::Vector3d& scene_m) const;
  Eigen::Vector3d scene_from_lla(const LatLonHeight& p) const;
  // Radar frame: x_m east, y_m north, up_m up, in the ENU frame at the radar.
  // Throws InputError when the georeference has no radar.
  Eigen::Vector3d scene_from_radar(double x_m, double y_m, double up_m = 0) const;

  // Unit scene direction of a heading (degrees clockwise from north) and a
  // pitch (degrees above the horizon).
  Eigen::Vector3d direction_from_heading(double heading_deg, double pitch_deg = 0) const;
  // Heading (degrees in [0, 360)) of a scene direction's horizontal part; NaN
  // if the direction is vertical or zero.
  double heading_deg(const Eigen::Vector3d& scene_direction) const;
  // The scene's up vector (local vertical at the origin).
  Eigen::Vector3d up() const { return scene_to_enu_.transpose().col(2); }

 private:
  LocalFrame frame_;
  Eigen::Matrix3d scene_to_enu_;
  std::optional<LatLonHeight> radar_;
};

}  // namespace beeview::geo
