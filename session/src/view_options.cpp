#include "beeview/session/view_options.h"

#include "beeview/geo/solar_position.h"

#include <cmath>
#include <initializer_list>
#include <filesystem>
#include <cstdio>
#include <sstream>
#include <utility>

#include "beeview/core/input_error.h"
#include "beeview/render/camera.h"
#include "beeview/render/gltf.h"
#include "beeview/terrain/crs.h"

namespace beeview::session {

geo::UtmPosition parse_at_utm(const std::string& text, double& height_m) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) parts.push_back(item);
  if (parts.size() != 4) throw OptionError("--at-utm", "expects ZONE,EASTING,NORTHING,H");
  geo::UtmPosition u{};
  try {
    geo::parse_utm_zone(parts[0], u.zone, u.north);
    u.easting_m = parse_number(parts[1], "", 0, "easting");
    u.northing_m = parse_number(parts[2], "", 0, "northing");
    height_m = parse_number(parts[3], "", 0, "height");
  } catch (const InputError& e) {
    throw OptionError("--at-utm", e.what());
  }
  return u;
}

geo::LatLonHeight parse_at_crs(const std::string& text, bool& has_height) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) parts.push_back(item);
  if (parts.size() != 3 && parts.size() != 4) throw OptionError("--at-crs", "expects CRS,X,Y or CRS,X,Y,H (e.g. EPSG:25832,491419,5629293)");
  has_height = parts.size() == 4;
  try {
    const terrain::Crs crs = terrain::Crs::from_user_input(parts[0], "", "--at-crs");
    const double x = parse_number(parts[1], "", 0, "x"), y = parse_number(parts[2], "", 0, "y");
    const double h = has_height ? parse_number(parts[3], "", 0, "height") : 0.0;
    if (has_height && std::fabs(h) > 1e5) throw OptionError("--at-crs", "height must be within 100 km of the ellipsoid");
    return terrain::lla_from_crs(crs, x, y, h, "", "--at-crs");
  } catch (const OptionError&) {
    throw;
  } catch (const InputError& e) {
    throw OptionError("--at-crs", e.field() == "--at-crs" ? e.reason() : e.what());
  }
}

Eigen::Vector3d vec3(const std::vector<double>& v, const std::string& option) {
  if (v.size() != 3) throw OptionError(option, "expects three comma-separated numbers x,y,z");
  for (double x : v)
    if (!std::isfinite(x)) throw OptionError(option, "must be three finite numbers");
  return {v[0], v[1], v[2]};
}

std::string format_number(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

std::string georeference_sidecar(const ViewOptions& o) {
  if (o.georef_file) return *o.georef_file;
  if (!o.scene && !o.dem) return "<scene>.georef.json";
  return std::filesystem::path(o.scene ? *o.scene : *o.dem).replace_extension("").string() + ".georef.json";
}

void check_view_options(const ViewOptions& o, const geo::GeoReference* georef) {
  // Names and ranges the command line's and Python's own checks give too: a
  // C++ caller gets the same errors.
  const auto one_of = [](const std::optional<std::string>& v, const char* option, std::initializer_list<const char*> names) {
    if (!v) return;
    std::string list;
    for (const char* n : names) {
      if (*v == n) return;
      list += (list.empty() ? "" : ", ") + std::string(n);
    }
    throw OptionError(option, "must be one of " + list + ", not '" + *v + "'");
  };
  one_of(o.axes, "--axes", {"y-up", "z-up", "left-handed"});
  one_of(o.acceptance_rule, "--acceptance-rule", {"constant", "local"});
  one_of(o.eye_layout, "--eye-layout", {"auto", "rows", "panels"});
  one_of(o.texture_filter, "--texture-filter", {"bilinear", "nearest", "filtered"});
  one_of(o.sampler, "--sampler", {"disk", "square", "vogel"});
  const auto in_range = [](double v, double lo, double hi, const char* option) {
    if (!(v >= lo && v <= hi))
      throw OptionError(option, "must be in [" + format_number(lo) + ", " + format_number(hi) + "], got " + format_number(v));
  };
  in_range(static_cast<double>(o.demo_triangles), render::kMinDemoTriangles, render::kMaxDemoTriangles, "--demo-triangles");
  in_range(o.yaw_deg, -360, 360, "--yaw");
  in_range(o.pitch_deg, -90, 90, "--pitch");
  in_range(o.roll_deg, -180, 180, "--roll");
  if (o.samples) in_range(*o.samples, 1, kMaxSamples, "--samples");
  if (o.sun_ambient) in_range(*o.sun_ambient, 0, 1, "--sun-ambient");
  if (o.haze_m && !(*o.haze_m > 0 && *o.haze_m <= 1e12)) throw OptionError("--haze", "must be in (0, 1e12] m");
  if (!o.sun.empty() && o.sun.size() != 2) throw OptionError("--sun", "expects HEADING,ELEVATION");
  if (o.time) {
    if (!o.sun.empty()) throw OptionError("--time", "places the sun by date, time and place: give --time or --sun, not both");
    try {
      geo::parse_utc_time(*o.time, "", 0, "--time");
    } catch (const InputError& e) {
      throw OptionError("--time", e.reason());
    }
    if (!georef)
      throw OptionError("--time", "needs a georeferenced scene (a <scene>.georef.json, a DEM, or the demo world) to "
                                  "know where the sun is");
  }
  // The receptor options change nothing without receptor signals.
  if (!o.receptors) {
    if (o.spectra_file) throw OptionError("--spectra", "applies to receptor signals: add --channels receptors");
    if (o.illuminant) throw OptionError("--illuminant", "applies to receptor signals: add --channels receptors");
    if (o.adapt_to) throw OptionError("--adapt-to", "applies to receptor signals: add --channels receptors");
  } else if (o.texture_filter && *o.texture_filter == "filtered") {
    throw OptionError("--texture-filter", "receptor signals are not computed with the filtered lookup yet: use "
                                          "bilinear or nearest with --channels receptors");
  }
  if (!o.at_radar.empty() && o.at_radar.size() != 2 && o.at_radar.size() != 3)
    throw OptionError("--at-radar", "expects x,y or x,y,h");
  const int given =
      !o.position.empty() + !o.at_lla.empty() + o.at_utm.has_value() + !o.at_radar.empty() + o.at_crs.has_value();
  if (given > 1) throw OptionError("--position", "give one of --position, --at-lla, --at-utm, --at-radar, --at-crs");
  if (o.dem && o.scene) throw OptionError("--dem", "is the scene: give either --scene or --dem");
  if (o.ortho && !o.dem) throw OptionError("--ortho", "drapes an orthophoto on a DEM: it needs --dem");
  if (o.dem && o.axes != "y-up") throw OptionError("--axes", "has no effect with --dem (the terrain is in ENU: x east, y up, z south)");
  if (!o.direction.empty() && vec3(o.direction, "--direction").norm() == 0)
    throw OptionError("--direction", "must not be the zero vector");
  if (vec3(o.up, "--up").norm() == 0) throw OptionError("--up", "must not be the zero vector");
  // An --up the user gave must define a roll; the default +y hint falls back
  // to another axis when looking straight up or down (Pose::set_direction).
  const bool up_given = vec3(o.up, "--up") != Eigen::Vector3d(0, 1, 0);
  if (up_given && !o.direction.empty() &&
      vec3(o.direction, "--direction").normalized().cross(vec3(o.up, "--up").normalized()).norm() < 1e-9)
    throw OptionError("--up", "must not be parallel to --direction");
  if (!o.sun.empty() && std::fabs(o.sun[0]) > 360) throw OptionError("--sun", "heading must be in [-360, 360] degrees");
  for (const auto& [v, name] : {std::pair{&o.position, "--position"}, std::pair{&o.look_at, "--look-at"},
                                std::pair{&o.eye_offset, "--eye-offset"}})
    if (!v->empty() && vec3(*v, name).cwiseAbs().maxCoeff() > render::kMaxCoordinate_m)
      throw OptionError(name, "must be within 1e9 m of the scene origin on every axis");
  if (!o.position.empty() && !o.look_at.empty() &&
      (vec3(o.position, "--position") - vec3(o.look_at, "--look-at")).norm() == 0)
    throw OptionError("--look-at", "must differ from the camera position");
  if (!o.eye_offset.empty() && vec3(o.eye_offset, "--eye-offset").norm() > 1)
    throw OptionError("--eye-offset", "must be within 1 m of the head centre");
  if (!o.at_lla.empty()) {
    const Eigen::Vector3d v = vec3(o.at_lla, "--at-lla");
    if (v.x() < -90 || v.x() > 90)
      throw OptionError("--at-lla", "latitude must be in [-90, 90] degrees, got " + format_number(v.x()));
    if (v.y() < -180 || v.y() > 180)
      throw OptionError("--at-lla", "longitude must be in [-180, 180] degrees, got " + format_number(v.y()));
    if (std::fabs(v.z()) > 1e5) throw OptionError("--at-lla", "height must be within 100 km of the ellipsoid");
  }
  if (!o.at_radar.empty())
    for (double x : o.at_radar)
      if (!std::isfinite(x) || std::fabs(x) > 1e6)
        throw OptionError("--at-radar", "must be finite metres within 1000 km of the radar");
  if (!o.sun.empty() && (o.sun[1] < -90 || o.sun[1] > 90))
    throw OptionError("--sun", "needs a finite heading and an elevation in [-90, 90] degrees");
  if (o.heading_deg && !(std::fabs(*o.heading_deg) <= 360))
    throw OptionError("--heading", "must be in [-360, 360] degrees");
  for (const auto& [used, name] : {std::pair{!o.at_lla.empty(), "--at-lla"}, std::pair{o.at_utm.has_value(), "--at-utm"},
                                   std::pair{!o.at_radar.empty(), "--at-radar"}, std::pair{o.at_crs.has_value(), "--at-crs"},
                                   std::pair{o.heading_deg.has_value(), "--heading"}})
    if (used && !georef) throw OptionError(name, "needs a georeferenced scene (" + georeference_sidecar(o) + ")");
  if (!o.at_radar.empty() && georef && !georef->radar().has_value())
    throw OptionError("--at-radar", "the scene's georeference has no radar position");
  if (o.height_above_ground_m && !(*o.height_above_ground_m >= 0 && *o.height_above_ground_m <= 10000))
    throw OptionError("--height-above-ground", "must be in [0, 10000] m");
  // The species gives the eye and its acceptance angle: with an eye file and
  // an explicit angle (or the .eye file's own angles) nothing reads it.
  if (o.eye.species_file) {
    const bool file_angles = o.eye_file && !o.acceptance_rule && !o.acceptance_deg;
    const bool given_angle = (o.eye_file || o.eye_csv || !o.eye_directions.empty()) && o.acceptance_deg;
    if (file_angles)
      throw OptionError("--species", "has no effect with --eye-file, whose own acceptance angles are used "
                                     "(--acceptance-rule constant or local takes the species' angle)");
    if (given_angle) throw OptionError("--species", "has no effect with --eye/--eye-file and --acceptance-deg");
  }
  if (o.eye_file && (!std::isfinite(o.eye_scale_m_per_mm) || !(o.eye_scale_m_per_mm > 0)))
    throw OptionError("--eye-scale-m-per-mm", "must be a finite number > 0");
  if (o.gltf_camera) check_gltf_camera_options(o);
}

void check_gltf_camera_options(const ViewOptions& o) {
  // The pose and the eye come from the file's camera (docs/gltf.md): the
  // options that would give them too are errors, not silently overridden.
  if (!o.scene || !render::is_gltf_path(*o.scene))
    throw OptionError("--gltf-camera", "needs a glTF scene (--scene FILE.gltf or FILE.glb)");
  const std::pair<bool, const char*> pose[] = {
      {!o.position.empty(), "--position"},      {!o.direction.empty(), "--direction"},
      {!o.look_at.empty(), "--look-at"},        {o.up != std::vector<double>{0, 1, 0}, "--up"},
      {o.height_above_ground_m.has_value(), "--height-above-ground"},
      {o.yaw_deg != 0, "--yaw"},                {o.pitch_deg != 0, "--pitch"},
      {o.roll_deg != 0, "--roll"},              {!o.at_lla.empty(), "--at-lla"},
      {o.at_utm.has_value(), "--at-utm"},       {!o.at_radar.empty(), "--at-radar"},
      {o.heading_deg.has_value(), "--heading"}, {o.eye_file.has_value(), "--eye-file"},
      {o.eye_csv.has_value(), "--eye"},         {!o.eye_directions.empty(), "--eye"},
      {!o.eye_offset.empty(), "--eye-offset"}};
  for (const auto& [given, name] : pose)
    if (given)
      throw OptionError(name, std::string("the view of --gltf-camera comes from the file's camera (its node's pose, "
                                          "its eye): give ") + name + " or --gltf-camera, not both");
}

}  // namespace beeview::session
