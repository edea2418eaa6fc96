#include "beeview/session/view_setup.h"

#include "beeview/geo/solar_position.h"

#include <malloc.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "beeview/core/input_error.h"
#include "beeview/eyemodel/ommatidia_csv.h"
#include "beeview/render/quality.h"
#include "beeview/session/demo_cache.h"
#include "beeview/session/gltf_view.h"
#include "beeview/session/pose.h"

namespace beeview::session {

namespace {
terrain::TerrainOptions terrain_options(const ViewOptions& o) {
  terrain::TerrainOptions t;
  t.dem = *o.dem;
  t.ortho = o.ortho;
  return t;
}

// A DEM's georeference, with the radar of a sidecar (whose origin the DEM's
// replaces: the scene frame is the DEM's).
std::unique_ptr<geo::GeoReference> terrain_georeference(const ViewOptions& o, const terrain::TerrainInfo& info) {
  const geo::GeoReference g = terrain::terrain_georeference(info);
  const std::string sidecar = georeference_sidecar(o);
  std::optional<geo::LatLonHeight> radar;
  if (o.georef_file || std::filesystem::exists(sidecar)) radar = geo::GeoReference::load_radar(sidecar);
  return std::make_unique<geo::GeoReference>(g.origin(), g.scene_to_enu(), radar);
}
}  // namespace

std::unique_ptr<geo::GeoReference> load_georeference(const ViewOptions& o) {
  if (o.dem) {
    const terrain::TerrainInfo info = terrain::inspect_terrain(terrain_options(o));
    // A place outside the DEM fails before the (possibly long) load.
    bool has_h = false;
    if (o.at_crs && !terrain::over_dem(info, parse_at_crs(*o.at_crs, has_h))) {
      const terrain::RasterSummary& d = info.dem;
      const std::string crs = d.crs_code.empty() ? d.crs_name : d.crs_code;
      throw OptionError("--at-crs", "the point " + o.at_crs->substr(o.at_crs->find(',') + 1) + " is outside the DEM " +
                                        *o.dem + " (which covers x " + format_number(d.min_x) + " to " +
                                        format_number(d.max_x) + ", y " + format_number(d.min_y) + " to " +
                                        format_number(d.max_y) + " in " + crs +
                                        "; x is the easting or longitude, y the northing or latitude)");
    }
    return terrain_georeference(o, info);
  }
  if (o.georef_file) return std::make_unique<geo::GeoReference>(geo::GeoReference::load(*o.georef_file));
  if (!o.scene)
    return std::make_unique<geo::GeoReference>(
        geo::GeoReference::parse_json(render::kDemoGeoreferenceJson, "<demo scene.georef.json>"));
  const std::string sidecar = georeference_sidecar(o);
  if (std::filesystem::exists(sidecar)) return std::make_unique<geo::GeoReference>(geo::GeoReference::load(sidecar));
  return nullptr;
}

LoadedScene load_scene(const ViewOptions& o, const MessageSink& messages) {
  LoadedScene out;
  // Everything that needs no scene is checked before it is generated or read.
  out.georef = load_georeference(o);
  check_view_options(o, out.georef.get());
  out.demo = !o.scene && !o.dem;
  out.path = out.demo ? demo_scene_dir(o.demo_triangles) + "/scene.obj" : o.dem ? *o.dem : *o.scene;
  // Sidecars next to the scene: <stem>.skydome.json and <stem>.effects.json
  // (the demo's are generated with it).
  const std::filesystem::path stem = std::filesystem::path(out.path).replace_extension("");
  const Eigen::Vector3d up = scene_up(out.georef.get());
  const Eigen::Vector3d north = out.georef ? out.georef->direction_from_heading(0) : Eigen::Vector3d(0, 0, -1);
  // Effects: the scene's file, then the command-line overrides.
  const std::string effects_file = o.effects_file.value_or(stem.string() + ".effects.json");
  std::optional<render::TextureFilter> declared_filter;
  if (!o.no_effects && (o.effects_file || std::filesystem::exists(effects_file))) {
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
  if (o.time) {
    // The sun at the scene's origin (within a few km the direction changes by
    // well under the sun's 0.5 deg diameter: ~0.009 deg per km).
    const geo::UtcTime t = geo::parse_utc_time(*o.time, "", 0, "--time");
    const geo::LatLonHeight at = out.georef->origin();
    const geo::SolarPosition sp = geo::solar_position(geo::julian_day(t), at.lat_deg, at.lon_deg, at.height_m);
    render::SunLight sun = out.effects.sun.value_or(render::SunLight{});
    sun.direction = render::direction_from_heading_elevation(sp.azimuth_deg, sp.elevation_deg, up, north);
    out.effects.sun = sun;
    char buf[200];
    std::snprintf(buf, sizeof buf, "the sun at %s: azimuth %.2f deg, elevation %.2f deg (NREL SPA at the scene's origin)%s",
                  geo::format_utc_time(t).c_str(), sp.azimuth_deg, sp.elevation_deg,
                  sp.elevation_deg < 0 ? "; below the horizon: only the ambient light is left" : "");
    out.notes.push_back(buf);
  }
  if (o.sun_ambient) {
    if (!out.effects.sun) throw OptionError("--sun-ambient", "needs a sun (--sun or the effects file)");
    out.effects.sun->ambient = *o.sun_ambient;
  }
  if (o.no_shadows) {
    if (!out.effects.sun) throw OptionError("--no-shadows", "needs a sun (--sun or the effects file)");
    out.effects.sun->shadows = false;
  }
  if (o.haze_m) {
    render::Haze haze = out.effects.haze.value_or(render::Haze{});
    haze.distance_m = *o.haze_m;
    out.effects.haze = haze;
  }
  const std::string sky = o.skydome.value_or(stem.string() + ".skydome.json");
  if (out.demo) out.path = ensure_demo_scene(o.demo_triangles, messages);  // the demo's skydome comes with it
  if (!o.no_skydome && std::filesystem::exists(sky))
    out.skydome = std::make_unique<render::Skydome>(render::load_skydome(sky, up, north));
  if (o.no_skydome) out.effects.skydome = false;
  if (o.no_skydome && !std::filesystem::exists(sky))
    out.notes.push_back("--no-skydome changes nothing: the scene has no skydome (" + sky + ")");
  if (o.skydome) out.effects.skydome = true;  // an explicit --skydome FILE is meant to be seen

  render::SceneOptions so;
  so.axes = o.axes == "z-up"          ? render::AxisConvention::ZUpRightHanded
            : o.axes == "left-handed" ? render::AxisConvention::YUpLeftHanded
                                      : render::AxisConvention::YUpRightHanded;
  so.filter = o.texture_filter ? render::parse_texture_filter(*o.texture_filter) : render::TextureFilter::Bilinear;
  const auto t0 = std::chrono::steady_clock::now();
  if (o.dem) {
    terrain::Terrain t = terrain::load_terrain(terrain_options(o), messages);
    out.scene = std::make_unique<render::Scene>(std::move(t.scene));
    out.scene->set_filter(so.filter);
    out.terrain = std::move(t.info);
    out.notes.push_back("terrain: " + out.terrain->heights);
  } else if (render::is_gltf_path(out.path)) {
    load_gltf_scene(o, so, out);  // gltf_view.cpp
  } else {
    // OBJ or PLY by the extension: .ply (any case) is PLY, anything else OBJ.
    std::string ext = std::filesystem::path(out.path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    out.scene = std::make_unique<render::Scene>(ext == ".ply" ? render::Scene::load_ply(out.path, so)
                                                              : render::Scene::load_obj(out.path, so));
  }
  if (declared_filter && !o.texture_filter) out.scene->set_filter(*declared_filter);
  out.load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  malloc_trim(0);  // hand the loader's temporary memory back to the system
  return out;
}

void configure_renderer(render::Renderer& renderer, const LoadedScene& scene) {
  renderer.set_background(kDefaultBackground);
  renderer.set_skydome(scene.skydome.get());
  renderer.set_effects(scene.effects);
}

render::CompoundEye make_eye(const ViewOptions& o, const MessageSink& messages,
                             std::optional<render::CompoundEye> from_gltf, const std::string& gltf_label) {
  const eye::Species species = load_species(o.eye);
  if (o.acceptance_deg && !(*o.acceptance_deg > 0 && std::isfinite(*o.acceptance_deg)))
    throw OptionError("--acceptance-deg", "must be a positive number of degrees");
  if (o.acceptance_deg && *o.acceptance_deg >= 180) throw OptionError("--acceptance-deg", "must be less than 180 degrees");
  // The constant angle, and the local rule's value at the frontal ommatidium.
  const double acceptance = o.acceptance_deg.value_or(species.acceptance_deg);
  std::optional<render::CompoundEye> made;
  if (from_gltf) {
    made = std::move(from_gltf);
    if (o.acceptance_deg || o.acceptance_rule == "constant") made->set_acceptance_deg(acceptance);
  } else if (o.eye_file) {
    if (!std::isfinite(o.eye_scale_m_per_mm) || !(o.eye_scale_m_per_mm > 0))
      throw OptionError("--eye-scale-m-per-mm", "must be a finite number > 0");
    made.emplace(render::load_eye_file_eye(*o.eye_file, o.eye_scale_m_per_mm));
    // Default: the file's own acceptance column; --acceptance-deg or the constant rule replace it.
    if (o.acceptance_deg || o.acceptance_rule == "constant") made->set_acceptance_deg(acceptance);
  } else {
    std::vector<eye::Direction> dirs;
    if (!o.eye_directions.empty()) {
      dirs = o.eye_directions;
    } else if (o.eye_csv) {
      dirs = eye::load_ommatidia_csv(*o.eye_csv);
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
    const std::string label = !gltf_label.empty()         ? gltf_label
                              : o.eye_file                ? *o.eye_file
                              : o.eye_csv                 ? *o.eye_csv
                              : !o.eye_directions.empty() ? std::string("<eye array>")
                                                          : std::string("<zone-model eye>");
    render::LocalAcceptance la;
    try {
      la = render::apply_local_acceptance(eye, acceptance);
    } catch (const InputError& e) {
      // The angle the user gave, scaled to the other ommatidia, is out of range.
      if (o.acceptance_deg)
        throw OptionError("--acceptance-deg", "as the local rule's frontal angle it gives, in " + label + ", " +
                                                           e.reason() + "; give a smaller angle");
      throw InputError(label, e.line(), e.field().empty() ? "--acceptance-rule" : e.field(), e.reason());
    }
    if (messages) {
      char buf[240];
      std::snprintf(buf, sizeof buf,
                    "local acceptance rule: acceptance = %.4g x interommatidial angle (frontal ommatidium: "
                    "%.4g deg -> %.4g deg); range %.3g..%.3g deg",
                    la.k, la.reference_spacing_deg, acceptance, la.min_acceptance_deg, la.max_acceptance_deg);
      messages(buf);
    }
  }
  if (o.eye_layout != "auto") {
    try {
      eye.set_layout(render::parse_eye_layout(o.eye_layout));
    } catch (const InputError& e) {
      throw OptionError("--eye-layout", e.reason());  // rows for a .eye eye
    }
  }
  return std::move(eye);
}

render::Sampler make_sampler(const ViewOptions& o) {
  const render::QualityPreset& p = render::quality_preset(o.quality, "--quality");
  if (o.samples && *o.samples < 1) throw OptionError("--samples", "must be at least 1");
  const render::SamplerKind kind = o.sampler ? render::parse_sampler_kind(*o.sampler) : p.sampler;
  return render::Sampler(kind, o.samples.value_or(p.requested_samples));
}

}  // namespace beeview::session
