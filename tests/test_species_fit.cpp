// Fitting the zone model's constants and border to an eye (fit-species).
#include <gtest/gtest.h>

#include <cmath>

#include "beeview/eyemodel/species_fit.h"
#include "beeview/eyemodel/zone_routine.h"
#include "beeview/input_error.h"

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
  // `h` apart, every other row shifted by h/2): the six-neighbour moments of
  // its central point equal the prediction, in both orientations of the
  // lattice's first shell (2r < h: the rows' vertical neighbours are nearer
  // than the in-row ones; 2r > h: the in-row ones are).
  for (auto [h, r] : {std::pair{2.4, 0.75}, std::pair{2.0, 1.6}}) {
    std::vector<Direction> d;
    for (int n = -8; n <= 8; ++n)
      for (int m = -8; m <= 8; ++m) d.push_back({m * h + (n % 2 ? h / 2 : 0.0), n * r});
    const auto mom = lattice_moments(d);
    const LatticeMoments p = predicted_lattice_moments(h, r);
    const std::size_t centre = 8 * 17 + 8;
    ASSERT_NEAR(d[centre].azimuth_deg, 0.0, 1e-12);
    EXPECT_TRUE(mom[centre].interior);
    EXPECT_FALSE(mom[0].interior);  // a corner: all neighbours on one side
    // Small differences: the patch lies on the sphere, the prediction is planar.
    EXPECT_NEAR(mom[centre].xx / p.xx, 1.0, 0.01) << h << " " << r;
    EXPECT_NEAR(mom[centre].yy / p.yy, 1.0, 0.01) << h << " " << r;
  }
  // The two orientations: exact values of the first shells.
  EXPECT_NEAR(predicted_lattice_moments(2.4, 0.75).xx, 2.4 * 2.4 / 6, 1e-12);  // (+-h/2, +-r), (0, +-2r)
  EXPECT_NEAR(predicted_lattice_moments(2.4, 0.75).yy, 2 * 0.75 * 0.75, 1e-12);
  EXPECT_NEAR(predicted_lattice_moments(2.0, 1.6).xx, 2.0 * 2.0 / 2, 1e-12);  // (+-h, 0), (+-h/2, +-r)
  EXPECT_NEAR(predicted_lattice_moments(2.0, 1.6).yy, 2 * 1.6 * 1.6 / 3, 1e-12);
  // Where the first shell changes (2r = h) the oriented moments swap (the
  // prediction jumps there, as the data's nearest neighbours do); exactly at
  // the tie the two shells share the weight.
  const LatticeMoments below = predicted_lattice_moments(2.0, 0.999999), above = predicted_lattice_moments(2.0, 1.000001);
  EXPECT_NEAR(below.xx, above.yy, 1e-5);
  EXPECT_NEAR(below.yy, above.xx, 1e-5);
  const LatticeMoments tie = predicted_lattice_moments(2.0, 1.0);
  EXPECT_NEAR(tie.xx, 0.5 * (below.xx + above.xx), 1e-5);
}

TEST(SpeciesFit, RecoversSturzlConstantsFromASyntheticEye) {
  // The honeybee eye from Stürzl's constants, fitted from a start 10-15 % off.
  Species bee = honeybee();
  SpeciesFitOptions o;
  o.start = {2.4 * 1.15, 3.7 * 0.85, 4.6 * 1.1, 1.5 * 0.9, 4.5 * 1.1};
  const SpeciesFit f = fit_species(directions_of(bee), 2.6, "synthetic", "test", o, "synthetic");
  EXPECT_TRUE(f.converged);
  expect_recovered(bee.angles, f.fitted, 0.02);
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
  expect_recovered(s.angles, f.fitted, 0.02);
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
  const Species back = parse_species_json(species_to_json(honeybee()), "roundtrip");
  EXPECT_EQ(back.angles.h_mid_deg, 3.7);
  EXPECT_EQ(back.lateral.points.size(), honeybee().lateral.points.size());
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
