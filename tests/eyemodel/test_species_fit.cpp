// Fitting the zone model's constants and border to an eye (fit-species).
#include <gtest/gtest.h>

#include <cmath>

#include "beeview/eyemodel/species_fit.h"
#include "beeview/eyemodel/zone_routine.h"
#include "beeview/core/input_error.h"

using namespace beeview::eye;

namespace {

std::vector<Direction> directions_of(const Species& s) {
  std::vector<Direction> d;
  for (const Ommatidium& om : generate_eye(s, BorderMethod::Linear, clean_profile()).ommatidia)
    d.push_back({om.azimuth_deg, om.elevation_deg});
  return d;
}

void expect_recovered(const InterommatidialAngles& truth, const InterommatidialAngles& fit, double rel) {
  EXPECT_NEAR(fit.h_min_deg / truth.h_min_deg, 1.0, rel);
  EXPECT_NEAR(fit.h_mid_deg / truth.h_mid_deg, 1.0, rel);
  EXPECT_NEAR(fit.h_max_deg / truth.h_max_deg, 1.0, rel);
  EXPECT_NEAR(fit.v_min_deg / truth.v_min_deg, 1.0, rel);
  EXPECT_NEAR(fit.v_max_deg / truth.v_max_deg, 1.0, rel);
}

}  // namespace

TEST(SpeciesFit, LatticeMomentsOfAHexagonalPatchMatchThePrediction) {
  // A patch of the zone model's lattice at the equator (rows `r` apart, points
  // `h` apart, every other row shifted by h/2): the soft six-neighbour moments
  // of its central point equal the prediction, for lattices from very flat
  // (many close rows) to very tall (rows far apart), through both
  // orientations of the first shell.
  for (double ratio : {0.05, 0.15, 0.3, 0.5, 0.8, 1.0, 1.3, 2.0, 4.0, 8.0, 15.0}) {
    const double h = 0.4, r = h * ratio;  // small: the patch is nearly planar
    const int nr = static_cast<int>(std::ceil(3.0 * std::max(1.0, 1.0 / ratio))) + 6;
    const int nh = static_cast<int>(std::ceil(3.0 * std::max(1.0, ratio))) + 6;
    std::vector<Direction> d;
    std::size_t centre = 0;
    for (int n = -nr; n <= nr; ++n)
      for (int m = -nh; m <= nh; ++m) {
        if (m == 0 && n == 0) centre = d.size();
        d.push_back({m * h + (n % 2 ? h / 2 : 0.0), n * r});
      }
    const auto mom = lattice_moments(d);
    const LatticeMoments p = predicted_lattice_moments(h, r);
    EXPECT_TRUE(mom[centre].interior) << ratio;
    const double scale = p.xx + p.yy;
    EXPECT_NEAR((mom[centre].xx - p.xx) / scale, 0.0, 0.01) << ratio;
    EXPECT_NEAR((mom[centre].yy - p.yy) / scale, 0.0, 0.01) << ratio;
  }
  // Away from a shell change the soft moments are those of the first shell:
  // 2r < h: (+-h/2, +-r) and (0, +-2r); 2r > h: (+-h, 0) and (+-h/2, +-r).
  EXPECT_NEAR(predicted_lattice_moments(2.4, 0.75).xx, 2.4 * 2.4 / 6, 0.03);
  EXPECT_NEAR(predicted_lattice_moments(2.4, 0.75).yy, 2 * 0.75 * 0.75, 0.03);
  EXPECT_NEAR(predicted_lattice_moments(2.0, 1.6).xx, 2.0 * 2.0 / 2, 0.05);
  EXPECT_NEAR(predicted_lattice_moments(2.0, 1.6).yy, 2 * 1.6 * 1.6 / 3, 0.05);
  // Where the first shell changes (2r = h) the moments are continuous.
  const LatticeMoments below = predicted_lattice_moments(2.0, 0.999), above = predicted_lattice_moments(2.0, 1.001);
  EXPECT_NEAR(below.xx, above.xx, 0.01);
  EXPECT_NEAR(below.yy, above.yy, 0.01);
  // Scale: h^2 times a function of r/h.
  const LatticeMoments a = predicted_lattice_moments(1.0, 0.6), b = predicted_lattice_moments(3.0, 1.8);
  EXPECT_NEAR(b.xx, 9 * a.xx, 1e-12);
  EXPECT_NEAR(b.yy, 9 * a.yy, 1e-12);
}

TEST(SpeciesFit, RecoversSturzlConstantsFromASyntheticEye) {
  // The honeybee eye from Stürzl's constants, fitted from a start 10-15 % off
  // and from the true constants (the default start): the same answer.
  Species bee = honeybee();
  SpeciesFitOptions o;
  o.start = {2.4 * 1.15, 3.7 * 0.85, 4.6 * 1.1, 1.5 * 0.9, 4.5 * 1.1};
  const SpeciesFit f = fit_species(directions_of(bee), 2.6, "synthetic", "test", o, "synthetic");
  EXPECT_TRUE(f.converged);
  expect_recovered(bee.angles, f.fitted, 0.015);
  const SpeciesFit g = fit_species(directions_of(bee), 2.6, "synthetic", "test", {}, "synthetic");
  EXPECT_TRUE(g.converged);
  expect_recovered(bee.angles, g.fitted, 0.015);
  EXPECT_NEAR(g.fitted.h_max_deg, f.fitted.h_max_deg, 0.01);
  for (double se : g.standard_error_deg) EXPECT_LT(se, 0.05);
  EXPECT_GT(f.used, 4000u);
  // The result is a species the zone routine runs: similar size.
  const Eye again = generate_eye(f.species, BorderMethod::Linear, clean_profile());
  EXPECT_NEAR(static_cast<double>(again.ommatidia.size()), 5464.0, 0.05 * 5464);
}

TEST(SpeciesFit, RecoversPerturbedConstants) {
  Species s = honeybee();
  s.angles = {2.4 * 1.1, 3.7 * 0.9, 4.6 * 1.15, 1.5 * 1.2, 4.5 * 0.9};
  // From the default start (Stürzl's constants).
  const SpeciesFit f = fit_species(directions_of(s), 2.6, "synthetic", "test", {}, "synthetic");
  EXPECT_TRUE(f.converged);
  expect_recovered(s.angles, f.fitted, 0.015);
}

TEST(SpeciesFit, OutlineBorderEnclosesTheEye) {
  const std::vector<Direction> d = directions_of(honeybee());
  const BorderTables b = outline_border(d, 5.0, "synthetic");
  const LinearBorder lat(b.lateral, 0.0), fro(b.frontal, 0.0);
  int outside = 0;
  for (const Direction& x : d) {
    if (x.elevation_deg < b.lateral.min_elevation_deg() || x.elevation_deg > b.lateral.max_elevation_deg()) continue;
    if (x.azimuth_deg > lat.azimuth_deg(x.elevation_deg) + 6.0) ++outside;
  }
  EXPECT_LT(outside, 20);
  // The equatorial band reaches the Seidl lateral border (156.7 deg) within a spacing.
  EXPECT_NEAR(lat.azimuth_deg(0.0), 156.7, 5.0);
  EXPECT_LE(fro.azimuth_deg(0.0), 0.0);
}

TEST(SpeciesFit, BadInputIsAClearError) {
  std::vector<Direction> few(10, {0, 0});
  EXPECT_THROW(fit_species(few, 2.6, "x", "y", {}, "few.eye"), beeview::InputError);
  std::vector<Direction> d = directions_of(honeybee());
  d[7].elevation_deg = NAN;
  try {
    fit_species(d, 2.6, "x", "y", {}, "nan.eye");
    FAIL();
  } catch (const beeview::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nan.eye"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("ommatidium 8"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fit_species(directions_of(honeybee()), 0.0, "x", "y", {}, "a"), beeview::InputError);
  // Azimuths outside the right eye's range, a NaN start, no iterations: errors, not crashes.
  std::vector<Direction> shifted = directions_of(honeybee());
  for (auto& x : shifted) x.azimuth_deg += 100;
  EXPECT_THROW(fit_species(shifted, 2.6, "x", "y", {}, "a"), beeview::InputError);
  SpeciesFitOptions nan_start;
  nan_start.start.h_min_deg = NAN;
  EXPECT_THROW(fit_species(directions_of(honeybee()), 2.6, "x", "y", nan_start, "a"), beeview::InputError);
  SpeciesFitOptions no_iterations;
  no_iterations.max_iterations = 0;
  EXPECT_THROW(fit_species(directions_of(honeybee()), 2.6, "x", "y", no_iterations, "a"), beeview::InputError);
  const Species back = parse_species_json(species_to_json(honeybee()), "roundtrip");
  EXPECT_EQ(back.angles.h_mid_deg, 3.7);
  EXPECT_EQ(back.lateral.points.size(), honeybee().lateral.points.size());
  for (std::size_t i = 0; i < back.lateral.points.size(); ++i) {
    EXPECT_EQ(back.lateral.points[i].azimuth_deg, honeybee().lateral.points[i].azimuth_deg);
    EXPECT_EQ(back.frontal.points[i].elevation_deg, honeybee().frontal.points[i].elevation_deg);
  }
  EXPECT_EQ(back.pole_guard_deg, honeybee().pole_guard_deg);
  EXPECT_EQ(back.acceptance_deg, honeybee().acceptance_deg);
  EXPECT_EQ(back.lateral_outside_deg, honeybee().lateral_outside_deg);
}

TEST(SpeciesFiles, EveryShippedSpeciesLoadsAndGeneratesAnEye) {
  // data/species: the honeybee, the template and the fitted scans.
  for (const char* f : {"honeybee.json", "template.json", "fitted/AM_60185.json", "fitted/AM_60186.json",
                        "fitted/BT_77970.json"}) {
    const Species s = load_species_file(std::string(BEEVIEW_SOURCE_DIR) + "/data/species/" + f);
    const Eye e = generate_eye(s, BorderMethod::Linear, clean_profile());
    EXPECT_GT(e.ommatidia.size(), 2000u) << f;
    EXPECT_LT(e.ommatidia.size(), 8000u) << f;
    for (const auto& om : e.ommatidia) ASSERT_TRUE(std::isfinite(om.azimuth_deg) && std::isfinite(om.elevation_deg)) << f;
  }
}
