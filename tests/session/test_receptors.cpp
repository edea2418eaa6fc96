// Receptor signals of a view (session/receptors.h): a uniform plane of a
// known reflectance gives every downward ommatidium the catches of a direct
// numerical integration, under the equal-energy illuminant and D65; bad
// spectra files are exact errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "beeview/core/input_error.h"
#include "beeview/render/renderer.h"
#include "beeview/render/scene.h"
#include "beeview/session/receptors.h"
#include "beeview/spectral/illuminant.h"
#include "beeview/spectral/receptors.h"
#include "test_util.h"

using namespace beeview;

namespace {

double meadow_reflectance(double l) { return 0.08 + 0.45 * std::exp(-std::pow((l - 550.0) / 60.0, 2)) + 0.1 * (l < 380); }

// A 4 km x 4 km horizontal plane at y = 0 with the material "meadow" (grey Kd:
// the measured spectrum, not the colour, is what the receptors see).
render::Scene plane() {
  render::SceneBuilder sb;
  const int m = sb.add_material({"meadow", {0.5f, 0.5f, 0.5f}, -1, render::TextureWrap::Repeat});
  sb.add_mesh({-2000, 0, -2000, 2000, 0, -2000, 2000, 0, 2000, -2000, 0, 2000}, {}, {0, 1, 2, 0, 2, 3}, {}, m);
  return std::move(sb).build(render::TextureFilter::Bilinear);
}

std::string write_spectra(const test::TempDir& dir) {
  std::string csv = "wavelength_nm,reflectance\n";
  char buf[64];
  for (int l = 300; l <= 700; ++l) {
    std::snprintf(buf, sizeof buf, "%d,%.17g\n", l, meadow_reflectance(l));
    csv += buf;
  }
  test::write_text(dir.file("meadow.csv"), csv);
  test::write_text(dir.file("plane.spectra.json"), "{\"materials\": {\"meadow\": {\"reflectance\": \"meadow.csv\"}}}\n");
  return dir.file("plane.spectra.json");
}

}  // namespace

TEST(Receptors, AUniformPlaneGivesTheDirectIntegralInEveryDownwardOmmatidium) {
  test::TempDir dir;
  const render::Scene scene = plane();
  std::vector<eye::Direction> down;
  for (double az = -150; az <= 150; az += 30)
    for (double el = -85; el <= -45; el += 10) down.push_back({az, el});
  const render::CompoundEye eye(down, 2.6);
  const render::Sampler sampler(render::SamplerKind::Disk, 121);
  render::Pose pose;
  pose.set_position({0, 1, 0});
  pose.set_direction({0, 0, -1});
  render::Renderer renderer(scene);
  for (const char* light : {"equal-energy", "d65"}) {
    session::ViewOptions o;
    o.receptors = true;
    o.illuminant = light;
    o.spectra_file = write_spectra(dir);
    const session::ReceptorSetup setup = session::make_receptor_setup(session::load_receptor_inputs(o, ""), scene);
    const session::ReceptorSignals sig = session::render_receptors(renderer, setup, eye, sampler, pose);
    // Direct numerical integration: 1 nm sums of R S_i I and of the white reflector's S_i I.
    const spectral::Spectrum& I = std::string(light) == "d65" ? spectral::d65() : spectral::equal_energy();
    const double lmax[3] = {344, 436, 544};
    ASSERT_EQ(sig.names, (std::vector<std::string>{"uv", "blue", "green"}));
    for (int i = 0; i < 3; ++i) {
      const spectral::Spectrum S = spectral::govardovskii_a1(lmax[i]);
      double Q = 0, Qw = 0;
      for (int l = 300; l <= 700; ++l) {
        Q += meadow_reflectance(l) * S.at_nm(l) * I.at_nm(l);
        Qw += S.at_nm(l) * I.at_nm(l);
      }
      EXPECT_NEAR(setup.q_adapt[static_cast<std::size_t>(i)], Qw, 1e-9 * Qw) << light;
      for (std::size_t k = 0; k < eye.size(); ++k) {
        EXPECT_NEAR(sig.q[k][static_cast<std::size_t>(i)], Q / Qw, 1e-6 * Q / Qw) << light << " receptor " << i;
        EXPECT_NEAR(sig.e[k][static_cast<std::size_t>(i)], (Q / Qw) / (Q / Qw + 1), 1e-6) << light;
      }
    }
    const double s3 = std::sqrt(3.0) / 2;
    EXPECT_NEAR(sig.hex_x[0], s3 * (sig.e[0][2] - sig.e[0][0]), 1e-12);
    EXPECT_NEAR(sig.hex_y[0], sig.e[0][1] - 0.5 * (sig.e[0][0] + sig.e[0][2]), 1e-12);
  }
}

TEST(Receptors, AWhiteSurfaceUnderTheRgbModelIsTheAdaptingWhite) {
  // An untextured white material without a spectrum: the RGB model's basis
  // and UV band sum to 1, so with uv_fraction 1 it is the ideal white reflector.
  render::SceneBuilder sb;
  const int m = sb.add_material({"white", {1, 1, 1}, -1, render::TextureWrap::Repeat});
  sb.add_mesh({-2000, 0, -2000, 2000, 0, -2000, 2000, 0, 2000, -2000, 0, 2000}, {}, {0, 1, 2, 0, 2, 3}, {}, m);
  const render::Scene scene = std::move(sb).build(render::TextureFilter::Bilinear);
  test::TempDir dir;
  test::write_text(dir.file("s.json"), "{\"materials\": {\"white\": {\"uv_fraction\": 1}}}");
  session::ViewOptions o;
  o.receptors = true;
  o.spectra_file = dir.file("s.json");
  const session::ReceptorSetup setup = session::make_receptor_setup(session::load_receptor_inputs(o, ""), scene);
  const render::CompoundEye eye(std::vector<eye::Direction>{{0, -80}, {90, -70}}, 2.6);
  render::Pose pose;
  pose.set_position({0, 1, 0});
  const session::ReceptorSignals sig =
      session::render_receptors(render::Renderer(scene), setup, eye, render::Sampler(render::SamplerKind::Disk, 25), pose);
  for (const auto& q : sig.q)
    for (double v : q) EXPECT_NEAR(v, 1.0, 2e-6);
  EXPECT_NEAR(sig.hex_x[0], 0.0, 1e-6);
  EXPECT_NEAR(sig.hex_y[0], 0.0, 1e-6);
}

TEST(Receptors, BadSpectraFilesAreExactErrors) {
  test::TempDir dir;
  const render::Scene scene = plane();
  session::ViewOptions o;
  o.receptors = true;
  auto error_of = [&](const std::string& json) {
    test::write_text(dir.file("s.json"), json);
    o.spectra_file = dir.file("s.json");
    try {
      session::make_receptor_setup(session::load_receptor_inputs(o, ""), scene);
    } catch (const InputError& e) {
      return std::string(e.what()).substr(dir.path().size() + 1);
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of("{\"materials\": {\n \"grass\": {\"uv\": 0.1}}}"),
            "s.json:2: materials.grass: the scene has no material 'grass' (its materials: 'meadow')");
  EXPECT_EQ(error_of("{\"materials\": {\n \"meadow\": {\"reflectance\": \"nope.csv\"}}}"),
            "s.json:2: materials.meadow.reflectance: no such file: " + dir.file("nope.csv"));
  EXPECT_EQ(error_of("{\"materials\": {\n \"meadow\": {\"uv\": 1.5}}}"), "s.json:2: materials.meadow.uv: must be in [0, 1], got 1.5");
  EXPECT_EQ(error_of("{\"materials\": {\n \"meadow\": {\"uv\": 0.1, \"uv_fraction\": 0.2}}}"),
            "s.json:2: materials.meadow: give one of reflectance (a CSV file), uv (the RGB model's UV reflectance) or uv_fraction, not 2");
  EXPECT_EQ(error_of("{\"colours\": {}}"), "s.json:1: colours: unknown key (known keys: materials, sky, uv_fraction)");
  test::write_text(dir.file("neg.csv"), "wavelength_nm,reflectance\n300,0.1\n500,-0.1\n700,0.2\n");
  EXPECT_EQ(error_of("{\"materials\": {\"meadow\": {\"reflectance\": \"neg.csv\"}}}"),
            "neg.csv:3: reflectance: must be >= 0, got -0.1");
  test::write_text(dir.file("short.csv"), "wavelength_nm,reflectance\n400,0.1\n700,0.2\n");
  EXPECT_EQ(error_of("{\"materials\": {\"meadow\": {\"reflectance\": \"short.csv\"}}}"),
            "short.csv: wavelength_nm: the table covers 400-700 nm; it must cover 300-700 nm (beeview does not extrapolate)");
  test::write_text(dir.file("back.csv"), "wavelength_nm,reflectance\n300,0.1\n600,0.1\n500,0.2\n700,0.2\n");
  EXPECT_EQ(error_of("{\"materials\": {\"meadow\": {\"reflectance\": \"back.csv\"}}}"),
            "back.csv:4: wavelength_nm: not increasing (500 after 600): wavelengths must be strictly increasing");
  // The options that need receptor signals, without them.
  session::ViewOptions p;
  p.illuminant = "d65";
  EXPECT_EQ(test::option_error([&] { session::check_view_options(p, nullptr); }).first, "--illuminant");
  p = {};
  p.receptors = true;
  p.illuminant = "sunlight";
  EXPECT_EQ(test::input_error_of([&] { session::load_receptor_inputs(p, ""); }).file(), "sunlight");
}
