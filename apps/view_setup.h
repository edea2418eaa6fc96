// What `beeview render` and `beeview bench render` share: the scene, the eye
// and the camera pose, built from command-line options.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "beeview/eyemodel/ommatidia_csv.h"
#include "beeview/geo/georeference.h"
#include "beeview/render/camera.h"
#include "beeview/render/demo_scene.h"
#include "beeview/render/compound_eye.h"
#include "beeview/render/effects.h"
#include "beeview/render/renderer.h"
#include "beeview/render/sampler.h"
#include "beeview/render/scene.h"
#include "beeview/render/skydome.h"
#include "cli_common.h"

namespace beeview::app {

struct ViewOptions {
  std::string scene;  // empty: the cached demo scene
  long demo_triangles = render::kDefaultDemoTriangles;
  std::string axes = "y-up";
  std::string texture_filter;  // empty: the scene's effects file, else bilinear
  std::string eye_csv;  // ommatidia CSV of the right eye; empty: generate from the species
  std::string eye_file;  // .eye file with both eyes (excludes eye_csv and eye_offset)
  std::vector<eye::Direction> eye_directions;  // right-eye directions given directly (Python's eye=array); excludes eye_csv
  double eye_scale_m_per_mm = 1e-3;  // metres per .eye length unit
  std::string acceptance_rule;       // "" (zone model: constant; .eye: the file's), "constant" or "local"
  std::string eye_layout = "auto";   // "auto" (rows for zone-model eyes, panels for .eye eyes), "rows", "panels"
  EyeOptions eye;
  std::vector<double> position, direction, up{0, 1, 0}, look_at, eye_offset;
  double height_above_ground_m = -1;  // < 0: not given
  double yaw_deg = 0, pitch_deg = 0, roll_deg = 0;  // applied after the direction, about the camera's axes
  // Acceptance sampling: --quality picks a measured preset (docs/accuracy);
  // --samples / --sampler override its count / pattern.
  std::string quality = "balanced";
  int samples = 0;      // 0: the preset's
  std::string sampler;  // empty: the preset's
  double acceptance_deg = 0;  // 0: the species' value (the .eye file's with --eye-file); with the local rule: its reference
  std::vector<double> at_lla, at_radar;  // georeferenced positions (need <scene>.georef.json)
  std::string at_utm;                     // "ZONE,EASTING,NORTHING[,H]"
  double heading_deg = std::nan("");      // view heading, degrees clockwise from north
  std::string georef_file;    // georeference JSON; empty: <scene>.georef.json if present (Python's georef=)
  std::string skydome;        // skydome JSON; empty: <scene>.skydome.json if present
  bool no_skydome = false;
  // Effects: <scene>.effects.json (or --effects), then these overrides.
  std::string effects_file;
  std::vector<double> sun;  // heading_deg, elevation_deg
  double sun_ambient = -1;  // < 0: the file's or the default
  bool no_shadows = false;
  double haze_m = 0;        // > 0: haze with this extinction distance
  bool no_effects = false;  // ignore the effects file
  bool report = true;       // make_eye reports the local rule's calibration on stderr (the CLI; not Python)
};

// Height above the ground of the default view (metres), when no position is given.
inline constexpr double kDefaultViewHeight_m = 5.0;
// The largest --samples (rays requested per ommatidium).
inline constexpr int kMaxSamples = 100'000;

// Which of the view options a command offers. Commands whose poses come from
// elsewhere (a flight's track) leave the pose group out, so that passing
// --position or --heading there is an error rather than silently ignored.
struct ViewOptionSet {
  bool pose = true;  // --position, --at-lla/-utm/-radar, --heading, --direction, --up, --look-at,
                     // --height-above-ground, --eye-offset
  bool sampling = true;        // --quality, --samples, --sampler
  bool texture_filter = true;  // --texture-filter
  bool effects = true;         // --effects, --no-effects, --sun, --sun-ambient, --no-shadows, --haze
  bool acceptance_rule = true; // --acceptance-rule
  bool eye_layout = true;      // --eye-layout (commands that paint the bee image)
};
void add_view_options(CLI::App* cmd, ViewOptions& o, ViewOptionSet set = {});

struct LoadedScene {
  std::unique_ptr<render::Scene> scene;
  std::unique_ptr<render::Skydome> skydome;  // null: none
  std::unique_ptr<geo::GeoReference> georef;  // null: the scene has no sidecar
  std::string path;
  double load_s = 0;
  bool demo = false;
  render::Effects effects;     // declared by the scene's effects file and the options
  std::string effects_source;  // the effects file used, or empty
  std::vector<std::string> notes;  // what the user should know (an option that changes nothing here)
};
// A renderer for the loaded scene: its skydome and declared effects.
void configure_renderer(render::Renderer& renderer, const LoadedScene& scene);
// Loads the scene and its sidecars. Checks every option first
// (check_view_options), then the georeference, skydome and effects sidecars,
// and only then generates (demo) or reads the scene. Throws InputError or
// CLI::ValidationError.
LoadedScene load_scene(const ViewOptions& o);

// The scene's georeference without loading the scene: the demo world's, else
// the georef_file or <scene>.georef.json if present; null if there is none.
// Throws InputError naming the file.
std::unique_ptr<geo::GeoReference> load_georeference(const ViewOptions& o);
// The georeference sidecar load_georeference looks for: <scene>.georef.json
// ("<scene>.georef.json" for the demo), or the georef_file.
std::string georeference_sidecar(const ViewOptions& o);

// Checks every view option that needs no scene: ranges, the options that
// exclude each other, and (given the georeference, null if none) whether
// --at-lla, --at-utm, --at-radar and --heading can be used. Throws
// CLI::ValidationError naming the option. Cheap: call before any work.
void check_view_options(const ViewOptions& o, const geo::GeoReference* georef);
// The eye: --eye-file (.eye, both eyes), else --eye (CSV) or the species'
// zone model; acceptance angles by --acceptance-rule / --acceptance-deg;
// layout by --eye-layout. Reports the local rule's calibration on stderr.
render::CompoundEye make_eye(const ViewOptions& o);
// The sampler of --quality, --samples and --sampler. Presets: fast = disk
// 49, balanced = disk 462 (441 traced; the thesis' setting), accurate = disk
// 1024; their measured error and time are in docs/renderer.md.
render::Sampler make_sampler(const ViewOptions& o);
// The scene's unit up vector: the georeference's, else +y (georef may be null).
Eigen::Vector3d scene_up(const geo::GeoReference* georef);
// The highest point of the scene's bounding box along `up` (scene metres).
double highest_along(const render::Scene& scene, const Eigen::Vector3d& up);

// The point above (or below) `position_m` that is `height_m` (>= 0, finite)
// above the ground, measured with a ray down the scene's up axis (the
// georeference's, else +y). Throws InputError (field `field`) when there is
// no ground below.
Eigen::Vector3d above_ground(const render::Scene& scene, const geo::GeoReference* georef,
                             const Eigen::Vector3d& position_m, double height_m, const std::string& field);

// Position: --position, --at-lla, --at-utm or --at-radar, else the scene's
// centre (x, z); height: with --height-above-ground (default
// kDefaultViewHeight_m when no position is given) measured with a downward
// ray. Direction: --look-at, else --direction, else --heading, else -z; then
// --yaw, --pitch, --roll about the camera's own axes. `notes` (optional)
// receives what the user should know: an option that replaced part of
// another (--height-above-ground replacing the h of --at-lla), a camera far
// outside the scene.
render::Pose make_pose(const ViewOptions& o, const render::Scene& scene, const geo::GeoReference* georef,
                       std::vector<std::string>* notes = nullptr);

// The pose as the user gave it, for log lines: "lat 50.81570, lon 8.87860,
// 5 m above the ground (scene 1.2,250.0,-3.4), heading 135 deg" or the scene
// coordinates for --position.
std::string describe_pose(const ViewOptions& o, const render::Pose& pose, const geo::GeoReference* georef);

// FNV-1a 64 of `bytes` as 16 hex digits: a fingerprint (not a cryptographic hash).
std::string fnv1a64_hex(const std::string& bytes);
// Fingerprint of an eye: both eyes' offsets and every ommatidium's
// direction, acceptance angle and origin (16 hex digits).
std::string eye_checksum(const render::CompoundEye& eye);
// Fingerprint of a skydome (`up`: the scene's unit up vector): its geometry
// and its colour seen from its centre in 13 x 7 fixed directions.
std::string skydome_checksum(const render::Skydome& sky, const Eigen::Vector3d& up);

// One line saying what a benchmark measured, for its report: the pose (as
// describe_pose, plus the forward and up vectors), the eye (ommatidia,
// acceptance range, checksum), (for the commands that use them) the texture
// lookup and the declared effects, and the skydome loaded (its checksum).
std::string describe_setup(const ViewOptions& o, const LoadedScene& scene, const render::Pose& pose,
                           const render::CompoundEye& eye, bool textures = true, bool effects = true);

}  // namespace beeview::app
