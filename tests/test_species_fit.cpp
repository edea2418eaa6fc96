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

TEST(SpeciesFit, PredictedMomentsOfARegularLatticeMatchTheSums) {
  // A large regular lattice with rows at y = n r and points at x = m h + n h / 2
  // (a hexagonal pattern): the neighbour sums of its central point equal the
  // prediction up to the phase averaging of the off-centre rows (a few %).
  const double h = 2.0, r = 0.9;
  std::vector<Direction> d;
  for (int n = -20; n <= 20; ++n)
    for (int m = -20; m <= 20; ++m) d.push_back({m * h + (n % 2 ? h / 2 : 0.0), n * r});
  const auto mom = neighbour_moments(d, 2.5);
  const NeighbourMoments p = predicted_moments(h, r, 2.5);
  const std::size_t centre = 20 * 41 + 20;
  ASSERT_NEAR(d[centre].azimuth_deg, 0.0, 1e-12);
  EXPECT_TRUE(mom[centre].interior);
  EXPECT_FALSE(mom[0].interior);  // a corner: all neighbours on one side
  EXPECT_NEAR(mom[centre].s0 / p.s0, 1.0, 0.03);
  EXPECT_NEAR(mom[centre].sxx / p.sxx, 1.0, 0.05);
  EXPECT_NEAR(mom[centre].syy / p.syy, 1.0, 0.05);
  EXPECT_NEAR(mom[centre].sxy, 0.0, 1e-6 * p.sxx);
}

TEST(SpeciesFit, RecoversSturzlConstantsFromASyntheticEye) {
  // The honeybee eye from Stürzl's constants, fitted from a different start.
  Species bee = honeybee();
  SpeciesFitOptions o;
  o.start = {3, 3, 3, 3, 3};
  const SpeciesFit f = fit_species(directions_of(bee), 2.6, "synthetic", "test", o, "synthetic");
  EXPECT_TRUE(f.converged);
  expect_recovered(bee.angles, f.fitted, 0.02);
  EXPECT_GT(f.used, 4500u);
  // The result is a species the zone routine runs: similar size.
  const Eye again = generate_eye(f.species, BorderMethod::Linear, clean_profile());
  EXPECT_NEAR(static_cast<double>(again.ommatidia.size()), 5464.0, 0.05 * 5464);
}

TEST(SpeciesFit, RecoversPerturbedConstants) {
  Species s = honeybee();
  s.angles = {2.4 * 1.1, 3.7 * 0.9, 4.6 * 1.15, 1.5 * 1.2, 4.5 * 0.9};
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
