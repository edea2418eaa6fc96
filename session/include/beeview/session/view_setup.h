// beeview session: one view set up from ViewOptions. The scene with its
// sidecars (georeference, skydome, effects), the eye, the sampler and the
// camera pose, as `beeview render`, the benchmarks, flights, seasons and
// Python's Renderer build them. Errors are InputError naming the file, or
// OptionError naming the option.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "beeview/geo/georeference.h"
#include "beeview/render/camera.h"
#include "beeview/render/compound_eye.h"
#include "beeview/render/effects.h"
#include "beeview/render/gltf.h"
#include "beeview/render/renderer.h"
#include "beeview/render/sampler.h"
#include "beeview/render/scene.h"
#include "beeview/render/skydome.h"
#include "beeview/session/messages.h"
#include "beeview/session/view_options.h"
#include "beeview/terrain/terrain.h"

namespace beeview::session {

struct LoadedScene {
  std::unique_ptr<render::Scene> scene;
  std::unique_ptr<render::Skydome> skydome;   // null: none
  std::unique_ptr<geo::GeoReference> georef;  // null: the scene has no sidecar
  std::string path;                            // the scene file read (OBJ, PLY, glTF; the DEM for a terrain)
  std::optional<terrain::TerrainInfo> terrain;  // what the DEM and orthophoto hold (a terrain scene)
  double load_s = 0;                           // seconds spent reading it
  bool demo = false;                           // the cached demo terrain
  render::Effects effects;         // declared by the scene's effects file and the options
  std::string effects_source;      // the effects file used, or empty
  std::vector<std::string> notes;  // what the user should know (an option that changes nothing here)
  bool gltf = false;                             // a glTF scene (gltf_view.h) ...
  std::vector<render::GltfCamera> gltf_cameras;  // ... and its cameras
};

// Loads the scene and its sidecars. Checks every option first
// (check_view_options), then the georeference, skydome and effects sidecars,
// and only then generates (demo; `messages` hears about it) or reads the scene.
LoadedScene load_scene(const ViewOptions& o, const MessageSink& messages = {});
// The colour of rays that hit nothing (without a skydome): `beeview render`'s
// --background default, also for flights, seasons, the benchmarks and Python.
inline constexpr render::Rgb kDefaultBackground{0.62f, 0.76f, 0.94f};
// Gives the renderer the loaded scene's skydome and declared effects, and
// kDefaultBackground (set another background after this call).
void configure_renderer(render::Renderer& renderer, const LoadedScene& scene);

// The scene's georeference without loading the scene: the demo world's, a
// DEM's (from its CRS and geotransform: ENU at its centre; a radar in
// georef_file or <dem>.georef.json is added), else the georef_file or
// <scene>.georef.json if present; null if there is none. Throws InputError
// naming the file.
std::unique_ptr<geo::GeoReference> load_georeference(const ViewOptions& o);

// The eye: eye_file (.eye, both eyes), else eye_csv, eye_directions or the
// species' zone model; acceptance angles by acceptance_rule and
// acceptance_deg; layout by eye_layout. `messages` hears the local rule's
// calibration (its factor k and the range of angles it gives).
// from_gltf: an eye made elsewhere (a glTF camera's, gltf_view.h), to which
// acceptance_deg, acceptance_rule and eye_layout apply as to a .eye eye;
// `label` names its file.
render::CompoundEye make_eye(const ViewOptions& o, const MessageSink& messages = {},
                             std::optional<render::CompoundEye> from_gltf = std::nullopt,
                             const std::string& label = "");
// The sampler of quality, samples and sampler (render/quality.h: one table
// of presets, with their measured error and time in docs/renderer.md).
render::Sampler make_sampler(const ViewOptions& o);

}  // namespace beeview::session
