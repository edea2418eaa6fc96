// Hard cases of the eye model (docs/hard-cases.md): each either produces a
// valid eye or a clear error naming the field; none emits NaN.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "beeview/eyemodel/eye_file.h"
#include "beeview/eyemodel/ommatidia_csv.h"
#include "beeview/eyemodel/zone_routine.h"
#include "beeview/core/input_error.h"
#include "species_builder.h"

using namespace beeview;
using namespace beeview::eye;

namespace {

// A valid eye: finite, no duplicates, inside the pole guard, borders and hard
// limits, each point in its zone's quadrant, neighbours one rule angle apart.
void expect_valid_eye(const Eye& eye, const Species& s, BorderMethod m, const ZoneRoutineOptions& opt) {
  ASSERT_FALSE(eye.ommatidia.empty());
  auto lateral = make_border(s.lateral, m, s.lateral_outside_deg);
  auto frontal = make_border(s.frontal, m, s.frontal_outside_deg);
  std::set<std::pair<double, double>> seen;
  for (const auto& o : eye.ommatidia) {
    ASSERT_TRUE(std::isfinite(o.azimuth_deg) && std::isfinite(o.elevation_deg));
    ASSERT_TRUE(seen.insert({o.azimuth_deg, o.elevation_deg}).second)
        << "duplicate " << o.azimuth_deg << "," << o.elevation_deg;
    ASSERT_LE(std::fabs(o.elevation_deg), s.pole_guard_deg);
    const bool lat = o.zone <= 2;
    ASSERT_LE(std::fabs(o.azimuth_deg),
              std::fabs((lat ? *lateral : *frontal).azimuth_deg(o.elevation_deg)));
    if (lat) {
      ASSERT_GE(o.azimuth_deg, 0);
      ASSERT_LT(o.azimuth_deg, 270);
    } else {
      ASSERT_LT(o.azimuth_deg, 0);
      ASSERT_GT(o.azimuth_deg, -90);
    }
    ASSERT_TRUE(o.zone == 1 || o.zone == 4 ? o.elevation_deg >= 0 : o.elevation_deg < 0);
  }
  constexpr double d2r = M_PI / 180;
  for (std::size_t i = 1; i < eye.ommatidia.size(); ++i) {
    const auto& p = eye.ommatidia[i - 1];
    const auto& q = eye.ommatidia[i];
    if (p.zone != q.zone || p.row != q.row) continue;
    const double h = *horizontal_angle_deg(p.zone, p.azimuth_deg, p.elevation_deg, s.angles, opt);
    const double dlon = (q.azimuth_deg - p.azimuth_deg) * d2r;
    const double c = std::cos(p.elevation_deg * d2r);
    const double dist = 2 * std::asin(std::min(1.0, c * std::fabs(std::sin(dlon / 2)))) / d2r;
    ASSERT_NEAR(dist, h, 1e-8) << "zone " << p.zone << " row " << p.row;
  }
}

Species species_from(const std::string& json) { return parse_species_json(json, "test.json"); }

std::size_t bee_count() {
  return generate_eye(honeybee(), BorderMethod::Linear, clean_profile()).ommatidia.size();
}

}  // namespace

// All five constants halved: a valid eye (finite, no duplicates, inside guard,
// borders and quadrants, neighbours one rule angle apart) with 3.6-4.4x the
// bee's ommatidia, for the linear and the Fritsch-Carlson border.
TEST(HardCases, ConstantsHalvedGiveAValidEyeWithAboutFourTimesTheOmmatidia) {
  const Species s = species_from(test::species_json(test::scaled(0.5)));
  for (BorderMethod m : {BorderMethod::Linear, BorderMethod::FritschCarlson}) {
    const Eye eye = generate_eye(s, m, clean_profile());
    expect_valid_eye(eye, s, m, clean_profile());
    const double ratio = static_cast<double>(eye.ommatidia.size()) / bee_count();
    EXPECT_GT(ratio, 3.6);
    EXPECT_LT(ratio, 4.4);
  }
}

// docs/hard-cases.md: all five constants x1.5: rows |e_k| = 45 (1.025^k - 1), k = 0..44,
// e_44 = 88.3713634634652, where the a = 0 step needs asin(1.70). The thesis
// routine (NaN ends the row) stores 1119/1072/163/149 points per zone.
TEST(HardCases, ConstantsTimesOneAndAHalfEndPolarRowsCleanly) {
  const Species s = species_from(test::species_json(test::scaled(1.5)));
  const auto rows = row_elevations_deg(s.angles);
  ASSERT_EQ(rows.size(), 45u);
  EXPECT_NEAR(rows[44], 88.3713634634652, 1e-11);

  const Eye thesis = generate_eye(s, BorderMethod::Linear, thesis_profile());
  EXPECT_EQ(thesis.generated_per_zone, (std::array<std::size_t, 4>{1120, 1073, 164, 150}));
  for (const auto& o : thesis.ommatidia) ASSERT_TRUE(std::isfinite(o.azimuth_deg));

  const Eye clean = generate_eye(s, BorderMethod::Linear, clean_profile());
  expect_valid_eye(clean, s, BorderMethod::Linear, clean_profile());
  // The last row holds one ommatidium per hemisphere, at a = 0.
  std::size_t top = 0, bottom = 0;
  for (const auto& o : clean.ommatidia) {
    if (std::fabs(o.elevation_deg) == rows[44]) {
      EXPECT_EQ(o.azimuth_deg, 0.0);
      (o.elevation_deg > 0 ? top : bottom)++;
    }
  }
  EXPECT_EQ(top, 1u);
  EXPECT_EQ(bottom, 1u);
}

// All five constants tripled: a valid eye with 1/11-1/7 of the bee's ommatidia.
TEST(HardCases, ConstantsTripledGiveAValidEyeWithAboutANinth) {
  const Species s = species_from(test::species_json(test::scaled(3)));
  const Eye eye = generate_eye(s, BorderMethod::FritschCarlson, clean_profile());
  expect_valid_eye(eye, s, BorderMethod::FritschCarlson, clean_profile());
  const double ratio = static_cast<double>(eye.ommatidia.size()) / bee_count();
  EXPECT_GT(ratio, 1.0 / 11);
  EXPECT_LT(ratio, 1.0 / 7);
}

// With the guard at 89.9 or 90 the bee's row 66 (e = ±88.967) is admitted; its
// first step leaves asin's domain (threshold 90 - 3.7/2 = 88.15), so it holds
// exactly its a = 0 ommatidium: two more than with the 88.9 guard, no NaN.
TEST(HardCases, PoleGuardAt89_9And90AdmitsOnlyTheTwoPolarOmmatidia) {
  for (double guard : {89.9, 90.0}) {
    const Species s = species_from(test::species_json(honeybee().angles, guard));
    const Eye eye = generate_eye(s, BorderMethod::Linear, clean_profile());
    expect_valid_eye(eye, s, BorderMethod::Linear, clean_profile());
    EXPECT_EQ(eye.ommatidia.size(), bee_count() + 2);
    std::size_t polar = 0;
    for (const auto& o : eye.ommatidia)
      if (std::fabs(o.elevation_deg) > 88.9) {
        EXPECT_NEAR(std::fabs(o.elevation_deg), 88.9673908606969, 1e-12);
        EXPECT_EQ(o.azimuth_deg, 0.0);
        ++polar;
      }
    EXPECT_EQ(polar, 2u);
    // The thesis profile ends those rows the same way (no NaN).
    const Eye thesis = generate_eye(s, BorderMethod::Linear, thesis_profile());
    for (const auto& o : thesis.ommatidia) ASSERT_TRUE(std::isfinite(o.azimuth_deg));
  }
}

// A border of two points (150 deg lateral, -20 deg frontal at every
// elevation): a valid eye whose rows end within one step (4.6 deg) of the border.
TEST(HardCases, TwoPointBorderBoundsEveryRow) {
  const std::vector<BorderPoint> lat = {{-90, 150}, {90, 150}}, fr = {{-90, -20}, {90, -20}};
  const Species s = species_from(test::species_json(honeybee().angles, 88.9, &lat, &fr));
  for (BorderMethod m : {BorderMethod::Linear, BorderMethod::FritschCarlson}) {
    const Eye eye = generate_eye(s, m, clean_profile());
    expect_valid_eye(eye, s, m, clean_profile());
    double max_a = -1e9, min_a = 1e9;
    for (const auto& o : eye.ommatidia) max_a = std::max(max_a, o.azimuth_deg), min_a = std::min(min_a, o.azimuth_deg);
    EXPECT_LE(max_a, 150.0);
    EXPECT_GT(max_a, 150.0 - 4.6);
    EXPECT_GE(min_a, -20.0);
    EXPECT_LT(min_a, -20.0 + 4.6);
  }
}

// A flat run of the border (150 deg from -60 to 60): the monotone cubic is
// exactly 150 on the whole run (no overshoot) and the eye is valid.
TEST(HardCases, FlatBorderGivesTheSameBoundOnEveryRowOfTheFlatRun) {
  const std::vector<BorderPoint> lat = {{-74.5, 270}, {-60, 150}, {60, 150}, {69, 270}};
  const Species s = species_from(test::species_json(honeybee().angles, 88.9, &lat));
  const Eye eye = generate_eye(s, BorderMethod::FritschCarlson, clean_profile());
  expect_valid_eye(eye, s, BorderMethod::FritschCarlson, clean_profile());
  FritschCarlsonBorder b(s.lateral, 300);
  for (double e = -60; e <= 60; e += 0.5) EXPECT_DOUBLE_EQ(b.azimuth_deg(e), 150.0);
}

// A border table in shuffled order gives bit-identical ommatidia to the sorted one.
TEST(HardCases, UnsortedBorderTableGivesTheSameEyeAsSorted) {
  std::vector<BorderPoint> lat = honeybee().lateral.points;
  std::reverse(lat.begin(), lat.end());
  std::swap(lat[3], lat[9]);
  const Species s = species_from(test::species_json(honeybee().angles, 88.9, &lat));
  const Eye a = generate_eye(s, BorderMethod::FritschCarlson, clean_profile());
  const Eye b = generate_eye(honeybee(), BorderMethod::FritschCarlson, clean_profile());
  ASSERT_EQ(a.ommatidia.size(), b.ommatidia.size());
  for (std::size_t i = 0; i < a.ommatidia.size(); ++i) {
    ASSERT_EQ(a.ommatidia[i].azimuth_deg, b.ommatidia[i].azimuth_deg);
    ASSERT_EQ(a.ommatidia[i].elevation_deg, b.ommatidia[i].elevation_deg);
  }
}

// Two border points at the same elevation: the exact error naming the file,
// the line, the field and the elevation.
TEST(HardCases, DuplicateElevationsAreAClearError) {
  std::vector<BorderPoint> fr = honeybee().frontal.points;
  fr.push_back({9.9, -15.0});
  try {
    species_from(test::species_json(honeybee().angles, 88.9, nullptr, &fr));
    FAIL() << "accepted a duplicate elevation";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "border.frontal");
    EXPECT_EQ(e.line(), 9);  // the "frontal" key
    EXPECT_EQ(std::string(e.what()),
              "test.json:9: border.frontal: duplicate elevation 9.9000000000000004 deg (each "
              "elevation may appear once)");
  }
}

// docs/eyemodel.md (where the published rules are silent), "NULL": the published rules have no angle for zone 3 at a < -45,
// -50 < e <= 0 and zone 4 at a <= -45, 0 <= e < 50. A frontal border at -80
// there reaches both regions. Clean profile: a valid eye whose rows run on to
// the border (> 20 ommatidia beyond -75 deg in each region), the extended
// angle continuous to 1e-8 at a = -45 and e = -50. Thesis profile: each such
// row ends after its first point in the region, no NaN.
TEST(HardCases, BorderCrossingNullRegionsIsExtendedInCleanAndEndsRowsInThesis) {
  const std::vector<BorderPoint> fr = {{-74.5, -90}, {-45, -80}, {45, -80}, {69, -90}};
  const Species s = species_from(test::species_json(honeybee().angles, 88.9, nullptr, &fr));

  const Eye clean = generate_eye(s, BorderMethod::Linear, clean_profile());
  expect_valid_eye(clean, s, BorderMethod::Linear, clean_profile());
  std::size_t deep3 = 0, deep4 = 0;
  for (const auto& o : clean.ommatidia) {
    if (o.zone == 3 && o.elevation_deg > -45 && o.azimuth_deg < -75) ++deep3;
    if (o.zone == 4 && o.elevation_deg < 45 && o.azimuth_deg < -75) ++deep4;
  }
  EXPECT_GT(deep3, 20u);  // rows run on to the border near -80
  EXPECT_GT(deep4, 20u);

  // Thesis: the row ends after its first point in the NULL region.
  const Eye thesis = generate_eye(s, BorderMethod::Linear, thesis_profile());
  std::map<std::pair<int, int>, int> beyond;
  for (const auto& o : thesis.ommatidia) {
    ASSERT_TRUE(std::isfinite(o.azimuth_deg));
    if (o.zone == 3 && o.elevation_deg > -50 && o.azimuth_deg < -45) ++beyond[{3, o.row}];
    if (o.zone == 4 && o.elevation_deg < 50 && o.azimuth_deg <= -45) ++beyond[{4, o.row}];
  }
  EXPECT_FALSE(beyond.empty());
  for (const auto& [key, n] : beyond) EXPECT_EQ(n, 1) << "zone " << key.first << " row " << key.second;

  // The clean extension is continuous along the row at a = -45.
  for (double e : {-40.0, -10.0, -0.5}) {
    const double in = *horizontal_angle_deg(3, -45 + 1e-9, e, s.angles, clean_profile());
    const double out = *horizontal_angle_deg(3, -45 - 1e-9, e, s.angles, clean_profile());
    EXPECT_NEAR(in, out, 1e-8) << e;
  }
  for (double e : {0.0, 10.0, 49.0}) {
    const double in = *horizontal_angle_deg(4, -45 + 1e-9, e, s.angles, clean_profile());
    const double out = *horizontal_angle_deg(4, -45 - 1e-9, e, s.angles, clean_profile());
    EXPECT_NEAR(in, out, 1e-8) << e;
  }
  // ... and meets zone 3's e <= -50 rule at e = -50.
  for (double a : {-50.0, -70.0, -89.0}) {
    const double below = *horizontal_angle_deg(3, a, -50, s.angles, clean_profile());
    const double above = *horizontal_angle_deg(3, a, -50 + 1e-9, s.angles, clean_profile());
    EXPECT_NEAR(below, above, 1e-8) << a;
  }
}

// NaN in a species file (not JSON): an "invalid JSON" error naming the file
// and line 5, where it is.
TEST(HardCases, NaNInSpeciesJsonIsAClearError) {
  std::string text = test::species_json(honeybee().angles);
  const auto pos = text.find("\"pole_guard_deg\": ");
  text.replace(pos, text.find(',', pos) - pos, "\"pole_guard_deg\": NaN");
  try {
    species_from(text);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "test.json");
    EXPECT_EQ(e.line(), 5);
    EXPECT_NE(std::string(e.what()).find("invalid JSON"), std::string::npos);
  }
}

// Constants x0.001 (billions of ommatidia): refused up front with the field
// interommatidial_deg, instead of running out of memory.
TEST(HardCases, AbsurdlySmallAnglesAreRefusedNotLoopedOn) {
  const Species s = species_from(test::species_json(test::scaled(0.001)));
  ZoneRoutineOptions opt = clean_profile();
  opt.max_ommatidia = 1'000'000;
  try {
    generate_eye(s, BorderMethod::Linear, opt);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "interommatidial_deg: constants this small would give far more than 1000000 ommatidia; angles this "
              "small are not supported");
  }
}

// asin's domain edge: at e = 90 - h/2 the whole latitude circle is exactly h
// wide, so the step is half a circle (2 asin(1) = 180 deg); just beyond, and at
// the poles, no step exists (empty, never NaN).
TEST(HardCases, AzimuthStepAtTheAsinDomainEdgeIsHalfACircleAndEmptyBeyond) {
  constexpr double d2r = M_PI / 180;
  for (double h : {0.5, 2.4, 3.7, 4.6, 30.0, 90.0}) {
    // The last elevation where sin(h/2) <= cos(e) still holds in double.
    double e = 90 - h / 2;
    while (std::sin(h / 2 * d2r) > std::cos(e * d2r)) e = std::nextafter(e, 0.0);
    const auto edge = azimuth_step_deg(h, e, d2r);
    ASSERT_TRUE(edge.has_value()) << h;
    EXPECT_NEAR(*edge, 180.0, 1e-4) << h;  // asin is steep at 1: one ulp of its argument is ~1e-5 deg
    EXPECT_FALSE(azimuth_step_deg(h, 90 - h / 2 + 1e-9, d2r).has_value()) << h;
    EXPECT_FALSE(azimuth_step_deg(h, 90, d2r).has_value()) << h;
    EXPECT_FALSE(azimuth_step_deg(h, -90, d2r).has_value()) << h;
    EXPECT_FALSE(azimuth_step_deg(h, 90.5, d2r).has_value()) << h;
  }
  EXPECT_FALSE(azimuth_step_deg(std::nan(""), 10, d2r).has_value());
  EXPECT_FALSE(azimuth_step_deg(3, std::nan(""), d2r).has_value());
  EXPECT_FALSE(azimuth_step_deg(3, 10, std::nan("")).has_value());
  // At the equator the step is the angle itself.
  EXPECT_NEAR(*azimuth_step_deg(3.7, 0, d2r), 3.7, 1e-12);
}

// Rows advance by v(e)/2 and stop at 90 for every allowed vertical angle, the
// extremes (0.01 and 90 deg) included: increasing, finite, never past 90.
TEST(HardCases, RowElevationsStayWithinNinetyForEveryVerticalAngle) {
  for (double vmin : {0.01, 1.5, 45.0, 90.0})
    for (double vmax : {vmin, 4.5, 90.0}) {
      if (vmax < vmin) continue;
      InterommatidialAngles g = honeybee().angles;
      g.v_min_deg = vmin, g.v_max_deg = vmax;
      const std::vector<double> rows = row_elevations_deg(g);
      ASSERT_FALSE(rows.empty());
      EXPECT_EQ(rows.front(), 0.0);
      for (std::size_t i = 0; i < rows.size(); ++i) {
        ASSERT_TRUE(std::isfinite(rows[i]));
        ASSERT_LE(rows[i], 90.0) << vmin << " " << vmax;
        if (i) {
          ASSERT_GT(rows[i], rows[i - 1]);
        }
      }
      // The next row would pass 90: the list is complete.
      const double last = rows.back();
      EXPECT_GT(last + (vmin + (vmax - vmin) * last / 90) / 2, 90.0) << vmin << " " << vmax;
    }
}

// The seams of the four zones: on every even row the frontal column a = 0
// holds exactly one ommatidium (zones 1/2 own it) and the frontal zones start
// one rule step off it; odd rows straddle it symmetrically at +-(half a
// h_mid spacing), or, as a polar cap, hold a single ommatidium at a = 0. The
// equator row is walked once (no duplicate), its neighbours of a = 0 at +-h_mid.
TEST(HardCases, ZoneSeamsHoldOneOmmatidiumPerEvenRowAndStraddleOddRowsSymmetrically) {
  const Species& s = honeybee();
  const Eye eye = generate_eye(s, BorderMethod::Linear, clean_profile());
  std::map<int, std::vector<double>> rows;  // signed row index -> azimuths
  std::map<int, double> row_elevation;
  for (const auto& o : eye.ommatidia) {
    rows[o.row].push_back(o.azimuth_deg);
    row_elevation[o.row] = o.elevation_deg;
  }
  ASSERT_GT(rows.size(), 100u);
  constexpr double d2r = M_PI / 180;
  int odd_checked = 0;
  for (auto& [r, az] : rows) {
    std::sort(az.begin(), az.end());
    ASSERT_EQ(std::adjacent_find(az.begin(), az.end()), az.end()) << "row " << r << " has a duplicate";
    const long zeros = std::count(az.begin(), az.end(), 0.0);
    if (r % 2 == 0) {
      EXPECT_EQ(zeros, 1) << "row " << r;
      continue;
    }
    if (zeros == 1) {
      EXPECT_EQ(az.size(), 1u) << "odd row " << r << " with a = 0 must be a polar cap";
      continue;
    }
    const auto pos = std::upper_bound(az.begin(), az.end(), 0.0);
    if (pos == az.begin() || pos == az.end()) continue;  // a row with one side only (beyond the frontal border)
    const double half = *azimuth_step_deg(s.angles.h_mid_deg / 2, row_elevation[r], d2r);
    EXPECT_NEAR(*pos, half, 1e-12) << "row " << r;
    EXPECT_NEAR(*(pos - 1), -half, 1e-12) << "row " << r;
    ++odd_checked;
  }
  EXPECT_GT(odd_checked, 30);
  const std::vector<double>& equator = rows.at(0);
  const auto zero = std::find(equator.begin(), equator.end(), 0.0);
  ASSERT_TRUE(zero != equator.begin() && zero + 1 != equator.end());
  EXPECT_NEAR(*(zero + 1), s.angles.h_mid_deg, 1e-12);
  EXPECT_NEAR(*(zero - 1), -s.angles.h_mid_deg, 1e-12);
}

// The ommatidia CSV takes the frame's edges (azimuth -180 and 360, elevation
// +-90) and rejects anything beyond with the line and the column.
TEST(HardCases, OmmatidiaCsvTakesTheFrameEdgesAndRejectsBeyondWithLineAndColumn) {
  const auto dirs = parse_ommatidia_csv("-90,0\n270,0\n-180,90\n360,-90\n", "edges.csv");
  ASSERT_EQ(dirs.size(), 4u);
  EXPECT_EQ(dirs[0].azimuth_deg, -90.0);
  EXPECT_EQ(dirs[1].azimuth_deg, 270.0);
  EXPECT_EQ(dirs[2].elevation_deg, 90.0);
  EXPECT_EQ(dirs[3].elevation_deg, -90.0);
  auto error_of = [](const std::string& text) {
    try {
      parse_ommatidia_csv(text, "bad.csv");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of("0,0\n10,90.000001\n"), "bad.csv:2: elevation: out of range [-90, 90]: 90.000001");
  EXPECT_EQ(error_of("0,0\n1,1\n360.5,0\n"), "bad.csv:3: azimuth: out of range [-180, 360]: 360.5");
  EXPECT_EQ(error_of("0,0\ninf,0\n"), "bad.csv:2: azimuth: not a finite number: 'inf'");
}

// Regression (review): values that underflow to subnormal numbers (1e-320)
// were "not a finite number" in every file (std::stod throws on them); they
// are numbers. Overflow (1e999) stays an error.
TEST(HardCases, SubnormalNumbersAreNumbersAndOverflowIsAnError) {
  const auto dirs = parse_ommatidia_csv("1e-320,-4.9e-324\n", "tiny.csv");
  ASSERT_EQ(dirs.size(), 1u);
  EXPECT_EQ(dirs[0].azimuth_deg, 1e-320);
  EXPECT_EQ(dirs[0].elevation_deg, -4.9e-324);
  try {
    parse_ommatidia_csv("1e999,0\n", "huge.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "huge.csv:1: azimuth: not a finite number: '1e999'");
  }
}

// Regression (review): an .eye axis with components of 1e200 overflowed
// x² + y² + z² to inf, and the "normalised" axis came out (0, 0, 0). It is the
// unit vector now. Axes shorter than 1e-9 stay the documented error.
TEST(HardCases, EyeFileAxesWithHugeComponentsNormaliseToUnitVectors) {
  const auto eyes = parse_eye_file("0 0 0 1e200 2e200 -2e200 0.04 0.2\n0 0 0 3e300 0 -4e300 0.04 0.2\n", "big.eye");
  ASSERT_EQ(eyes.size(), 2u);
  EXPECT_NEAR(eyes[0].direction[0], 1.0 / 3, 1e-15);
  EXPECT_NEAR(eyes[0].direction[1], 2.0 / 3, 1e-15);
  EXPECT_NEAR(eyes[0].direction[2], -2.0 / 3, 1e-15);
  EXPECT_NEAR(eyes[1].direction[0], 0.6, 1e-15);
  EXPECT_NEAR(eyes[1].direction[2], -0.8, 1e-15);
  try {
    parse_eye_file("0 0 0 3e-200 0 4e-200 0.04 0.2\n", "tiny.eye");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "tiny.eye:1: axis: zero-length axis direction");
  }
}
