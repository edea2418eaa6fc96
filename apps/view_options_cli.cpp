#include "view_options_cli.h"

#include <cstdio>
#include <string>
#include <vector>

#include "beeview/core/input_error.h"
#include "beeview/render/quality.h"
#include "cli_common.h"

namespace beeview::app {

void add_view_options(CLI::App* cmd, session::ViewOptions& o, ViewOptionSet set) {
  CLI::Option* scene =
      cmd->add_option("--scene", o.scene,
                      "scene file by its extension (any case): Wavefront OBJ, PLY (.ply) or glTF 2.0 (.gltf, .glb; docs/gltf.md) (default: the demo terrain, built once and cached)")
          ->check(CLI::ExistingFile);
  if (set.gltf_camera)
    cmd->add_option("--gltf-camera", o.gltf_camera,
                    "render from this camera of the glTF scene: its node's pose and its kind (perspective: pinhole "
                    "view with its yfov and aspect; CompoundRay compound eye: bee view with its .eye file; "
                    "panoramic); excludes the pose and eye-geometry options")
        ->needs(scene);
  CLI::Option* dem =
      cmd->add_option("--dem", o.dem,
                      "a field site's terrain: a DEM raster GDAL reads (GeoTIFF, ...), in any CRS; the scene is in "
                      "ENU at its centre (x east, y up, z south; docs/field-sites.md)")
          ->check(CLI::ExistingFile)
          ->excludes(scene);
  cmd->add_option("--ortho", o.ortho, "an orthophoto (8-bit RGB or grey raster, any CRS) draped on the --dem")
      ->check(CLI::ExistingFile)
      ->needs(dem);
  cmd->add_option("--demo-triangles", o.demo_triangles, "triangles of the demo scene (without --scene)")
      ->check(int_in(render::kMinDemoTriangles, render::kMaxDemoTriangles))
      ->excludes(scene)
      ->excludes(dem)
      ->capture_default_str();
  cmd->add_option("--axes", o.axes, "axis convention of the scene file")
      ->check(CLI::IsMember({"y-up", "z-up", "left-handed"}))
      ->capture_default_str();
  if (set.texture_filter) {
  cmd->add_option("--texture-filter", o.texture_filter,
                    "texture lookup: bilinear (default unless the scene's effects file declares one), nearest, or "
                    "filtered (bee view: ray-cone filtered, mip-mapped trilinear lookups matching each ray's share "
                    "of the acceptance cone)")
        ->check(CLI::IsMember({"bilinear", "nearest", "filtered"}));
  }
  CLI::Option* eye_csv = cmd->add_option("--eye", o.eye_csv, "ommatidia CSV of the right eye (from 'beeview eye generate')")
                             ->check(CLI::ExistingFile);
  CLI::Option* eye_file =
      cmd->add_option("--eye-file", o.eye_file,
                      "both eyes from a .eye file (CompoundRay's format, camera frame; e.g. data/eyes/AM_60185-real.eye)")
          ->check(CLI::ExistingFile)
          ->excludes(eye_csv);
  cmd->add_option("--eye-scale-m-per-mm", o.eye_scale_m_per_mm, "metres per length unit of the .eye file (0.001: millimetres)")
      ->check(number_in(0, 1e3, true))
      ->needs(eye_file)
      ->capture_default_str();
  if (set.acceptance_rule) {
  cmd->add_option("--acceptance-rule", o.acceptance_rule,
                    "constant (--acceptance-deg or the species'; default for zone-model eyes) or local (k x the "
                    "interommatidial angle, the frontal ommatidium gets the constant); default for --eye-file: the "
                    "file's acceptance column")
        ->check(CLI::IsMember({"constant", "local"}));
  }
  if (set.eye_layout) {
  cmd->add_option("--eye-layout", o.eye_layout,
                    "bee image layout: rows (zone-model eyes), panels (azimuth/elevation per eye), auto")
        ->check(CLI::IsMember({"auto", "rows", "panels"}))
        ->capture_default_str();
  }
  add_eye_options(cmd, o.eye, true);
  // The zone model's options describe an eye that --eye / --eye-file replace.
  for (const char* zone_option : {"--border", "--border-table", "--profile", "--zone3-factor"})
    cmd->get_option(zone_option)->excludes(eye_csv)->excludes(eye_file);
  if (set.pose) {
    CLI::Option* position =
        cmd->add_option("--position", o.position, "camera position x,y,z (scene metres)")->delimiter(',')->expected(3);
    CLI::Option* lla =
        cmd->add_option("--at-lla", o.at_lla, "camera at lat,lon,h (degrees, ellipsoidal metres; georeferenced scenes)")
            ->delimiter(',')
            ->expected(3);
    CLI::Option* utm =
        cmd->add_option("--at-utm", o.at_utm, "camera at ZONE,EASTING,NORTHING,H (e.g. 32n,491419,5629293,250)")
            ->check(
                [](const std::string& v) {
                  try {
                    double h = 0;
                    session::parse_at_utm(v, h);
                  } catch (const InputError& e) {
                    return e.reason();
                  }
                  return std::string();
                },
                "ZONE,EASTING,NORTHING,H");
    CLI::Option* radar =
        cmd->add_option("--at-radar", o.at_radar, "camera at x,y[,h]: metres east, north (and up) of the radar")
            ->delimiter(',')
            ->expected(2, 3);
    CLI::Option* crs =
        cmd->add_option("--at-crs", o.at_crs,
                        "camera at CRS,X,Y[,H] in any CRS PROJ knows, e.g. the DEM's own: EPSG:25832,491419,5629293 "
                        "(H in the CRS's vertical datum, else ellipsoidal; without H: above the ground)")
            ->check(
                [](const std::string& v) {
                  try {
                    bool has_h = false;
                    session::parse_at_crs(v, has_h);
                  } catch (const InputError& e) {
                    return e.reason();
                  }
                  return std::string();
                },
                "CRS,X,Y[,H]");
    const std::vector<CLI::Option*> places{position, lla, utm, radar, crs};
    for (CLI::Option* a : places)
      for (CLI::Option* b : places)
        if (a != b) a->excludes(b);
    char height_help[200];
    std::snprintf(height_help, sizeof height_help,
                  "put the camera this many metres above the ground below it (default %g without a position; "
                  "replaces the height of --position and --at-*)",
                  session::kDefaultViewHeight_m);
    cmd->add_option("--height-above-ground", o.height_above_ground_m, height_help)->check(number_in(0, 10000));
    CLI::Option* direction = cmd->add_option("--direction", o.direction, "viewing direction x,y,z")->delimiter(',')->expected(3);
    CLI::Option* look_at =
        cmd->add_option("--look-at", o.look_at, "look at the point x,y,z")->delimiter(',')->expected(3)->excludes(direction);
    CLI::Option* heading =
        cmd->add_option("--heading", o.heading_deg, "view heading, degrees clockwise from north (georeferenced scenes)")
            ->check(number_in(-360, 360))
            ->excludes(direction)
            ->excludes(look_at);
    cmd->add_option("--up", o.up, "up hint x,y,z (with --direction, --look-at or the default view)")
        ->delimiter(',')
        ->expected(3)
        ->excludes(heading)
        ->capture_default_str();
    cmd->add_option("--eye-offset", o.eye_offset,
                    "right eye's offset from the head centre x,y,z in metres, camera frame (left eye mirrored)")
        ->delimiter(',')
        ->expected(3)
        ->excludes(eye_file);
  }
  cmd->add_option("--yaw", o.yaw_deg,
                  set.pose ? "turn left by this many degrees (about the camera's up axis)"
                           : "head yaw: turn left by this many degrees from the flight direction")
      ->check(number_in(-360, 360));
  cmd->add_option("--pitch", o.pitch_deg,
                  set.pose ? "look up by this many degrees (about the camera's right axis)"
                           : "head pitch: look up by this many degrees from the horizontal flight direction")
      ->check(number_in(-90, 90));
  cmd->add_option("--roll", o.roll_deg,
                  set.pose ? "roll clockwise by this many degrees (about the viewing direction)"
                           : "head roll: roll clockwise by this many degrees about the viewing direction")
      ->check(number_in(-180, 180));
  if (set.sampling) {
  CLI::Option* quality =
        cmd->add_option("--quality", o.quality,
                        "acceptance sampling preset: " + render::describe_quality_presets() +
                            "; measured in docs/accuracy")
            ->check(CLI::IsMember(render::quality_names()))
            ->capture_default_str();
    cmd->add_option("--samples", o.samples,
                    "rays per ommatidium requested, overrides --quality (disk/square: n² with n = round(sqrt N))")
        ->check(int_in(1, session::kMaxSamples));
    cmd->add_option("--sampler", o.sampler, "acceptance-function sampling pattern, overrides --quality")
        ->check(CLI::IsMember({"disk", "square", "vogel"}));
    declare_override(cmd, "--samples", quality->get_name(), "the sample count of the --quality preset");
    declare_override(cmd, "--sampler", quality->get_name(), "the sampling pattern of the --quality preset");
  }
  cmd->add_option("--acceptance-deg", o.acceptance_deg,
                  "acceptance angle, degrees (default: the species', 2.6 for the bee; with --eye-file: the file's; "
                  "with --acceptance-rule local: the frontal ommatidium's)")
      ->check(number_in(0, 180, true, true));
  CLI::Option* skydome =
      cmd->add_option("--skydome", o.skydome, "skydome JSON (default: <scene>.skydome.json next to the scene, if any)")
          ->check(CLI::ExistingFile);
  cmd->add_flag("--no-skydome", o.no_skydome, "ignore the scene's skydome: misses get the background colour")
      ->excludes(skydome);
  if (set.effects) {
  CLI::Option* effects =
        cmd->add_option("--effects", o.effects_file,
                        "effects file (JSON; default: <scene>.effects.json next to the scene, if any): texture_filter, "
                        "skydome, sun, haze")
            ->check(CLI::ExistingFile);
    cmd->add_flag("--no-effects", o.no_effects, "ignore the scene's effects file")->excludes(effects);
    cmd->add_option("--sun", o.sun,
                    "declare a sun at HEADING,ELEVATION (degrees clockwise from north, degrees above the horizon): "
                    "Lambert shading with shadow rays (off by default: photogrammetry textures contain their lighting)")
        ->delimiter(',')
        ->expected(2);
    declare_override(cmd, "--sun", effects->get_name(), "the direction of the effects file's sun", false);
    cmd->add_option("--sun-ambient", o.sun_ambient, "sun: light in shadow as a fraction of direct sun")
        ->check(number_in(0, 1));
    cmd->add_flag("--no-shadows", o.no_shadows, "sun: Lambert shading only, no shadow rays");
    cmd->add_option("--haze", o.haze_m, "declare distance haze with this extinction distance (m)")
        ->check(number_in(0, 1e12, true));
    declare_override(cmd, "--haze", effects->get_name(), "the effects file's haze distance", false);
  }
  if (set.effects && set.sun_time)
    cmd->add_option("--time", o.time,
                    "declare the sun where it is at this time (ISO 8601 with a zone, e.g. 2026-06-21T10:30:00Z): NREL "
                    "SPA at the scene's georeferenced origin; excludes --sun")
        ->excludes("--sun");
  if (set.receptors) {
    cmd->add_option("--spectra", o.spectra_file,
                    "receptor signals: the scene's spectra (JSON; default: <scene>.spectra.json next to the scene, if "
                    "any; docs/receptors.md)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--illuminant", o.illuminant,
                    "receptor signals: d65 (default), equal-energy or a CSV file wavelength_nm,power");
    cmd->add_option("--adapt-to", o.adapt_to,
                    "receptor signals: the adapting reflectance (CSV wavelength_nm,reflectance; default: an ideal "
                    "white reflector under the illuminant)")
        ->check(CLI::ExistingFile);
  }
}

}  // namespace beeview::app
