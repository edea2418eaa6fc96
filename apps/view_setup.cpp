#include "view_setup.h"

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>

#include "beeview/core/angles.h"
#include "beeview/render/quality.h"
#include "beeview/eyemodel/ommatidia_csv.h"
#include "beeview/core/input_error.h"
#include "demo_cache.h"

namespace beeview::app {

namespace {

// "ZONE,EASTING,NORTHING,H" (e.g. 32n,491419,5629293,250); throws
// CLI::ValidationError naming --at-utm (checked while parsing, and used later).
geo::UtmPosition parse_at_utm(const std::string& text, double& height_m) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) parts.push_back(item);
  if (parts.size() != 4) throw CLI::ValidationError("--at-utm", "expects ZONE,EASTING,NORTHING,H");
  geo::UtmPosition u{};
  try {
    geo::parse_utm_zone(parts[0], u.zone, u.north);
    u.easting_m = parse_number(parts[1], "", 0, "easting");
    u.northing_m = parse_number(parts[2], "", 0, "northing");
    height_m = parse_number(parts[3], "", 0, "height");
  } catch (const InputError& e) {
    throw CLI::ValidationError("--at-utm", e.what());
  }
  return u;
}
}  // namespace

void add_view_options(CLI::App* cmd, ViewOptions& o, ViewOptionSet set) {
  CLI::Option* scene = cmd->add_option("--scene", o.scene, "Wavefront OBJ scene (default: the demo terrain, built once and cached)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--demo-triangles", o.demo_triangles, "triangles of the demo scene (without --scene)")
      ->check(int_in(render::kMinDemoTriangles, render::kMaxDemoTriangles))
      ->excludes(scene)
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
                    parse_at_utm(v, h);
                  } catch (const CLI::ValidationError& e) {
                    return std::string(e.what()).substr(std::string("--at-utm: ").size());
                  }
                  return std::string();
                },
                "ZONE,EASTING,NORTHING,H");
    CLI::Option* radar =
        cmd->add_option("--at-radar", o.at_radar, "camera at x,y[,h]: metres east, north (and up) of the radar")
            ->delimiter(',')
            ->expected(2, 3);
    const std::vector<CLI::Option*> places{position, lla, utm, radar};
    for (CLI::Option* a : places)
      for (CLI::Option* b : places)
        if (a != b) a->excludes(b);
    char height_help[200];
    std::snprintf(height_help, sizeof height_help,
                  "put the camera this many metres above the ground below it (default %g without a position; "
                  "replaces the height of --position and --at-*)",
                  kDefaultViewHeight_m);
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
        ->check(int_in(1, kMaxSamples));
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
}

Eigen::Vector3d scene_up(const geo::GeoReference* georef) {
  return georef ? georef->up() : Eigen::Vector3d(0, 1, 0);
}

std::string georeference_sidecar(const ViewOptions& o) {
  if (!o.georef_file.empty()) return o.georef_file;
  if (o.scene.empty()) return "<scene>.georef.json";
  return std::filesystem::path(o.scene).replace_extension("").string() + ".georef.json";
}

std::unique_ptr<geo::GeoReference> load_georeference(const ViewOptions& o) {
  if (!o.georef_file.empty()) return std::make_unique<geo::GeoReference>(geo::GeoReference::load(o.georef_file));
  if (o.scene.empty())
    return std::make_unique<geo::GeoReference>(
        geo::GeoReference::parse_json(render::kDemoGeoreferenceJson, "<demo scene.georef.json>"));
  const std::string sidecar = georeference_sidecar(o);
  if (std::filesystem::exists(sidecar)) return std::make_unique<geo::GeoReference>(geo::GeoReference::load(sidecar));
  return nullptr;
}

void check_view_options(const ViewOptions& o, const geo::GeoReference* georef) {
  const int given = !o.position.empty() + !o.at_lla.empty() + !o.at_utm.empty() + !o.at_radar.empty();
  if (given > 1) throw CLI::ValidationError("--position", "give one of --position, --at-lla, --at-utm, --at-radar");
  if (!o.direction.empty() && vec3(o.direction, "--direction").norm() == 0)
    throw CLI::ValidationError("--direction", "must not be the zero vector");
  if (vec3(o.up, "--up").norm() == 0) throw CLI::ValidationError("--up", "must not be the zero vector");
  // An --up the user gave must define a roll; the default +y hint falls back
  // to another axis when looking straight up or down (Pose::set_direction).
  const bool up_given = vec3(o.up, "--up") != Eigen::Vector3d(0, 1, 0);
  if (up_given && !o.direction.empty() &&
      vec3(o.direction, "--direction").normalized().cross(vec3(o.up, "--up").normalized()).norm() < 1e-9)
    throw CLI::ValidationError("--up", "must not be parallel to --direction");
  if (!o.sun.empty() && std::fabs(o.sun[0]) > 360)
    throw CLI::ValidationError("--sun", "heading must be in [-360, 360] degrees");
  for (const auto& [v, name] : {std::pair{&o.position, "--position"}, std::pair{&o.look_at, "--look-at"},
                                std::pair{&o.eye_offset, "--eye-offset"}})
    if (!v->empty() && vec3(*v, name).cwiseAbs().maxCoeff() > render::kMaxCoordinate_m)
      throw CLI::ValidationError(name, "must be within 1e9 m of the scene origin on every axis");
  if (!o.position.empty() && !o.look_at.empty() && (vec3(o.position, "--position") - vec3(o.look_at, "--look-at")).norm() == 0)
    throw CLI::ValidationError("--look-at", "must differ from the camera position");
  if (!o.eye_offset.empty() && vec3(o.eye_offset, "--eye-offset").norm() > 1)
    throw CLI::ValidationError("--eye-offset", "must be within 1 m of the head centre");
  if (!o.at_lla.empty()) {
    const Eigen::Vector3d v = vec3(o.at_lla, "--at-lla");
    if (v.x() < -90 || v.x() > 90)
      throw CLI::ValidationError("--at-lla", "latitude must be in [-90, 90] degrees, got " + format_number(v.x()));
    if (v.y() < -180 || v.y() > 180)
      throw CLI::ValidationError("--at-lla", "longitude must be in [-180, 180] degrees, got " + format_number(v.y()));
    if (std::fabs(v.z()) > 1e5) throw CLI::ValidationError("--at-lla", "height must be within 100 km of the ellipsoid");
  }
  if (!o.at_radar.empty())
    for (double x : o.at_radar)
      if (!std::isfinite(x) || std::fabs(x) > 1e6)
        throw CLI::ValidationError("--at-radar", "must be finite metres within 1000 km of the radar");
  if (!o.sun.empty() && (o.sun[1] < -90 || o.sun[1] > 90))
    throw CLI::ValidationError("--sun", "needs a finite heading and an elevation in [-90, 90] degrees");
  for (const auto& [used, name] : {std::pair{!o.at_lla.empty(), "--at-lla"}, std::pair{!o.at_utm.empty(), "--at-utm"},
                                   std::pair{!o.at_radar.empty(), "--at-radar"},
                                   std::pair{!std::isnan(o.heading_deg), "--heading"}})
    if (used && !georef)
      throw CLI::ValidationError(name, "needs a georeferenced scene (" + georeference_sidecar(o) + ")");
  if (!o.at_radar.empty() && georef && !georef->radar().has_value())
    throw CLI::ValidationError("--at-radar", "the scene's georeference has no radar position");
  // The species gives the eye and its acceptance angle: with an eye file and
  // an explicit angle (or the .eye file's own angles) nothing reads it.
  if (!o.eye.species_file.empty()) {
    const bool file_angles = !o.eye_file.empty() && o.acceptance_rule.empty() && o.acceptance_deg == 0;
    const bool given_angle = (!o.eye_file.empty() || !o.eye_csv.empty() || !o.eye_directions.empty()) && o.acceptance_deg > 0;
    if (file_angles)
      throw CLI::ValidationError("--species", "has no effect with --eye-file, whose own acceptance angles are used "
                                              "(--acceptance-rule constant or local takes the species' angle)");
    if (given_angle)
      throw CLI::ValidationError("--species", "has no effect with --eye/--eye-file and --acceptance-deg");
  }
  if (!o.eye_file.empty() && (!std::isfinite(o.eye_scale_m_per_mm) || !(o.eye_scale_m_per_mm > 0)))
    throw CLI::ValidationError("--eye-scale-m-per-mm", "must be a finite number > 0");
}

LoadedScene load_scene(const ViewOptions& o) {
  LoadedScene out;
  // Everything that needs no scene is checked before it is generated or read.
  out.georef = load_georeference(o);
  check_view_options(o, out.georef.get());
  out.demo = o.scene.empty();
  out.path = out.demo ? demo_scene_dir(o.demo_triangles) + "/scene.obj" : o.scene;
  // Sidecars next to the scene: <stem>.skydome.json and <stem>.effects.json
  // (the demo's are generated with it).
  const std::filesystem::path stem = std::filesystem::path(out.path).replace_extension("");
  const Eigen::Vector3d up = scene_up(out.georef.get());
  const Eigen::Vector3d north = out.georef ? out.georef->direction_from_heading(0) : Eigen::Vector3d(0, 0, -1);
  // Effects: the scene's file, then the command-line overrides.
  const std::string effects_file = !o.effects_file.empty() ? o.effects_file : stem.string() + ".effects.json";
  std::optional<render::TextureFilter> declared_filter;
  if (!o.no_effects && (!o.effects_file.empty() || std::filesystem::exists(effects_file))) {
    const render::EffectsDeclaration d = render::load_effects(effects_file, up, north);
    out.effects = d.effects;
    declared_filter = d.texture_filter;
    out.effects_source = effects_file;
  }
  if (!o.sun.empty()) {
    render::SunLight sun = out.effects.sun.value_or(render::SunLight{});
    sun.direction = render::direction_from_heading_elevation(o.sun[0], o.sun[1], up, north);
    out.effects.sun = sun;
  }
  if (o.sun_ambient >= 0) {
    if (!out.effects.sun) throw CLI::ValidationError("--sun-ambient", "needs a sun (--sun or the effects file)");
    out.effects.sun->ambient = o.sun_ambient;
  }
  if (o.no_shadows) {
    if (!out.effects.sun) throw CLI::ValidationError("--no-shadows", "needs a sun (--sun or the effects file)");
    out.effects.sun->shadows = false;
  }
  if (o.haze_m != 0) {
    render::Haze haze = out.effects.haze.value_or(render::Haze{});
    haze.distance_m = o.haze_m;
    out.effects.haze = haze;
  }
  const std::string sky = o.skydome.empty() ? stem.string() + ".skydome.json" : o.skydome;
  if (out.demo) out.path = ensure_demo_scene(o.demo_triangles);  // the demo's skydome comes with it
  if (!o.no_skydome && std::filesystem::exists(sky))
    out.skydome = std::make_unique<render::Skydome>(render::load_skydome(sky, up, north));
  if (o.no_skydome) out.effects.skydome = false;
  if (o.no_skydome && !std::filesystem::exists(sky))
    out.notes.push_back("--no-skydome changes nothing: the scene has no skydome (" + sky + ")");
  if (!o.skydome.empty()) out.effects.skydome = true;  // an explicit --skydome FILE is meant to be seen

  render::SceneOptions so;
  so.axes = o.axes == "z-up"          ? render::AxisConvention::ZUpRightHanded
            : o.axes == "left-handed" ? render::AxisConvention::YUpLeftHanded
                                      : render::AxisConvention::YUpRightHanded;
  so.filter = !o.texture_filter.empty() ? render::parse_texture_filter(o.texture_filter) : render::TextureFilter::Bilinear;
  const auto t0 = std::chrono::steady_clock::now();
  out.scene = std::make_unique<render::Scene>(render::Scene::load_obj(out.path, so));
  if (declared_filter && o.texture_filter.empty()) out.scene->set_filter(*declared_filter);
  out.load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  malloc_trim(0);  // hand the loader's temporary memory back to the system
  return out;
}

void configure_renderer(render::Renderer& renderer, const LoadedScene& scene) {
  renderer.set_skydome(scene.skydome.get());
  renderer.set_effects(scene.effects);
}

render::CompoundEye make_eye(const ViewOptions& o) {
  const eye::Species species = load_species(o.eye);
  if (o.acceptance_deg < 0 || !std::isfinite(o.acceptance_deg))
    throw CLI::ValidationError("--acceptance-deg", "must be a positive number of degrees");
  if (o.acceptance_deg >= 180) throw CLI::ValidationError("--acceptance-deg", "must be less than 180 degrees");
  // The constant angle, and the local rule's value at the frontal ommatidium.
  const double acceptance = o.acceptance_deg > 0 ? o.acceptance_deg : species.acceptance_deg;
  std::optional<render::CompoundEye> made;
  if (!o.eye_file.empty()) {
    if (!std::isfinite(o.eye_scale_m_per_mm) || !(o.eye_scale_m_per_mm > 0))
      throw CLI::ValidationError("--eye-scale-m-per-mm", "must be a finite number > 0");
    made.emplace(render::load_eye_file_eye(o.eye_file, o.eye_scale_m_per_mm));
    // Default: the file's own acceptance column; --acceptance-deg or the constant rule replace it.
    if (o.acceptance_deg > 0 || o.acceptance_rule == "constant") made->set_acceptance_deg(acceptance);
  } else {
    std::vector<eye::Direction> dirs;
    if (!o.eye_directions.empty()) {
      dirs = o.eye_directions;
    } else if (!o.eye_csv.empty()) {
      dirs = eye::load_ommatidia_csv(o.eye_csv);
    } else {
      for (const auto& om : generate(o.eye, species).ommatidia) dirs.push_back({om.azimuth_deg, om.elevation_deg});
    }
    made.emplace(dirs, acceptance);
    if (!o.eye_offset.empty()) {
      const Eigen::Vector3d r = vec3(o.eye_offset, "--eye-offset");
      made->set_offset_m(1, r);
      made->set_offset_m(0, Eigen::Vector3d(-r.x(), r.y(), r.z()));
    }
  }
  render::CompoundEye& eye = *made;
  if (o.acceptance_rule == "local") {
    const std::string label = !o.eye_file.empty()          ? o.eye_file
                              : !o.eye_csv.empty()         ? o.eye_csv
                              : !o.eye_directions.empty()  ? std::string("<eye array>")
                                                           : std::string("<zone-model eye>");
    render::LocalAcceptance la;
    try {
      la = render::apply_local_acceptance(eye, acceptance);
    } catch (const InputError& e) {
      // The angle the user gave, scaled to the other ommatidia, is out of range.
      if (o.acceptance_deg > 0)
        throw CLI::ValidationError("--acceptance-deg", "as the local rule's frontal angle it gives, in " + label + ", " +
                                                           e.reason() + "; give a smaller angle");
      throw InputError(label, e.line(), e.field().empty() ? "--acceptance-rule" : e.field(), e.reason());
    }
    if (o.report)
      std::fprintf(stderr,
                 "beeview: local acceptance rule: acceptance = %.4g x interommatidial angle (frontal ommatidium: "
                 "%.4g deg -> %.4g deg); range %.3g..%.3g deg\n",
                 la.k, la.reference_spacing_deg, acceptance, la.min_acceptance_deg, la.max_acceptance_deg);
  }
  if (o.eye_layout != "auto") {
    try {
      eye.set_layout(render::parse_eye_layout(o.eye_layout));
    } catch (const InputError& e) {
      throw CLI::ValidationError("--eye-layout", e.reason());  // rows for a .eye eye
    }
  }
  return std::move(eye);
}

render::Sampler make_sampler(const ViewOptions& o) {
  const render::QualityPreset& p = render::quality_preset(o.quality, "--quality");
  if (o.samples < 0) throw InputError("", 0, "--samples", "must be at least 1");
  const render::SamplerKind kind = o.sampler.empty() ? p.sampler : render::parse_sampler_kind(o.sampler);
  return render::Sampler(kind, o.samples > 0 ? o.samples : p.requested_samples);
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
  if (!d)
    throw InputError("", 0, field,
                     std::string("no ground below the camera position") +
                         (field.rfind("--", 0) == 0 ? " (give --position x,y,z for scenes without ground)" : ""));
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
  double hag = o.height_above_ground_m;
  const bool hag_given = hag >= 0;
  char buf[200];
  auto replaced = [&](const char* option, double h_m) {
    std::snprintf(buf, sizeof buf, "--height-above-ground %g replaces the height %g m of %s", hag, h_m, option);
    note(buf);
  };
  if (!o.position.empty()) {
    p = vec3(o.position, "--position");
    if (hag_given) {
      std::snprintf(buf, sizeof buf, "--height-above-ground %g replaces the height of --position (%g along the up axis)",
                    hag, p.dot(scene_up(georef)));
      note(buf);
    }
  } else if (!o.at_lla.empty()) {
    const Eigen::Vector3d v = vec3(o.at_lla, "--at-lla");
    p = georef->scene_from_lla({v.x(), v.y(), v.z()});
    if (hag_given) replaced("--at-lla", v.z());
  } else if (!o.at_utm.empty()) {
    double h = 0;
    const geo::UtmPosition u = parse_at_utm(o.at_utm, h);
    p = georef->scene_from_lla(geo::lla_from_utm(u, h));
    if (hag_given) replaced("--at-utm", h);
  } else if (!o.at_radar.empty()) {
    p = georef->scene_from_radar(o.at_radar[0], o.at_radar[1], o.at_radar.size() > 2 ? o.at_radar[2] : 0);
    if (o.at_radar.size() == 2 && !hag_given) hag = kDefaultViewHeight_m;  // no height given: above the ground
    if (o.at_radar.size() > 2 && hag_given) replaced("--at-radar", o.at_radar[2]);
  } else {
    const Eigen::Vector3d c = (scene.bounds_min() + scene.bounds_max()) / 2;
    p = {o.scene.empty() ? 0.0 : c.x(), c.y(), o.scene.empty() ? 0.0 : c.z()};
    if (!hag_given) hag = kDefaultViewHeight_m;
  }
  // Named after what the user gave: the height, else the scene whose centre has no ground.
  if (hag >= 0) p = above_ground(scene, georef, p, hag, hag_given ? "--height-above-ground" : "--scene");
  pose.set_position(p);
  if (!o.look_at.empty())
    pose.look_at(vec3(o.look_at, "--look-at"), vec3(o.up, "--up"));
  else if (!o.direction.empty())
    pose.set_direction(vec3(o.direction, "--direction"), vec3(o.up, "--up"));
  else if (!std::isnan(o.heading_deg))
    pose.set_direction(georef->direction_from_heading(o.heading_deg), georef->up());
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
  std::string where;
  if (georef && o.position.empty()) {
    const geo::LatLonHeight lla = georef->lla_from_scene(p);
    std::snprintf(buf, sizeof buf, "lat %.6f, lon %.6f, h %.2f m", lla.lat_deg, lla.lon_deg, lla.height_m);
    where = buf;
  }
  if (o.height_above_ground_m >= 0 || (o.position.empty() && o.at_lla.empty() && o.at_utm.empty() &&
                                       (o.at_radar.empty() || o.at_radar.size() == 2))) {
    const double h = o.height_above_ground_m >= 0 ? o.height_above_ground_m : kDefaultViewHeight_m;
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

std::string fnv1a64_hex(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string eye_checksum(const render::CompoundEye& eye) {
  std::string bytes;
  for (int side = 0; side < 2; ++side) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "offset %.17g %.17g %.17g\n", eye.offset_m(side).x(), eye.offset_m(side).y(),
                  eye.offset_m(side).z());
    bytes += buf;
    for (const auto& om : eye.ommatidia(side)) {
      std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g %.17g %.17g\n", om.azimuth_deg, om.elevation_deg,
                    om.acceptance_deg, om.origin_m.x(), om.origin_m.y(), om.origin_m.z());
      bytes += buf;
    }
  }
  return fnv1a64_hex(bytes);
}

// A changed panorama, sky image or gradient changes the sampled colours;
// comparing whole textures would need the file names, which the skydome does
// not keep.
std::string skydome_checksum(const render::Skydome& sky, const Eigen::Vector3d& up) {
  std::string bytes;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", sky.centre().x(), sky.centre().y(),
                sky.centre().z(), sky.radius_m(), sky.bottom_m(), sky.top_m(), sky.heading0_deg());
  bytes += buf;
  const Eigen::Vector3d a = up.unitOrthogonal(), b = up.cross(a);
  for (int i = 0; i < 13; ++i)
    for (int k = 0; k < 7; ++k) {
      const double az = 2 * kPi * i / 13, el = kPi * (k - 3) / 8;
      const Eigen::Vector3d d = std::cos(el) * (std::cos(az) * a + std::sin(az) * b) + std::sin(el) * up;
      const render::Rgb c = sky.colour(sky.centre(), d);
      std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n", c.r, c.g, c.b);
      bytes += buf;
    }
  return fnv1a64_hex(bytes);
}

std::string describe_setup(const ViewOptions& o, const LoadedScene& scene, const render::Pose& pose,
                           const render::CompoundEye& eye, bool textures, bool effects) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int side = 0; side < 2; ++side)
    for (const auto& om : eye.ommatidia(side)) lo = std::min(lo, om.acceptance_deg), hi = std::max(hi, om.acceptance_deg);
  // Rounded to the printed digits, so that -0.00001 prints as 0.0000.
  const auto r4 = [](const Eigen::Vector3d& v) -> Eigen::Vector3d {
    Eigen::Vector3d r = (v * 1e4).array().round() / 1e4;
    return r + Eigen::Vector3d::Zero();  // + 0: no -0
  };
  const Eigen::Vector3d f = r4(pose.forward()), u = r4(pose.up());
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "; forward %.4f,%.4f,%.4f, up %.4f,%.4f,%.4f; eye %zu ommatidia, acceptance %.4g..%.4g deg, checksum %.8s",
                f.x(), f.y(), f.z(), u.x(), u.y(), u.z(), eye.size(), lo, hi, eye_checksum(eye).c_str());
  std::string line = describe_pose(o, pose, scene.georef.get()) + buf;
  if (textures) line += "; " + render::to_string(scene.scene->filter()) + " textures";
  if (effects) line += "; effects: " + render::describe(scene.effects);
  // The skydome loaded (--skydome, the scene's sidecar; none with --no-skydome).
  line += scene.skydome ? "; skydome checksum " + skydome_checksum(*scene.skydome, scene_up(scene.georef.get())).substr(0, 8)
                        : "; no skydome";
  return line;
}

}  // namespace beeview::app
