#include "beeview/geo/georeference.h"

#include <Eigen/LU>
#include <GeographicLib/LocalCartesian.hpp>
#include <GeographicLib/UTMUPS.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "beeview/core/angles.h"
#include "beeview/core/input_error.h"
#include "beeview/core/json_reader.h"

namespace beeview::geo {
namespace {

using nlohmann::json;

void check_lat_lon(double lat, double lon, const std::string& field) {
  if (!std::isfinite(lat) || lat < -90 || lat > 90)
    throw InputError("", 0, field + ".lat_deg", "must be a finite latitude in [-90, 90]");
  if (!std::isfinite(lon) || lon < -540 || lon >= 540)
    throw InputError("", 0, field + ".lon_deg", "must be a finite longitude in [-540, 540)");
}

// Where a scene axis points: axes.x = "east" etc.
Eigen::Vector3d axis_named(const JsonObject& axes, const char* key) {
  const std::string name = axes.string(key);
  if (name == "east") return {1, 0, 0};
  if (name == "west") return {-1, 0, 0};
  if (name == "north") return {0, 1, 0};
  if (name == "south") return {0, -1, 0};
  if (name == "up") return {0, 0, 1};
  if (name == "down") return {0, 0, -1};
  axes.fail(key, "must be one of east, west, north, south, up, down; got '" + name + "'");
}

// {lat_deg, lon_deg, height_m}; latitude and longitude in range.
LatLonHeight lla_of(const JsonReader& doc, const JsonObject& root, const char* key) {
  const JsonObject o = root.object(key, {"lat_deg", "lon_deg", "height_m"});
  const LatLonHeight p{o.number("lat_deg"), o.number("lon_deg"), o.number("height_m")};
  try {
    check_lat_lon(p.lat_deg, p.lon_deg, key);
  } catch (const InputError& e) {
    doc.fail(e.field(), e.reason());
  }
  return p;
}

}  // namespace

UtmPosition utm_from_lla(double lat, double lon, int zone) {
  check_lat_lon(lat, lon, "point");
  UtmPosition u{};
  try {
    GeographicLib::UTMUPS::Forward(lat, lon, u.zone, u.north, u.easting_m, u.northing_m,
                                   zone < 0 ? GeographicLib::UTMUPS::STANDARD : zone);
  } catch (const std::exception& e) {
    throw InputError("", 0, "utm", e.what());
  }
  return u;
}

LatLonHeight lla_from_utm(const UtmPosition& u, double height_m) {
  if (!std::isfinite(u.easting_m) || !std::isfinite(u.northing_m) || !std::isfinite(height_m))
    throw InputError("", 0, "utm", "easting, northing and height must be finite");
  LatLonHeight p{0, 0, height_m};
  try {
    GeographicLib::UTMUPS::Reverse(u.zone, u.north, u.easting_m, u.northing_m, p.lat_deg, p.lon_deg);
  } catch (const std::exception& e) {
    throw InputError("", 0, "utm", e.what());
  }
  return p;
}

void parse_utm_zone(const std::string& text, int& zone, bool& north) {
  try {
    GeographicLib::UTMUPS::DecodeZone(text, zone, north);
  } catch (const std::exception& e) {
    throw InputError("", 0, "utm_zone", std::string("not a UTM zone like '32n': ") + e.what());
  }
}

GeoReference::GeoReference(const LatLonHeight& origin, const Eigen::Matrix3d& m, std::optional<LatLonHeight> radar)
    : frame_(origin), scene_to_enu_(m), radar_(radar) {
  if (!m.allFinite() || !(m.transpose() * m).isApprox(Eigen::Matrix3d::Identity(), 1e-9) ||
      std::fabs(m.determinant() - 1) > 1e-9)
    throw InputError("", 0, "axes", "the scene-to-ENU mapping must be a proper rotation (right-handed)");
  if (radar) check_lat_lon(radar->lat_deg, radar->lon_deg, "radar");
}

Eigen::Matrix3d GeoReference::default_axes() {
  Eigen::Matrix3d m;
  m.col(0) = Eigen::Vector3d(1, 0, 0);   // x -> east
  m.col(1) = Eigen::Vector3d(0, 0, 1);   // y -> up
  m.col(2) = Eigen::Vector3d(0, -1, 0);  // z -> south
  return m;
}

GeoReference GeoReference::parse_json(const std::string& text, const std::string& label) {
  const JsonReader doc(text, label);
  // Unknown keys are errors, as in every input file (docs/flights.md).
  const JsonObject root = doc.root({"origin", "axes", "scene_to_enu", "radar"}, "a georeference");
  const LatLonHeight origin = lla_of(doc, root, "origin");
  Eigen::Matrix3d m = default_axes();
  const char* rotation = nullptr;  // the key that gave m
  if (root.has("axes")) {
    rotation = "axes";
    const JsonObject a = root.object("axes", {"x", "y", "z"});
    const char* names[3] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) m.col(i) = axis_named(a, names[i]);
  } else if (root.has("scene_to_enu")) {
    rotation = "scene_to_enu";
    const JsonArray rows = root.array("scene_to_enu", "list of 3 rows of 3 numbers");
    if (rows.size() != 3) rows.fail("must be 3 rows of 3 numbers, got " + std::to_string(rows.size()) + " rows");
    for (int i = 0; i < 3; ++i) {
      const std::vector<double> row = rows.numbers(static_cast<std::size_t>(i), 3, {}, "row of 3 numbers");
      for (int j = 0; j < 3; ++j) m(i, j) = row[static_cast<std::size_t>(j)];
    }
  }
  std::optional<LatLonHeight> radar;
  if (root.has("radar")) radar = lla_of(doc, root, "radar");
  try {
    return GeoReference(origin, m, radar);
  } catch (const InputError& e) {
    // "axes" names the rotation, whichever key gave it.
    if (e.field() == "axes" && rotation) root.fail(rotation, e.reason());
    doc.fail(e.field(), e.reason());
  }
}

GeoReference GeoReference::load(const std::string& path) {
  return parse_json(read_text_file(path), path);
}

LatLonHeight GeoReference::load_radar(const std::string& path) {
  const JsonReader doc(read_text_file(path), path);
  const JsonObject root = doc.root({"origin", "axes", "scene_to_enu", "radar"}, "a field site's georeference");
  for (const char* key : {"origin", "axes", "scene_to_enu"})
    if (root.has(key))
      root.fail(key, std::string("a DEM's georeference sidecar holds only the radar: the DEM gives the scene's ") +
                         (key[0] == 'o' ? "origin" : "axes") + " (remove \"" + key + "\")");
  return lla_of(doc, root, "radar");
}

std::string GeoReference::to_json() const {
  auto lla = [](const LatLonHeight& p) { return json{{"lat_deg", p.lat_deg}, {"lon_deg", p.lon_deg}, {"height_m", p.height_m}}; };
  json doc = {{"origin", lla(origin())}};
  json rows = json::array();
  for (int i = 0; i < 3; ++i) rows.push_back({scene_to_enu_(i, 0), scene_to_enu_(i, 1), scene_to_enu_(i, 2)});
  doc["scene_to_enu"] = rows;
  if (radar_) doc["radar"] = lla(*radar_);
  return doc.dump(2) + "\n";
}

LatLonHeight GeoReference::lla_from_scene(const Eigen::Vector3d& s) const {
  if (!s.allFinite()) throw InputError("", 0, "position", "scene coordinates must be finite");
  const Eigen::Vector3d enu = scene_to_enu_ * s;
  return frame_.to_geodetic({enu.x(), enu.y(), enu.z()});
}

Eigen::Vector3d GeoReference::scene_from_lla(const LatLonHeight& p) const {
  const auto enu = frame_.to_enu(p);
  return scene_to_enu_.transpose() * Eigen::Vector3d(enu[0], enu[1], enu[2]);
}

Eigen::Vector3d GeoReference::scene_from_radar(double x, double y, double up) const {
  if (!radar_) throw InputError("", 0, "radar", "the georeference has no radar position");
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(up))
    throw InputError("", 0, "radar position", "must be finite");
  GeographicLib::LocalCartesian at_radar(radar_->lat_deg, radar_->lon_deg, radar_->height_m);
  LatLonHeight p{};
  at_radar.Reverse(x, y, up, p.lat_deg, p.lon_deg, p.height_m);
  return scene_from_lla(p);
}

Eigen::Vector3d GeoReference::direction_from_heading(double heading_deg, double pitch_deg) const {
  if (!std::isfinite(heading_deg) || !std::isfinite(pitch_deg))
    throw InputError("", 0, "heading", "must be finite degrees");
  const double h = heading_deg * kDegToRad, p = pitch_deg * kDegToRad;
  const Eigen::Vector3d enu(std::cos(p) * std::sin(h), std::cos(p) * std::cos(h), std::sin(p));
  return scene_to_enu_.transpose() * enu;
}

double GeoReference::heading_deg(const Eigen::Vector3d& d) const {
  const Eigen::Vector3d enu = scene_to_enu_ * d;
  if (!enu.allFinite() || std::hypot(enu.x(), enu.y()) < 1e-12) return std::nan("");
  double h = std::atan2(enu.x(), enu.y()) / kDegToRad;
  if (h < 0) h += 360;
  return h >= 360 ? 0.0 : h + 0.0;  // + 0.0: due north is 0, not -0 (atan2(-0, y))
}

}  // namespace beeview::geo
