#include "beeview/session/receptors.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "beeview/core/input_error.h"
#include "beeview/core/json_reader.h"
#include "beeview/session/demo_cache.h"
#include "beeview/session/eye_options.h"
#include "beeview/spectral/illuminant.h"

namespace beeview::session {

namespace {

// Linear ramp from 0 at a to 1 at b (a < b).
double ramp(double l, double a, double b) { return std::clamp((l - a) / (b - a), 0.0, 1.0); }

std::string resolve(const std::string& dir, const std::string& file) {
  if (file.empty() || file[0] == '/' || dir.empty()) return file;
  return dir + "/" + file;
}

}  // namespace

spectral::Spectrum uv_basis() {
  return spectral::Spectrum::from_function([](double l) { return 1.0 - ramp(l, 390, 410); });
}

spectral::Spectrum rgb_basis(int channel) {
  // Blue 390/410-470/510 nm, green 470/510-560/600 nm, red 560/600-700 nm,
  // crossing linearly: with the UV band they sum to 1 at every wavelength.
  return spectral::Spectrum::from_function([channel](double l) {
    const double b = ramp(l, 390, 410) * (1.0 - ramp(l, 470, 510));
    const double g = ramp(l, 470, 510) * (1.0 - ramp(l, 560, 600));
    const double r = ramp(l, 560, 600);
    return channel == 0 ? r : channel == 1 ? g : b;
  });
}

spectral::Spectrum default_sky_radiance(const spectral::Spectrum& illuminant) {
  spectral::Spectrum s;
  for (int i = 0; i < spectral::kSamples; ++i) {
    const double l = spectral::kMinWavelength_nm + i;
    s[i] = illuminant[i] * std::pow(560.0 / l, 4);
  }
  return s;
}

SpectraFile load_spectra_file(const std::string& path) {
  const JsonReader doc = JsonReader::load(path);
  const JsonObject root = doc.root({"materials", "sky", "uv_fraction"}, "a spectra file");
  const std::string dir = std::filesystem::path(path).parent_path().string();
  SpectraFile out;
  out.path = path;
  if (root.has("uv_fraction")) out.uv_fraction = root.number("uv_fraction", JsonRange::closed(0, 1));
  if (root.has("sky")) {
    const JsonObject sky = root.object("sky", {"radiance"});
    const std::string file = resolve(dir, sky.string("radiance"));
    if (!std::filesystem::is_regular_file(file)) sky.fail("radiance", "no such file: " + file);
    out.sky_radiance = spectral::load_spectrum_csv(file, "radiance", {0.0, std::nullopt});
    if (!(out.sky_radiance->max() > 0)) sky.fail("radiance", file + " is zero at every wavelength in 300-700 nm");
  }
  if (root.has("materials")) {
    const nlohmann::json& mats = root.json().at("materials");
    if (!mats.is_object()) root.fail("materials", "must be an object {\"NAME\": {...}}");
    JsonKeys names;
    for (auto it = mats.begin(); it != mats.end(); ++it) names.push_back(it.key());
    const JsonObject m = root.object("materials", names);
    for (const std::string& name : names) {
      const JsonObject e = m.object(name.c_str(), {"reflectance", "uv", "uv_fraction"});
      MaterialSpectrum ms;
      ms.line = m.line_of(name.c_str());
      const int given = e.has("reflectance") + e.has("uv") + e.has("uv_fraction");
      if (given != 1)
        m.fail(name.c_str(), "give one of reflectance (a CSV file), uv (the RGB model's UV reflectance) or "
                             "uv_fraction, not " + std::to_string(given));
      if (e.has("reflectance")) {
        const std::string file = resolve(dir, e.string("reflectance"));
        if (!std::filesystem::is_regular_file(file)) e.fail("reflectance", "no such file: " + file);
        ms.reflectance = spectral::load_spectrum_csv(file, "reflectance", {0.0, 1.0});
      }
      if (e.has("uv")) ms.uv = e.number("uv", JsonRange::closed(0, 1));
      if (e.has("uv_fraction")) ms.uv_fraction = e.number("uv_fraction", JsonRange::closed(0, 1));
      out.materials[name] = std::move(ms);
    }
  }
  return out;
}

ReceptorInputs load_receptor_inputs(const ViewOptions& o, const std::string& spectra_sidecar) {
  ReceptorInputs in;
  const eye::Species species = load_species(o.eye);
  in.species_label = o.eye.species_file.value_or("the built-in honeybee");
  if (species.receptors.empty())
    throw OptionError("--species", in.species_label + " declares no photoreceptors: add a \"receptors\" list "
                                   "(data/species/README.md)");
  in.receptors = spectral::make_receptors(species.receptors, in.species_label);
  in.hexagon_order = spectral::hexagon_order(in.receptors);
  in.illuminant_name = o.illuminant.value_or("d65");
  in.illuminant = spectral::illuminant_by_name(in.illuminant_name, "--illuminant");
  in.adapting = spectral::Spectrum::constant(1.0);
  in.adapting_name = "white";
  if (o.adapt_to) {
    if (o.adapt_to->empty()) throw OptionError("--adapt-to", "is empty: a reflectance CSV file (wavelength_nm,reflectance)");
    in.adapting = spectral::load_spectrum_csv(*o.adapt_to, "reflectance", {0.0, 1.0});
    in.adapting_name = *o.adapt_to;
  }
  for (std::size_t i = 0; i < in.receptors.size(); ++i)
    if (!(spectral::sum_product(in.adapting, in.receptors[i].sensitivity, in.illuminant) > 0))
      throw OptionError(o.adapt_to ? "--adapt-to" : "--illuminant",
                        "the adapting spectrum gives receptor '" + in.receptors[i].name +
                            "' no catch (zero under the illuminant where it is sensitive)");
  const std::string file = o.spectra_file.value_or(spectra_sidecar);
  if (o.spectra_file || (!file.empty() && std::filesystem::exists(file))) in.spectra = load_spectra_file(file);
  return in;
}

ReceptorSetup make_receptor_setup(ReceptorInputs inputs, const render::Scene& scene) {
  ReceptorSetup s;
  const auto& rec = inputs.receptors;
  const std::size_t n = rec.size();
  const spectral::Spectrum& light = inputs.illuminant;
  for (const auto& r : rec) s.q_adapt.push_back(spectral::sum_product(inputs.adapting, r.sensitivity, light));

  // Every material named in the spectra file must be in the scene.
  if (inputs.spectra)
    for (const auto& entry : inputs.spectra->materials) {
      const std::string& name = entry.first;
      const MaterialSpectrum& ms = entry.second;
      const bool found = std::any_of(scene.materials().begin(), scene.materials().end(),
                                     [&](const render::Material& m) { return m.name == name; });
      if (!found) {
        std::string known;
        for (const auto& m : scene.materials()) known += (known.empty() ? "" : ", ") + ("'" + m.name + "'");
        throw InputError(inputs.spectra->path, ms.line, "materials." + name,
                         "the scene has no material '" + name + "' (its materials: " + known + ")");
      }
    }
  const double default_uvf =
      inputs.spectra && inputs.spectra->uv_fraction ? *inputs.spectra->uv_fraction : kDefaultUvFraction;
  const spectral::Spectrum basis[3] = {rgb_basis(0), rgb_basis(1), rgb_basis(2)};
  const spectral::Spectrum uvb = uv_basis();

  // Row k of a map for receptor i (q units): RGB model or measured reflectance.
  auto rgb_row = [&](std::size_t i, float* row, std::optional<double> uv, double uvf) {
    const double qa = s.q_adapt[i];
    const double cu = spectral::sum_product(uvb, rec[i].sensitivity, light) / qa;
    for (int c = 0; c < 3; ++c) {
      double v = spectral::sum_product(basis[c], rec[i].sensitivity, light) / qa;
      if (!uv) v += uvf / 3.0 * cu;
      row[c] = static_cast<float>(v);
    }
    row[3] = uv ? static_cast<float>(*uv * cu) : 0.0f;
  };
  // The sky: luminance x radiance, a white pixel giving the longest-wave
  // receptor a white reflector's catch.
  const spectral::Spectrum sky_l = inputs.spectra && inputs.spectra->sky_radiance ? *inputs.spectra->sky_radiance
                                                                                  : default_sky_radiance(light);
  const std::size_t longest = static_cast<std::size_t>(inputs.hexagon_order.back());
  const double sky_long = spectral::sum_product(sky_l, rec[longest].sensitivity);
  if (!(sky_long > 0))
    throw InputError(inputs.spectra && inputs.spectra->sky_radiance ? inputs.spectra->path : inputs.species_label, 0,
                     inputs.spectra && inputs.spectra->sky_radiance ? "sky.radiance" : "receptors",
                     "the sky's radiance gives receptor '" + rec[longest].name +
                         "' no catch: it is zero wherever the receptor is sensitive");
  const double sky_scale = spectral::sum_product(light, rec[longest].sensitivity) / sky_long;
  constexpr double kLuma[3] = {0.2126, 0.7152, 0.0722};  // Rec. 709 luminance of linear RGB

  for (std::size_t p = 0; p * 3 < n; ++p) {
    render::ReceptorMaps maps;
    maps.materials.resize(scene.materials().size());
    for (int k = 0; k < 3; ++k) {
      const std::size_t i = p * 3 + static_cast<std::size_t>(k);
      if (i >= n) continue;  // an unused channel: zero
      for (std::size_t m = 0; m < scene.materials().size(); ++m) {
        float* row = &maps.materials[m].m[4 * k];
        const MaterialSpectrum* ms = nullptr;
        if (inputs.spectra) {
          const auto it = inputs.spectra->materials.find(scene.materials()[m].name);
          if (it != inputs.spectra->materials.end()) ms = &it->second;
        }
        if (ms && ms->reflectance) {
          row[3] = static_cast<float>(spectral::sum_product(*ms->reflectance, rec[i].sensitivity, light) / s.q_adapt[i]);
        } else {
          rgb_row(i, row, ms ? ms->uv : std::nullopt, ms && ms->uv_fraction ? *ms->uv_fraction : default_uvf);
        }
      }
      rgb_row(i, &maps.wall.m[4 * k], std::nullopt, default_uvf);
      const double ks = sky_scale * spectral::sum_product(sky_l, rec[i].sensitivity) / s.q_adapt[i];
      for (int c = 0; c < 3; ++c) maps.sky.m[4 * k + c] = static_cast<float>(kLuma[c] * ks);
    }
    s.passes.push_back(std::move(maps));
  }
  s.inputs = std::move(inputs);
  return s;
}

ReceptorSignals render_receptors(const render::Renderer& renderer, const ReceptorSetup& setup,
                                 const render::CompoundEye& eye, const render::Sampler& sampler,
                                 const render::Pose& pose, render::Renderer::EyeStats* stats) {
  const auto& rec = setup.inputs.receptors;
  ReceptorSignals out;
  for (const auto& r : rec) out.names.push_back(r.name);
  out.q.assign(eye.size(), std::vector<double>(rec.size(), 0.0));
  render::Renderer::EyeStats total;
  for (std::size_t p = 0; p < setup.passes.size(); ++p) {
    render::Renderer r = renderer;
    render::Effects fx = r.effects();
    fx.receptors = setup.passes[p];
    r.set_effects(fx);
    render::Renderer::EyeStats st;
    const std::vector<render::Rgb> c = r.render(eye, sampler, pose, &st);
    total.rays += st.rays, total.shadow_rays += st.shadow_rays, total.refined += st.refined;
    for (std::size_t o = 0; o < c.size(); ++o)
      for (int k = 0; k < 3; ++k) {
        const std::size_t i = p * 3 + static_cast<std::size_t>(k);
        if (i >= rec.size()) continue;
        const double v = k == 0 ? c[o].r : k == 1 ? c[o].g : c[o].b;
        if (!std::isfinite(v)) throw std::runtime_error("render_receptors: a receptor signal is not finite");
        out.q[o][i] = std::max(0.0, v);  // (float rounding of sums of non-negative terms)
      }
  }
  const std::vector<double> ones(rec.size(), 1.0);
  out.e.resize(eye.size());
  for (std::size_t o = 0; o < eye.size(); ++o) {
    const spectral::ColourSignals sig = spectral::colour_signals(out.q[o], ones, setup.inputs.hexagon_order);
    out.e[o] = sig.e;
    if (sig.hex_x) out.hex_x.push_back(*sig.hex_x), out.hex_y.push_back(*sig.hex_y);
  }
  if (stats) *stats = total;
  return out;
}

render::AgentColumns receptor_agent_columns(const ReceptorSignals& sig) {
  render::AgentColumns c;
  for (const auto& n : sig.names) c.names.push_back("q_" + n);
  for (const auto& n : sig.names) c.names.push_back("e_" + n);
  const bool hex = !sig.hex_x.empty();
  if (hex) c.names.push_back("hex_x"), c.names.push_back("hex_y");
  c.rows.resize(sig.q.size());
  for (std::size_t k = 0; k < sig.q.size(); ++k) {
    auto& r = c.rows[k];
    r.insert(r.end(), sig.q[k].begin(), sig.q[k].end());
    r.insert(r.end(), sig.e[k].begin(), sig.e[k].end());
    if (hex) r.push_back(sig.hex_x[k]), r.push_back(sig.hex_y[k]);
  }
  return c;
}

std::vector<std::string> receptor_names(const ReceptorInputs& in) {
  std::vector<std::string> names;
  for (const auto& r : in.receptors) names.push_back(r.name);
  return names;
}

std::string spectra_sidecar(const ViewOptions& o) {
  const std::string path = o.dem ? *o.dem : o.scene ? *o.scene : demo_scene_dir(o.demo_triangles) + "/scene.obj";
  return std::filesystem::path(path).replace_extension("").string() + ".spectra.json";
}

std::string describe(const ReceptorSetup& s) {
  std::string names;
  for (const auto& r : s.inputs.receptors) names += (names.empty() ? "" : ", ") + r.name;
  return "receptors " + names + " of " + s.inputs.species_label + " under " + s.inputs.illuminant_name +
         ", adapted to " + s.inputs.adapting_name +
         (s.inputs.spectra ? ", spectra from " + s.inputs.spectra->path : ", no spectra file (RGB model everywhere)");
}

}  // namespace beeview::session
