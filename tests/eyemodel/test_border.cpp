// Border interpolation: linear and Fritsch–Carlson (R's monoH.FC).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <cmath>
#include <cstdio>
#include <vector>

#include "beeview/eyemodel/border.h"
#include "beeview/eyemodel/species.h"

using namespace beeview::eye;
using beeview::MonotoneCubic;

namespace {

MonotoneCubic spline_of(const BorderTable& t) {
  std::vector<double> x, y;
  for (const auto& p : t.points) {
    x.push_back(p.elevation_deg);
    y.push_back(p.azimuth_deg);
  }
  return MonotoneCubic(x, y);
}

}  // namespace

// Hand derivation for x = 0, 1, 2, 3, 4 and y = 0, 1, 1.2, 5, 5.
//  Secants: S = [1, 0.2, 3.8, 0].
//  Initial slopes: m0 = S0 = 1, m1 = (1 + 0.2)/2 = 0.6, m2 = (0.2 + 3.8)/2 = 2,
//                  m3 = (3.8 + 0)/2 = 1.9, m4 = S3 = 0.
//  Interval 0: a = m0/S0 = 1, b = m1/S0 = 0.6: 2a+b-3 = -0.4 <= 0, no change.
//  Interval 1: a = 0.6/0.2 = 3, b = 2/0.2 = 10: 2a+b-3 = 13 > 0, a+2b-3 = 20 > 0,
//              a(13 + 20) = 99 < 13² = 169  -> rescale by tau = 3/sqrt(9 + 100):
//              m1 = tau a S1 = 1.8/sqrt(109), m2 = tau b S1 = 6/sqrt(109).
//  Interval 2: a = m2/3.8 = 0.1512, b = m3/3.8 = 0.5: 2a+b-3 < 0, no change.
//  Interval 3: S3 = 0 -> m3 = m4 = 0.
//  Hermite at the midpoint t = 1/2 of [x_k, x_k + 1] (h = 1):
//    p = (y_k + y_{k+1})/2 + (m_k - m_{k+1})/8.
TEST(FritschCarlson, MatchesHandDerivationOnFourIntervals) {
  const MonotoneCubic s({0, 1, 2, 3, 4}, {0, 1, 1.2, 5, 5});
  const double r109 = std::sqrt(109.0);
  const std::vector<double> m = {1, 1.8 / r109, 6 / r109, 0, 0};
  ASSERT_EQ(s.slopes().size(), m.size());
  for (std::size_t k = 0; k < m.size(); ++k) EXPECT_NEAR(s.slopes()[k], m[k], 1e-15) << "knot " << k;
  EXPECT_EQ(s.rescaled_intervals(), std::vector<int>({1}));

  EXPECT_NEAR(s.evaluate(0.5), 0.5 + (1 - 1.8 / r109) / 8, 1e-15);           // 0.603449
  EXPECT_NEAR(s.evaluate(1.5), 1.1 + (1.8 / r109 - 6 / r109) / 8, 1e-15);   // 1.049714
  EXPECT_NEAR(s.evaluate(2.5), 3.1 + (6 / r109 - 0) / 8, 1e-15);            // 3.171837
  EXPECT_DOUBLE_EQ(s.evaluate(3.5), 5.0);                                   // flat interval
  // Quarter point of interval 1 (t = 1/4): h00 = 27/32, h10 = 9/64, h01 = 5/32, h11 = -3/64.
  EXPECT_NEAR(s.evaluate(1.25), 27.0 / 32 * 1 + 9.0 / 64 * (1.8 / r109) + 5.0 / 32 * 1.2 -
                                    3.0 / 64 * (6 / r109),
              1e-15);
  // Linear extrapolation with the end slopes (R's splinefunH0).
  EXPECT_NEAR(s.evaluate(-2), -2.0, 1e-15);
  EXPECT_NEAR(s.evaluate(6), 5.0, 1e-15);
}

TEST(FritschCarlson, ReproducesSeidlPointsExactly) {
  for (const BorderTable* t : {&honeybee().lateral, &honeybee().frontal}) {
    FritschCarlsonBorder b(*t, 999);
    for (const auto& p : t->points) EXPECT_EQ(b.azimuth_deg(p.elevation_deg), p.azimuth_deg);
  }
}

// Derivative at `at` of the cubic through four values of the spline inside
// [a, b] (Lagrange form, exact for a cubic): independent of derivative().
double cubic_derivative_from_values(const MonotoneCubic& s, double a, double b, double at) {
  const double x[4] = {a + 0.2 * (b - a), a + 0.4 * (b - a), a + 0.6 * (b - a), a + 0.8 * (b - a)};
  double d = 0;
  for (int i = 0; i < 4; ++i) {
    double li = 0;  // L_i'(at) = sum_j prod_{k != i, j} (at - x_k) / prod_{k != i} (x_i - x_k)
    for (int j = 0; j < 4; ++j) {
      if (j == i) continue;
      double term = 1;
      for (int k = 0; k < 4; ++k)
        if (k != i && k != j) term *= at - x[k];
      li += term;
    }
    double denom = 1;
    for (int k = 0; k < 4; ++k)
      if (k != i) denom *= x[i] - x[k];
    d += s.evaluate(x[i]) * li / denom;
  }
  return d;
}

// C1: at every interior knot the cubic of the interval on the left and the one
// on the right have the same slope (1e-9, relative to the slope scale). Each
// side's slope is recovered from values of evaluate() inside its interval.
TEST(FritschCarlson, IsC1AtEveryKnot) {
  for (const BorderTable* t : {&honeybee().lateral, &honeybee().frontal}) {
    const MonotoneCubic s = spline_of(*t);
    const auto& x = s.knots();
    for (std::size_t k = 1; k + 1 < x.size(); ++k) {
      const double left = cubic_derivative_from_values(s, x[k - 1], x[k], x[k]);
      const double right = cubic_derivative_from_values(s, x[k], x[k + 1], x[k]);
      EXPECT_NEAR(left, right, 1e-9 * (1 + std::fabs(left))) << "knot " << k << " at e = " << x[k];
      EXPECT_NEAR(right, s.slopes()[k], 1e-9 * (1 + std::fabs(right)));
      EXPECT_NEAR(s.derivative(x[k], true), left, 1e-9 * (1 + std::fabs(left)));
    }
    // The analytic derivative agrees with central differences inside intervals.
    for (std::size_t k = 0; k + 1 < x.size(); ++k) {
      const double mid = (x[k] + x[k + 1]) / 2, h = 1e-5;
      const double fd = (s.evaluate(mid + h) - s.evaluate(mid - h)) / (2 * h);
      EXPECT_NEAR(s.derivative(mid), fd, 1e-6 * (1 + std::fabs(fd)));
    }
  }
}

// docs/eyemodel.md (border interpolation): only the slopes at knots 2,3 of B12 (e = -69.7, -60.2) and 8,9 of
// B34 (e = -9.9, 0.0) get rescaled (1-based knots, i.e. intervals 1 and 7).
TEST(FritschCarlson, RescalesTheSameIntervalsAsR) {
  EXPECT_EQ(spline_of(honeybee().lateral).rescaled_intervals(), std::vector<int>({1}));
  EXPECT_EQ(spline_of(honeybee().frontal).rescaled_intervals(), std::vector<int>({7}));
}

// R's monoH.FC overshoots between e = 0 and 9.9 on the frontal border:
// maximum -14.3448 at e ≈ 7.52, above the data maximum -14.4 (docs/eyemodel.md).
TEST(FritschCarlson, ReproducesRFrontalOvershoot) {
  FritschCarlsonBorder b(honeybee().frontal, -200);
  double best = -1e9, best_e = 0;
  for (int i = 0; i <= 99000; ++i) {
    const double e = i * 1e-4;
    if (b.azimuth_deg(e) > best) best = b.azimuth_deg(e), best_e = e;
  }
  EXPECT_NEAR(best, -14.3448, 5e-5);
  EXPECT_NEAR(best_e, 7.52, 0.005);
  EXPECT_GT(best, -14.4);
}

// docs/eyemodel.md: max |FC - linear| inside the range: 12.39 (B12), 13.21 (B34), as
// sampled on a 0.1 degree grid (the continuous maxima are 12.3878 at e = 64.677
// and 13.2154 at e = 64.858).
TEST(FritschCarlson, DeviatesFromLinearAsRDoes) {
  const Species& s = honeybee();
  const std::pair<const BorderTable*, double> cases[] = {{&s.lateral, 12.39}, {&s.frontal, 13.21}};
  for (const auto& [t, expected] : cases) {
    LinearBorder lin(*t, 0);
    FritschCarlsonBorder fc(*t, 0);
    double worst = 0;
    for (int i = 0; i <= 1435; ++i) {
      const double e = -74.5 + 0.1 * i;
      worst = std::max(worst, std::fabs(fc.azimuth_deg(e) - lin.azimuth_deg(e)));
    }
    EXPECT_NEAR(worst, expected, 0.005);
  }
}

TEST(FritschCarlson, FlatSegmentStaysFlatAndSingleSegmentIsLinear) {
  const MonotoneCubic flat({0, 10, 20, 30}, {5, 7, 7, 9});
  for (double x = 10; x <= 20; x += 0.5) EXPECT_DOUBLE_EQ(flat.evaluate(x), 7.0);
  EXPECT_EQ(flat.slopes()[1], 0.0);
  EXPECT_EQ(flat.slopes()[2], 0.0);
  const MonotoneCubic one({-10, 10}, {100, 140});
  for (double x = -10; x <= 10; x += 0.25) EXPECT_NEAR(one.evaluate(x), 120 + 2 * x, 1e-12);
}

TEST(FritschCarlson, RejectsBadKnots) {
  EXPECT_THROW(MonotoneCubic({0}, {1}), std::invalid_argument);
  EXPECT_THROW(MonotoneCubic({0, 0}, {1, 2}), std::invalid_argument);
  EXPECT_THROW(MonotoneCubic({0, 1}, {1}), std::invalid_argument);
}

TEST(LinearBorder, InterpolatesBetweenPointsAndUsesOutsideConstant) {
  LinearBorder b(honeybee().lateral, 300);
  EXPECT_EQ(b.azimuth_deg(0.0), 156.7);
  EXPECT_NEAR(b.azimuth_deg(5.1), (156.7 + 158.5) / 2, 1e-12);
  EXPECT_EQ(b.azimuth_deg(69.0), 270.0);
  EXPECT_EQ(b.azimuth_deg(69.0001), 300.0);
  EXPECT_EQ(b.azimuth_deg(-74.5001), 300.0);
  EXPECT_TRUE(std::isnan(b.azimuth_deg(std::nan(""))));
}

TEST(BorderMethod, ParsesNamesAndRejectsOthers) {
  EXPECT_EQ(parse_border_method("linear"), BorderMethod::Linear);
  EXPECT_EQ(parse_border_method("fritsch-carlson"), BorderMethod::FritschCarlson);
  EXPECT_THROW(parse_border_method("cubic"), std::invalid_argument);
}

// Flight paths (Extrema::Flat): zero slope where the data turn back, so every
// piece stays between its two knot values. R's variant (AsR, the eye border)
// overshoots there: on the gap track of HardCases.TrackWhoseFixesSitAroundOne
// LongGapIsBridgedWithoutOvershoot it dips 0.19 m below both fixes of the gap.
TEST(FritschCarlson, FlatExtremaKeepEveryPieceBetweenItsKnotsWhereRsVariantOvershoots) {
  const std::vector<double> t = {0, 1, 2, 62, 63, 64}, y = {0, 0.1, 0, 0.2, 0, 0.1};
  const MonotoneCubic flat(t, y, MonotoneCubic::Extrema::Flat), as_r(t, y);
  double r_min = 0;
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    const double lo = std::min(y[k], y[k + 1]), hi = std::max(y[k], y[k + 1]);
    for (int i = 0; i <= 200; ++i) {
      const double x = t[k] + (t[k + 1] - t[k]) * i / 200;
      EXPECT_GE(flat.evaluate(x), lo - 1e-12) << x;
      EXPECT_LE(flat.evaluate(x), hi + 1e-12) << x;
      if (k == 2) r_min = std::min(r_min, as_r.evaluate(x));
    }
    EXPECT_EQ(flat.evaluate(t[k]), y[k]);  // still through every knot
  }
  EXPECT_NEAR(r_min, -0.19, 0.01);  // R's spline: below both fixes of the gap
  // Slopes are zero exactly at the local extrema t = 1, 2, 62, 63.
  for (int k : {1, 2, 3, 4}) EXPECT_EQ(flat.slopes()[k], 0.0) << k;
  // Monotone data are unaffected: the same slopes as R's.
  const std::vector<double> ym = {0, 1, 1.5, 4, 4.2, 9};
  EXPECT_EQ(MonotoneCubic(t, ym, MonotoneCubic::Extrema::Flat).slopes(), MonotoneCubic(t, ym).slopes());
}

// Against an independent implementation: R's splinefun(method = "monoH.FC"),
// run by Debian 12's r-base-core on the Seidl border (scripts/make-fc-table.R
// wrote tests/data/seidl1981_monoH_FC_R.csv), 1201 points per border.
TEST(FritschCarlson, AgreesWithRsSplinefunToOneInATrillion) {
  std::ifstream f(std::string(BEEVIEW_TEST_DATA_DIR) + "/seidl1981_monoH_FC_R.csv");
  ASSERT_TRUE(f) << "tests/data/seidl1981_monoH_FC_R.csv";
  const FritschCarlsonBorder lateral(honeybee().lateral, 0), frontal(honeybee().frontal, 0);
  std::map<std::string, int> points;
  double worst = 0;
  for (std::string line; std::getline(f, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("border,", 0) == 0) continue;
    std::istringstream s(line);
    std::string border, e_text, a_text;
    std::getline(s, border, ',');
    std::getline(s, e_text, ',');
    std::getline(s, a_text, ',');
    const double e = std::stod(e_text), a = std::stod(a_text);
    ASSERT_TRUE(border == "1_2" || border == "3_4") << line;
    const double ours = (border == "1_2" ? lateral : frontal).azimuth_deg(e);
    worst = std::max(worst, std::fabs(ours - a));
    EXPECT_NEAR(ours, a, 1e-12) << "border " << border << " at e = " << e_text;
    ++points[border];
  }
  EXPECT_GE(points["1_2"], 1000);
  EXPECT_GE(points["3_4"], 1000);
  char worst_text[32];
  std::snprintf(worst_text, sizeof worst_text, "%.3g", worst);
  RecordProperty("max_abs_difference_deg", worst_text);
}
