// Effects on demand: what a scene asks the renderer to simulate beyond
// "texture colour where the ray hits". The renderer resolves the declared set
// once per render into one of a small set of compiled kernels (template
// instantiations), so an effect that is not declared costs nothing: no
// branch, no shadow ray, no extra memory.
//
// The effects and where they are declared:
// * texture lookup nearest / bilinear / filtered: Scene::set_filter
//   (SceneOptions::filter); filtered = ray-cone filtering with mip-maps;
// * skydome (panorama wall + sky model: gradient or sky image): Effects::skydome
//   with Renderer::set_skydome;
// * per-ommatidium acceptance: the eye (its ommatidia's acceptance_deg differ);
// * sun: Lambert shading with shadow rays (Effects::sun; off by default,
//   because photogrammetry textures already contain their lighting);
// * distance haze (Effects::haze);
// * receptor signals instead of RGB (Effects::receptors; docs/receptors.md).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "beeview/render/texture.h"

namespace beeview::render {

struct SunLight {
  // Unit vector towards the sun, scene frame (any length > 0, normalised on use).
  Eigen::Vector3d direction{0, 1, 0};
  // Light on surfaces in shadow or facing away, as a fraction of direct sun, [0, 1].
  double ambient = 0.35;
  // Trace a shadow ray from every lit hit (false: Lambert shading only).
  bool shadows = true;
};

struct Haze {
  // Extinction distance (m, > 0): a surface at distance t keeps exp(-t / distance_m) of its colour.
  double distance_m = 2000;
  // Colour the haze tends to (linear RGB in [0, 1]).
  Rgb colour{0.80f, 0.86f, 0.95f};
};

// An affine map from the colour a ray finds (the texel, vertex colour or Kd,
// each in [0, 1], decoded from sRGB to linear (r, g, b) by the kernel) to
// three receptor signals: out_i = m[4i] r + m[4i+1] g + m[4i+2] b + m[4i+3], i = 0, 1, 2.
// Receptor catches are linear in reflectance, so a spectral model of a
// material that is linear in its RGB texture (docs/receptors.md) is one such
// map per material, and the renderer integrates the cones as it does RGB.
struct ReceptorMap {
  std::array<float, 12> m{};
};

// The maps of one render: one per scene material (Scene::materials() order),
// one for the skydome's panorama wall (and the ground below it), one for
// the sky above it, the background colour and the haze colour.
struct ReceptorMaps {
  std::vector<ReceptorMap> materials;
  ReceptorMap wall, sky;
};

struct Effects {
  // With a skydome set on the renderer, rays that miss the scene see it
  // (false: they see the background colour even if a skydome is set).
  bool skydome = true;
  std::optional<SunLight> sun;
  std::optional<Haze> haze;
  // Receptor signals instead of RGB: every colour goes through its map, so
  // render() returns three receptor signals per ommatidium in the Rgb
  // fields r, g, b (bee views only; not with the filtered texture lookup).
  std::optional<ReceptorMaps> receptors;
};

// A scene's declaration, as read from its effects file (see load_effects).
struct EffectsDeclaration {
  Effects effects;
  std::optional<TextureFilter> texture_filter;  // empty: not declared (the scene's default)
};

// Reads an effects JSON file ("<scene>.effects.json" next to a scene):
//   {"texture_filter": "nearest" | "bilinear" | "filtered",
//    "skydome": true | false,
//    "sun": {"heading_deg": H, "elevation_deg": E, "ambient": A, "shadows": true},
//    "haze": {"distance_m": D, "colour": [r, g, b]}}
// Every key is optional; keys starting with "_" are comments; other keys are
// errors. The sun's heading (degrees clockwise from north, any value) and
// elevation ([-90, 90]) become a scene direction with `up` and `north` (unit
// scene vectors, e.g. from the georeference). Errors name the file and field.
EffectsDeclaration load_effects(const std::string& path, const Eigen::Vector3d& up, const Eigen::Vector3d& north);

// Unit scene vector towards heading_deg (clockwise from north) and
// elevation_deg above the horizon.
Eigen::Vector3d direction_from_heading_elevation(double heading_deg, double elevation_deg, const Eigen::Vector3d& up,
                                                 const Eigen::Vector3d& north);

// Throws InputError (field "effects.<name>") for non-finite or out-of-range values.
void validate(const Effects& effects);

// "skydome, sun (shadows), haze 2000 m" style summary (for logs and reports).
std::string describe(const Effects& effects);

}  // namespace beeview::render
