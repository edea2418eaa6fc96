// beeview session: everything a user can say about one view (scene, eye,
// sampling, pose, sky and effects) as plain data, and the checks that need no
// scene. std::optional (or an empty list) means "not given": the scene's
// sidecar, the species' or the preset's value is used instead. The command
// line binds its options to these fields (apps/view_options_cli.cpp); Python
// sets them from keyword arguments. Errors are OptionError naming the option.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "beeview/eyemodel/ommatidia_csv.h"
#include "beeview/geo/georeference.h"
#include "beeview/render/demo_scene.h"
#include "beeview/session/eye_options.h"

namespace beeview::session {

struct ViewOptions {
  // The scene.
  std::optional<std::string> scene;  // Wavefront OBJ, PLY (.ply) or glTF (.gltf, .glb); not given: the cached demo terrain
  // A field site from rasters (terrain/terrain.h): a DEM (any raster GDAL
  // reads, in any CRS) is the scene, in ENU at its centre; excludes scene.
  std::optional<std::string> dem;
  std::optional<std::string> ortho;  // an orthophoto draped on the DEM (needs dem)
  long demo_triangles = render::kDefaultDemoTriangles;  // of the demo terrain, [kMinDemoTriangles, kMaxDemoTriangles]
  std::string axes = "y-up";                             // y-up, z-up or left-handed
  std::optional<std::string> texture_filter;  // bilinear, nearest, filtered; not given: the effects file's, else bilinear
  // The eye: a .eye file (both eyes), an ommatidia CSV of the right eye,
  // directions given directly (Python's eye=array), else the species' zone model.
  std::optional<std::string> eye_csv;
  std::optional<std::string> eye_file;          // excludes eye_csv and eye_offset
  std::vector<eye::Direction> eye_directions;   // empty: not given; excludes eye_csv
  double eye_scale_m_per_mm = 1e-3;             // metres per .eye length unit, > 0
  std::optional<std::string> acceptance_rule;   // constant or local; not given: constant (zone model), the file's (.eye)
  std::string eye_layout = "auto";              // auto, rows or panels
  EyeOptions eye;
  // The pose. Lists are empty when not given.
  // x,y,z: scene metres within 1e9 m of the origin; eye_offset: the right
  // eye from the head centre, camera frame, within 1 m.
  std::vector<double> position, direction, look_at, eye_offset;
  std::vector<double> up{0, 1, 0};                               // up hint x,y,z
  std::optional<double> height_above_ground_m;                   // [0, 10000]
  // Applied after the direction, about the camera's axes: yaw [-360, 360],
  // pitch [-90, 90], roll [-180, 180] degrees.
  double yaw_deg = 0, pitch_deg = 0, roll_deg = 0;
  // Need a georeference. at_lla: lat [-90, 90], lon [-180, 180] degrees, h
  // ellipsoidal metres within 100 km; at_radar: x,y[,h] metres east, north
  // (and up) of the radar, within 1000 km.
  std::vector<double> at_lla, at_radar;
  std::optional<std::string> at_utm;                // "ZONE,EASTING,NORTHING,H"
  std::optional<std::string> at_crs;                // "CRS,X,Y[,H]", e.g. EPSG:25832,491419,5629293
  std::optional<double> heading_deg;                // degrees clockwise from north, [-360, 360]
  // Acceptance sampling: the quality preset (render/quality.h), whose count
  // and pattern `samples` and `sampler` override.
  std::string quality = "balanced";
  std::optional<int> samples;                 // rays requested per ommatidium, [1, kMaxSamples]
  std::optional<std::string> sampler;         // disk, square or vogel
  std::optional<double> acceptance_deg;       // (0, 180); not given: the species' (the .eye file's)
  // Sidecars: not given means <scene>.georef.json / .skydome.json / .effects.json if present.
  std::optional<std::string> georef_file;
  std::optional<std::string> skydome;
  bool no_skydome = false;
  std::optional<std::string> effects_file;
  bool no_effects = false;  // ignore the effects file
  // Overrides of the effects file.
  std::vector<double> sun;             // heading_deg [-360, 360], elevation_deg [-90, 90]
  // The sun placed by date, time and place (NREL SPA at the georeference's
  // origin): ISO 8601 with a zone, e.g. 2026-06-21T10:30:00Z; excludes sun.
  std::optional<std::string> time;
  std::optional<double> sun_ambient;   // [0, 1]
  bool no_shadows = false;
  std::optional<double> haze_m;        // haze extinction distance, > 0
  // A camera of a glTF scene by name: its node gives the pose, its kind the
  // view (pinhole, panoramic or a compound eye with its .eye file; docs/gltf.md).
  // Excludes the pose options and the eye-geometry options.
  std::optional<std::string> gltf_camera;
  // Receptor signals (session/receptors.h, docs/receptors.md): requested by
  // `--channels receptors` (or Python's render_agent(receptors=True)); the
  // other three need it.
  bool receptors = false;
  std::optional<std::string> spectra_file;  // the scene's spectra; not given: <scene>.spectra.json if present
  std::optional<std::string> illuminant;    // d65 (default), equal-energy or a CSV file wavelength_nm,power
  std::optional<std::string> adapt_to;      // adapting reflectance CSV; not given: an ideal white reflector
};

// Height above the ground of the default view (metres), when no position is given.
inline constexpr double kDefaultViewHeight_m = 5.0;
// The largest `samples` (rays requested per ommatidium).
inline constexpr int kMaxSamples = 100'000;

// Checks every view option that needs no scene: ranges, the options that
// exclude each other, and (given the georeference, null if none) whether
// at_lla, at_utm, at_radar and heading_deg can be used. Throws OptionError
// naming the option. Cheap: call before any work.
void check_view_options(const ViewOptions& o, const geo::GeoReference* georef);

// The part of check_view_options for gltf_camera: a glTF scene, and none of
// the pose or eye-geometry options (OptionError naming the first given).
void check_gltf_camera_options(const ViewOptions& o);

// The georeference sidecar looked for: the georef_file, else
// <scene>.georef.json ("<scene>.georef.json" for the demo).
std::string georeference_sidecar(const ViewOptions& o);

// Parses "CRS,X,Y[,H]" (CRS as GDAL/PROJ know it, e.g. EPSG:25832 or
// EPSG:25832+7837; X, Y in its units and axis order easting/longitude
// first; H in its vertical datum, else ellipsoidal metres). Returns the
// geodetic position; `has_height` says whether H was given (else height 0).
// Throws OptionError naming --at-crs (unknown CRS, a point PROJ cannot place).
geo::LatLonHeight parse_at_crs(const std::string& text, bool& has_height);

// Parses "ZONE,EASTING,NORTHING,H" (e.g. 32n,491419,5629293,250); height_m
// receives H (ellipsoidal metres). Throws OptionError naming --at-utm.
geo::UtmPosition parse_at_utm(const std::string& text, double& height_m);

// The three finite numbers of an "x,y,z" option value; throws OptionError
// naming `option`.
Eigen::Vector3d vec3(const std::vector<double>& v, const std::string& option);

// x with up to 10 significant digits ("0.5", "1e+12"), for messages.
std::string format_number(double x);

}  // namespace beeview::session
