// The zone routine against the published honeybee eye, and the clean profile.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "beeview/eyemodel/ommatidia_csv.h"
#include "beeview/core/input_error.h"
#include "beeview/eyemodel/zone_routine.h"
#include "test_util.h"

using namespace beeview::eye;

namespace {

std::vector<Direction> published() {
  return load_ommatidia_csv(std::string(BEEVIEW_TEST_DATA_DIR) + "/ommatidia_reference_linear.csv");
}

Eye thesis_linear() { return generate_eye(honeybee(), BorderMethod::Linear, thesis_profile()); }

// Points of `a` with no partner in `b` within tol (degrees, max-norm), one-to-one.
struct Matching {
  std::vector<Ommatidium> only_a, only_b;
  std::size_t moved = 0;  // matched pairs that are not bitwise equal
  double max_shift = 0;
};
Matching match(const std::vector<Ommatidium>& a, const std::vector<Ommatidium>& b, double tol) {
  std::multimap<double, std::size_t> by_e;  // elevation -> index in b
  for (std::size_t j = 0; j < b.size(); ++j) by_e.emplace(b[j].elevation_deg, j);
  std::vector<char> used(b.size(), 0);
  Matching m;
  for (const auto& p : a) {
    long best = -1;
    double best_d = tol;
    for (auto it = by_e.lower_bound(p.elevation_deg - tol);
         it != by_e.end() && it->first <= p.elevation_deg + tol; ++it) {
      if (used[it->second]) continue;
      const auto& q = b[it->second];
      const double d = std::max(std::fabs(p.azimuth_deg - q.azimuth_deg),
                                std::fabs(p.elevation_deg - q.elevation_deg));
      if (d <= best_d) best = static_cast<long>(it->second), best_d = d;
    }
    if (best < 0) {
      m.only_a.push_back(p);
    } else {
      used[best] = 1;
      if (best_d > 0) ++m.moved;
      m.max_shift = std::max(m.max_shift, best_d);
    }
  }
  for (std::size_t j = 0; j < b.size(); ++j)
    if (!used[j]) m.only_b.push_back(b[j]);
  return m;
}

std::size_t exact_duplicates(const std::vector<Ommatidium>& v) {
  std::set<std::pair<double, double>> seen;
  std::size_t dups = 0;
  for (const auto& o : v) dups += !seen.insert({o.azimuth_deg, o.elevation_deg}).second;
  return dups;
}

}  // namespace

// Acceptance 1: same 5440 rows in the same order, max |Δ| <= 1e-9 degrees.
TEST(ZoneRoutine, ReproducesPublishedCsv) {
  const auto ref = published();
  const Eye eye = thesis_linear();
  ASSERT_EQ(ref.size(), 5440u);
  ASSERT_EQ(eye.ommatidia.size(), ref.size());
  double worst = 0;
  std::size_t worst_row = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const double d = std::max(std::fabs(eye.ommatidia[i].azimuth_deg - ref[i].azimuth_deg),
                              std::fabs(eye.ommatidia[i].elevation_deg - ref[i].elevation_deg));
    if (d > worst) worst = d, worst_row = i + 1;
  }
  RecordProperty("max_abs_difference_deg", std::to_string(worst));
  std::printf("max |delta| vs published CSV: %.3g deg (row %zu)\n", worst, worst_row);
  EXPECT_LE(worst, 1e-9);
}

// Thesis §4.1.1: row blocks of the published file.
TEST(ZoneRoutine, ThesisProfileHasPublishedZoneBlocks) {
  const Eye eye = thesis_linear();
  // Points generated per zone (the published file stores 2493/2384/359/314, plus the lost first point).
  EXPECT_EQ(eye.generated_per_zone, (std::array<std::size_t, 4>{2494, 2385, 360, 315}));
  const auto& o = eye.ommatidia;
  // 1..2493 zone 1, 2494 = the padding (0,0), 2495..4832 zone 2, 4833..5159 zone 3, 5160..5440 zone 4.
  for (std::size_t i = 0; i < 2493; ++i) ASSERT_EQ(o[i].zone, 1) << i;
  EXPECT_EQ(o[2493].azimuth_deg, 0.0);
  EXPECT_EQ(o[2493].elevation_deg, 0.0);
  for (std::size_t i = 2494; i < 4832; ++i) ASSERT_EQ(o[i].zone, 2) << i;
  for (std::size_t i = 4832; i < 5159; ++i) ASSERT_EQ(o[i].zone, 3) << i;
  for (std::size_t i = 5159; i < 5440; ++i) ASSERT_EQ(o[i].zone, 4) << i;
  EXPECT_NEAR(o.back().azimuth_deg, -33.3118635344548, 1e-12);
  EXPECT_NEAR(o.back().elevation_deg, 86.7712041252757, 1e-12);
}

// docs/clean-vs-thesis.md: the double walk of the e = 0 row on the frontal side leaves five
// negative-azimuth points at e = 0 (two near-duplicate pairs).
TEST(ZoneRoutine, ThesisProfileWalksFrontalEquatorTwice) {
  std::vector<double> a;
  for (const auto& o : thesis_linear().ommatidia)
    if (o.elevation_deg == 0 && o.azimuth_deg < 0) a.push_back(o.azimuth_deg);
  std::sort(a.begin(), a.end());
  ASSERT_EQ(a.size(), 5u);
  const double expected[5] = {-11.607, -11.3235, -7.5665, -7.474, -3.7};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(a[i], expected[i], 5e-4);
}

// docs/clean-vs-thesis.md: 560 rows removed by `unique` = 449 padding rows + 111 real points.
TEST(ZoneRoutine, ThesisDeduplicationRemoves449PaddingAnd111RealPoints) {
  ZoneRoutineOptions no_dedup = thesis_profile();
  no_dedup.deduplicate = false;
  const Eye raw = generate_eye(honeybee(), BorderMethod::Linear, no_dedup);
  EXPECT_EQ(raw.ommatidia.size(), 6000u);  // 2600 + 2500 + 450 + 450 tables
  std::size_t padding = 0;
  for (std::size_t z = 0; z < 4; ++z)
    padding += thesis_profile().padding_rows[z] - (raw.generated_per_zone[z] - 1);
  EXPECT_EQ(padding, 450u);
  EXPECT_EQ(raw.ommatidia.size() - thesis_linear().ommatidia.size(), 560u);
  EXPECT_EQ(exact_duplicates(raw.ommatidia), 560u);
  EXPECT_EQ(560u - (padding - 1), 111u);
}

// docs/eyemodel.md (border interpolation): the monoH.FC variant gives 5420 rows.
TEST(ZoneRoutine, ThesisFritschCarlsonGives5420Rows) {
  const Eye eye = generate_eye(honeybee(), BorderMethod::FritschCarlson, thesis_profile());
  EXPECT_EQ(eye.ommatidia.size(), 5420u);
  EXPECT_EQ(eye.count_per_zone(), (std::array<std::size_t, 4>{2483, 2335, 325, 277}));
}

TEST(ZoneRoutine, RowCountsPerZoneForBothBordersAndProfiles) {
  struct Case {
    const char* profile;
    BorderMethod border;
    std::array<std::size_t, 4> zones;
  };
  // Zone 1 of the thesis profile includes its padding (0,0) row.
  const Case cases[] = {
      {"thesis", BorderMethod::Linear, {2494, 2338, 327, 281}},
      {"thesis", BorderMethod::FritschCarlson, {2483, 2335, 325, 277}},
      {"clean", BorderMethod::Linear, {2494, 2338, 350, 282}},
      {"clean", BorderMethod::FritschCarlson, {2483, 2335, 348, 278}},
  };
  for (const auto& c : cases) {
    const auto f = std::string(c.profile) == "thesis" ? Zone3Factor::Thesis : Zone3Factor::Continuous;
    const Eye eye = generate_eye(honeybee(), c.border, profile_by_name(c.profile, f));
    EXPECT_EQ(eye.count_per_zone(), c.zones) << c.profile << " " << to_string(c.border);
    std::printf("%-6s %-15s zones %zu/%zu/%zu/%zu total %zu\n", c.profile,
                to_string(c.border).c_str(), eye.count_per_zone()[0], eye.count_per_zone()[1],
                eye.count_per_zone()[2], eye.count_per_zone()[3], eye.ommatidia.size());
  }
}

// Acceptance 3: no duplicate, no NaN/inf, exactly one (0,0), first.
TEST(ZoneRoutine, CleanProfileHasNoDuplicatesNoNaNAndOneOrigin) {
  for (BorderMethod m : {BorderMethod::Linear, BorderMethod::FritschCarlson}) {
    for (Zone3Factor f : {Zone3Factor::Continuous, Zone3Factor::Thesis}) {
      const Eye eye = generate_eye(honeybee(), m, clean_profile(f));
      EXPECT_EQ(exact_duplicates(eye.ommatidia), 0u);
      std::size_t origins = 0;
      for (const auto& o : eye.ommatidia) {
        ASSERT_TRUE(std::isfinite(o.azimuth_deg) && std::isfinite(o.elevation_deg));
        origins += o.azimuth_deg == 0 && o.elevation_deg == 0;
      }
      EXPECT_EQ(origins, 1u);
      EXPECT_EQ(eye.ommatidia.front().azimuth_deg, 0.0);
      EXPECT_EQ(eye.ommatidia.front().elevation_deg, 0.0);
    }
  }
}

// Acceptance 3: clean differs from thesis exactly by the documented artefacts
// (docs/clean-vs-thesis.md). Both with the same zone-3 factor, so only the
// implementation accidents differ:
//  * truncated deg->rad constant: 5373 ommatidia shift, by at most 4.32e-6 deg;
//  * (0,0): at row 2494 (padding) in thesis, row 1 (generated) in clean;
//  * double walk of the frontal e = 0 row: thesis has 2 extra points,
//    (-7.5665, 0) and (-11.607, 0), from zone 3;
//  * nothing else: no point of clean is missing from thesis.
TEST(ZoneRoutine, CleanDiffersFromThesisExactlyByDocumentedArtefacts) {
  const Eye thesis = thesis_linear();
  const Eye clean = generate_eye(honeybee(), BorderMethod::Linear, clean_profile(Zone3Factor::Thesis));
  const Matching m = match(thesis.ommatidia, clean.ommatidia, 1e-5);
  ASSERT_EQ(m.only_a.size(), 2u);
  EXPECT_EQ(m.only_b.size(), 0u);
  std::vector<double> extra = {m.only_a[0].azimuth_deg, m.only_a[1].azimuth_deg};
  std::sort(extra.begin(), extra.end());
  EXPECT_NEAR(extra[0], -11.607, 5e-4);
  EXPECT_NEAR(extra[1], -7.5665, 5e-4);
  EXPECT_EQ(m.only_a[0].elevation_deg, 0.0);
  EXPECT_EQ(m.only_a[0].zone, 3);
  EXPECT_EQ(m.moved, 5373u);
  EXPECT_LT(m.max_shift, 4.4e-6);
  EXPECT_GT(m.max_shift, 4.2e-6);

  // With the exact constant in the thesis profile nothing moves any more.
  ZoneRoutineOptions exact = thesis_profile();
  exact.truncated_deg_to_rad = false;
  const Matching m2 = match(generate_eye(honeybee(), BorderMethod::Linear, exact).ommatidia,
                            clean.ommatidia, 1e-12);
  EXPECT_EQ(m2.moved, 0u);
  EXPECT_EQ(m2.only_a.size(), 2u);
  EXPECT_EQ(m2.only_b.size(), 0u);
}

// The one modelling choice: zone 3's factor. The rows -50 < e < 0 of zone 3
// hold 163 ommatidia with the thesis factor (90-e)/40 and 189 with the
// continuous (50-|e|)/50; every other ommatidium is identical.
TEST(ZoneRoutine, Zone3FactorChangesOnlyZone3RowsAboveMinus50) {
  const Eye thesis_f = generate_eye(honeybee(), BorderMethod::Linear, clean_profile(Zone3Factor::Thesis));
  const Eye cont_f =
      generate_eye(honeybee(), BorderMethod::Linear, clean_profile(Zone3Factor::Continuous));
  const Matching m = match(thesis_f.ommatidia, cont_f.ommatidia, 1e-12);
  EXPECT_EQ(m.only_a.size(), 163u);
  EXPECT_EQ(m.only_b.size(), 189u);
  EXPECT_EQ(m.moved, 0u);
  for (const auto* v : {&m.only_a, &m.only_b})
    for (const auto& o : *v) {
      EXPECT_EQ(o.zone, 3);
      EXPECT_GT(o.elevation_deg, -50.0);
      EXPECT_LT(o.elevation_deg, 0.0);
    }
}

// The continuous factor removes the jump of zone 3's rule at e = -50.
TEST(ZoneRoutine, ContinuousZone3FactorIsContinuousAtMinus50) {
  const auto& g = honeybee().angles;
  for (double a : {-1.0, -20.0, -44.0}) {
    const double above = *horizontal_angle_deg(3, a, -50 + 1e-9, g, clean_profile());
    const double at = *horizontal_angle_deg(3, a, -50, g, clean_profile());
    EXPECT_NEAR(above, at, 1e-8);
    const double above_thesis = *horizontal_angle_deg(3, a, -50 + 1e-9, g, thesis_profile());
    EXPECT_GT(std::fabs(above_thesis - at), 0.01);  // the thesis rule jumps there
  }
}

// The step formula: consecutive ommatidia of a row are exactly the rule's
// great-circle angle apart.
TEST(ZoneRoutine, NeighboursInARowAreOneHorizontalAngleApart) {
  const auto opt = clean_profile();
  const Eye eye = generate_eye(honeybee(), BorderMethod::Linear, opt);
  constexpr double d2r = M_PI / 180;
  std::size_t checked = 0;
  for (std::size_t i = 1; i < eye.ommatidia.size(); ++i) {
    const auto& p = eye.ommatidia[i - 1];
    const auto& q = eye.ommatidia[i];
    if (p.zone != q.zone || p.row != q.row) continue;
    const double h = *horizontal_angle_deg(p.zone, p.azimuth_deg, p.elevation_deg,
                                           honeybee().angles, opt);
    // Haversine (same elevation in a row) for accuracy at small angles.
    const double dlon = (q.azimuth_deg - p.azimuth_deg) * d2r;
    const double hav = std::cos(p.elevation_deg * d2r) * std::cos(q.elevation_deg * d2r) *
                       std::sin(dlon / 2) * std::sin(dlon / 2);
    const double dist = 2 * std::asin(std::sqrt(hav)) / d2r;
    ASSERT_NEAR(dist, h, 1e-9) << "zone " << p.zone << " row " << p.row << " a " << p.azimuth_deg;
    ++checked;
  }
  EXPECT_GT(checked, 5000u);
}

TEST(ZoneRoutine, RowElevationsFollowClosedForm) {
  // |e_k| = c (q^k - 1), c = 45, q = 61/60 for the bee (Stürzl et al. 2010; thesis §4.1.1).
  const auto rows = row_elevations_deg(honeybee().angles);
  ASSERT_EQ(rows.size(), 67u);  // k = 0..66; e_67 = 91.2 ends the loop
  for (std::size_t k = 0; k < rows.size(); ++k)
    EXPECT_NEAR(rows[k], 45 * (std::pow(61.0 / 60.0, static_cast<double>(k)) - 1), 5e-12);
  EXPECT_NEAR(rows[64], 84.6110204510908, 1e-12);
  EXPECT_NEAR(rows[66], 88.9673908606969, 1e-12);
}

TEST(ZoneRoutine, AzimuthStepLeavesDomainCleanly) {
  // sin(h/2)/cos(e) > 1 exactly when |e| > 90 - h/2.
  EXPECT_TRUE(azimuth_step_deg(3.7, 90 - 3.7 / 2 - 1e-9, M_PI / 180).has_value());
  EXPECT_FALSE(azimuth_step_deg(3.7, 90 - 3.7 / 2 + 1e-9, M_PI / 180).has_value());
  EXPECT_FALSE(azimuth_step_deg(3.7, 90, M_PI / 180).has_value());
  EXPECT_FALSE(azimuth_step_deg(std::nan(""), 0, M_PI / 180).has_value());
  EXPECT_NEAR(*azimuth_step_deg(3.7, 0, 0.01745329251), 3.69999999789208, 1e-13);
  EXPECT_NEAR(*azimuth_step_deg(3.7, 0, M_PI / 180), 3.7, 1e-13);
}

TEST(OmmatidiaCsv, RoundTripsEveryDoubleExactly) {
  const Eye eye = generate_eye(honeybee(), BorderMethod::Linear, clean_profile());
  const auto back = parse_ommatidia_csv(format_ommatidia_csv(eye.ommatidia), "mem");
  ASSERT_EQ(back.size(), eye.ommatidia.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    ASSERT_EQ(back[i].azimuth_deg, eye.ommatidia[i].azimuth_deg);
    ASSERT_EQ(back[i].elevation_deg, eye.ommatidia[i].elevation_deg);
  }
}

TEST(OmmatidiaCsv, BadLinesNameLineAndField) {
  try {
    parse_ommatidia_csv("1,2\n3,nan\n", "eye.csv");
    FAIL();
  } catch (const beeview::InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "elevation");
    EXPECT_EQ(std::string(e.what()), "eye.csv:2: elevation: not a finite number: 'nan'");
  }
  EXPECT_THROW(parse_ommatidia_csv("1,2\n3\n", "x"), beeview::InputError);
  EXPECT_THROW(parse_ommatidia_csv("1,95\n", "x"), beeview::InputError);
  EXPECT_THROW(parse_ommatidia_csv("\n\n", "x"), beeview::InputError);
}
