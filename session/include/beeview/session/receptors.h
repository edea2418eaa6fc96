// beeview session: what the bee's photoreceptors catch (docs/receptors.md).
// The species' receptor curves, the illuminant, the adapting spectrum and a
// scene's spectra (<scene>.spectra.json or --spectra) become one affine map
// per material from the colour a ray finds to the receptors' von Kries-adapted
// catches q_i = Q_i / Q_i,adapt (render::ReceptorMaps); the renderer integrates
// the acceptance cones through them; excitations and the colour hexagon follow.
//
// Materials (R = reflectance, 300-700 nm):
// * a measured reflectance ("reflectance": CSV): R itself (the texture, if
//   any, is not seen by the receptors);
// * otherwise the RGB model R = r B_r + g B_g + b B_b + u U, with (r, g, b) the
//   texel (vertex colour, Kd), B_* a partition of unity over 390-700 nm
//   (rgb_basis), U the UV band below 400 nm (uv_basis) and u the material's
//   "uv" or uv_fraction x (r + g + b) / 3.
// The sky: its pixel's luminance times the sky's radiance spectrum (the
// spectra file's "sky", else the illuminant times (560 nm / lambda)^4,
// Rayleigh scattering), scaled so that a white pixel gives the longest-wave
// receptor the catch of a white reflector. The panorama wall: the RGB model.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "beeview/render/compound_eye.h"
#include "beeview/render/renderer.h"
#include "beeview/render/scene.h"
#include "beeview/session/view_options.h"
#include "beeview/spectral/receptors.h"
#include "beeview/spectral/spectrum.h"

namespace beeview::session {

// One material of a spectra file.
struct MaterialSpectrum {
  std::optional<spectral::Spectrum> reflectance;  // measured reflectance (excludes uv and uv_fraction)
  std::optional<double> uv;                       // RGB model: UV reflectance u, [0, 1]
  std::optional<double> uv_fraction;              // RGB model: u = uv_fraction x mean(r, g, b), [0, 1]
  int line = 0;                                   // of its key in the file
};

// A scene's spectra file:
//   {"materials": {"NAME": {"reflectance": "file.csv"} | {"uv": U} | {"uv_fraction": F}},
//    "sky": {"radiance": "sky.csv"}, "uv_fraction": F}
// CSV paths are relative to the file's folder; reflectances are
// `wavelength_nm,reflectance` in [0, 1], the sky `wavelength_nm,radiance` >= 0.
struct SpectraFile {
  std::string path;
  std::map<std::string, MaterialSpectrum> materials;
  std::optional<spectral::Spectrum> sky_radiance;
  std::optional<double> uv_fraction;  // for materials without their own
};

// Reads a spectra file; throws InputError naming the file (the CSV), line and field.
SpectraFile load_spectra_file(const std::string& path);

// The default UV fraction of the RGB model (docs/receptors.md: natural
// surfaces reflect less in the UV than in the visible).
inline constexpr double kDefaultUvFraction = 0.25;

// The RGB model's basis spectra: channel 0 (r), 1 (g), 2 (b); with uv_basis()
// they sum to 1 at every wavelength.
spectral::Spectrum rgb_basis(int channel);
spectral::Spectrum uv_basis();
// The default sky radiance: illuminant x (560 / lambda)^4.
spectral::Spectrum default_sky_radiance(const spectral::Spectrum& illuminant);

// Everything that needs no scene: checked before the scene is read.
struct ReceptorInputs {
  std::vector<spectral::Receptor> receptors;
  std::vector<int> hexagon_order;         // hexagon_order(receptors)
  spectral::Spectrum illuminant;
  spectral::Spectrum adapting;            // the adapting reflectance (white unless --adapt-to)
  std::string illuminant_name, adapting_name;
  std::optional<SpectraFile> spectra;     // the scene's, if any
  std::string species_label;
};

// The species' receptors (o.eye), the illuminant (o.illuminant: d65 by
// default), the adapting spectrum (o.adapt_to) and the spectra file
// (o.spectra_file, else spectra_sidecar if it exists). Throws InputError /
// OptionError (e.g. a species without receptors names --species).
ReceptorInputs load_receptor_inputs(const ViewOptions& o, const std::string& spectra_sidecar);

// The maps of a loaded scene: one pass per three receptors (the renderer
// maps to three signals at a time). Throws InputError naming the spectra
// file, line and material for a material the scene does not have.
struct ReceptorSetup {
  ReceptorInputs inputs;
  std::vector<double> q_adapt;               // Q_i of the adapting spectrum (the catches' unit)
  std::vector<render::ReceptorMaps> passes;  // receptors 3p, 3p+1, 3p+2 in pass p
};
ReceptorSetup make_receptor_setup(ReceptorInputs inputs, const render::Scene& scene);

// Per ommatidium (CompoundEye order), per receptor.
struct ReceptorSignals {
  std::vector<std::string> names;
  std::vector<std::vector<double>> q, e;   // adapted catches, excitations E = q / (q + 1)
  std::vector<double> hex_x, hex_y;        // Chittka's hexagon (three receptors; else empty)
};

// Renders the passes with `renderer`'s scene, skydome, effects and
// background (a copy of it is given each pass's maps).
ReceptorSignals render_receptors(const render::Renderer& renderer, const ReceptorSetup& setup,
                                 const render::CompoundEye& eye, const render::Sampler& sampler,
                                 const render::Pose& pose, render::Renderer::EyeStats* stats = nullptr);

// The agent file's receptor columns: q_<name>..., e_<name>..., and hex_x,
// hex_y for three receptors.
render::AgentColumns receptor_agent_columns(const ReceptorSignals& signals);
// The receptors' names in the species' order.
std::vector<std::string> receptor_names(const ReceptorInputs& inputs);
// <scene>.spectra.json next to the scene (the DEM; the demo world's folder).
std::string spectra_sidecar(const ViewOptions& o);

// "receptors uv, blue, green of ... under d65, adapted to white, ..." for logs.
std::string describe(const ReceptorSetup& setup);

}  // namespace beeview::session
