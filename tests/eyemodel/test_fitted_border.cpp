// The Ceres-fitted border (`--border fitted`): shape guarantees, robustness,
// convergence from a bad start, cross-validated penalty, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "beeview/eyemodel/fitted_border.h"
#include "beeview/eyemodel/zone_routine.h"
#include "beeview/core/input_error.h"

using namespace beeview::eye;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

int sign_changes(const std::vector<double>& v, double tol) {
  int changes = 0, last = 0;
  for (std::size_t i = 1; i < v.size(); ++i) {
    const double d = v[i] - v[i - 1];
    const int s = d > tol ? 1 : (d < -tol ? -1 : 0);
    if (s != 0) {
      if (last != 0 && s != last) ++changes;
      last = s;
    }
  }
  return changes;
}

BorderTable table_of(const std::vector<std::pair<double, double>>& pts) {
  std::vector<BorderPoint> p;
  for (auto [e, a] : pts) p.push_back({e, a});
  return make_border_table(p, "test", "border");
}

}  // namespace

TEST(BSplineCurve, PartitionOfUnityAndDerivativesMatchFiniteDifferences) {
  // Constant coefficients give a constant curve; the derivatives of a generic
  // curve match central differences.
  const std::vector<double> knots = {0, 0, 0, 0, 1, 2.5, 4, 4, 4, 4};
  const BSplineCurve flat(knots, std::vector<double>(6, 7.0));
  for (double e = 0; e <= 4; e += 0.37) EXPECT_NEAR(flat.evaluate(e), 7.0, 1e-12);
  const BSplineCurve c(knots, {1, -2, 3, 0.5, 4, -1});
  EXPECT_NEAR(c.evaluate(0), 1, 1e-12);  // clamped: the end coefficients are met
  EXPECT_NEAR(c.evaluate(4), -1, 1e-12);
  for (double e : {0.3, 1.7, 2.2, 3.1, 3.9}) {
    const double h = 1e-5;
    EXPECT_NEAR(c.derivative(e), (c.evaluate(e + h) - c.evaluate(e - h)) / (2 * h), 1e-6) << e;
    EXPECT_NEAR(c.second_derivative(e), (c.derivative(e + h) - c.derivative(e - h)) / (2 * h), 1e-5) << e;
  }
  EXPECT_THROW(BSplineCurve(knots, {1, 2, 3}), std::invalid_argument);
}

TEST(FittedBorder, HoneybeeResidualsAreSmallAndCapsExact) {
  const Species& bee = honeybee();
  const BorderSideFit lat = fit_border_side_cv(bee.lateral, {}, "honeybee", "lateral");
  const BorderSideFit fro = fit_border_side_cv(bee.frontal, {}, "honeybee", "frontal");
  for (const BorderSideFit* f : {&lat, &fro}) {
    EXPECT_TRUE(f->converged);
    EXPECT_EQ(f->residual_deg.front(), 0.0);
    EXPECT_EQ(f->residual_deg.back(), 0.0);
    ASSERT_EQ(f->residual_deg.size(), 17u);
  }
  // The measured figures of docs/eyemodel.md (azimuth degrees).
  EXPECT_LT(lat.rms_deg, 0.1);
  EXPECT_LT(lat.max_abs_deg, 0.2);
  EXPECT_LT(fro.rms_deg, 0.4);
  EXPECT_LT(fro.max_abs_deg, 0.8);
  // The lateral LOO error is flat over 1e-3 .. 0.1 (a near-tie); frontal has a clear minimum.
  EXPECT_LE(lat.penalty, 0.1);
  EXPECT_EQ(fro.penalty, 10.0);
  // The great-circle residual is the azimuth residual shrunk by cos(e).
  EXPECT_NEAR(fro.residual_arc_deg[15], fro.residual_deg[15] * std::cos(68.1 * kDeg), 1e-4);
}

TEST(FittedBorder, NoOvershootAndNoDentBetweenNeighbouringPoints) {
  // The data of each side fall to one extreme and rise again (lateral: minimum
  // at the equator; frontal: maximum near it). The fitted border has exactly
  // one turning point, stays inside the data's range (widened by the largest
  // residual: a smoothing fit need not pass through the extreme point), and
  // between neighbouring points away from the turn it is monotone, so it lies
  // between its values at the two points.
  const Species& bee = honeybee();
  for (const BorderTable* t : {&bee.lateral, &bee.frontal}) {
    const BorderSideFit fit = fit_border_side_cv(*t, {}, "honeybee", "side");
    const FittedBorder border(fit, 0.0);
    double lo = 1e9, hi = -1e9;
    for (const BorderPoint& p : t->points) lo = std::min(lo, p.azimuth_deg), hi = std::max(hi, p.azimuth_deg);
    lo -= fit.max_abs_deg;
    hi += fit.max_abs_deg;
    std::vector<double> values;
    for (double e = t->min_elevation_deg(); e <= t->max_elevation_deg(); e += 0.01) {
      values.push_back(border.azimuth_deg(e));
      ASSERT_GE(values.back(), lo - 1e-9) << e;
      ASSERT_LE(values.back(), hi + 1e-9) << e;
    }
    EXPECT_EQ(sign_changes(values, 1e-12), 1);
    // Intervals whose coefficient steps all share a sign: monotone inside.
    int checked = 0;
    for (std::size_t i = 1; i + 2 < t->points.size(); ++i) {
      const double e0 = t->points[i].elevation_deg, e1 = t->points[i + 1].elevation_deg;
      // Spline interval i-1 (interior knots start at point 1) is governed by steps i-1 .. i+1.
      const int s0 = fit.step_signs[i - 1], s1 = fit.step_signs[i], s2 = fit.step_signs[i + 1];
      if (!(s0 == s1 && s1 == s2 && s0 != 0)) continue;
      const double a0 = border.azimuth_deg(e0), a1 = border.azimuth_deg(e1);
      for (double e = e0; e <= e1; e += (e1 - e0) / 200.0) {
        const double a = border.azimuth_deg(e);
        ASSERT_GE(a, std::min(a0, a1) - 1e-9) << e;
        ASSERT_LE(a, std::max(a0, a1) + 1e-9) << e;
      }
      ++checked;
    }
    EXPECT_GE(checked, 10);
  }
}

TEST(FittedBorder, FollowsAKnownSmoothCurve) {
  // Points sampled from a(e) = 150 + 0.008 e^2 with caps: the fit reproduces the
  // curve between the points to a small fraction of a degree of great-circle
  // angle (the error that the objective weighs).
  std::vector<std::pair<double, double>> pts = {{-75, 270}};
  for (double e = -70; e <= 70; e += 10) pts.push_back({e, 150 + 0.008 * e * e});
  pts.push_back({72, 270});
  const BorderSideFit fit = fit_border_side_cv(table_of(pts), {}, "synthetic", "lateral");
  const FittedBorder border(fit, 300.0);
  for (double e = -70; e <= 70; e += 0.5)
    EXPECT_NEAR(std::cos(e * kDeg) * (border.azimuth_deg(e) - (150 + 0.008 * e * e)), 0.0, 0.11) << e;
  for (double e = -50; e <= 50; e += 0.5) EXPECT_NEAR(border.azimuth_deg(e), 150 + 0.008 * e * e, 0.05) << e;
  EXPECT_EQ(border.azimuth_deg(80), 300.0);
  EXPECT_TRUE(std::isnan(border.azimuth_deg(NAN)));
}

TEST(FittedBorder, OneBadPointCannotBendIt) {
  // 30 degrees added to one lateral point: the robust loss lets the curve
  // ignore it; two or more points away nothing moves by more than 0.3 degree.
  const Species& bee = honeybee();
  BorderFitOptions o;
  const BorderSideFit clean = fit_border_side(bee.lateral, 0.1, o, "honeybee", "lateral");
  std::vector<BorderPoint> pts = bee.lateral.points;
  const std::size_t bad = 5;  // e = -30.3
  pts[bad].azimuth_deg += 30.0;
  const BorderSideFit dirty = fit_border_side(make_border_table(pts, "t", "b"), 0.1, o, "honeybee", "lateral");
  const FittedBorder a(clean, 0.0), b(dirty, 0.0);
  EXPECT_LT(std::abs(b.azimuth_deg(pts[bad].elevation_deg) - a.azimuth_deg(pts[bad].elevation_deg)), 3.0);
  EXPECT_GT(dirty.residual_deg[bad], -30.0);
  EXPECT_LT(dirty.residual_deg[bad], -27.0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i + 1 >= bad && i <= bad + 1) continue;
    EXPECT_NEAR(b.azimuth_deg(pts[i].elevation_deg), a.azimuth_deg(pts[i].elevation_deg), 0.3) << i;
  }
}

TEST(FittedBorder, ConvergesFromADeliberatelyBadStart) {
  // Bad start: every coefficient 0 with unit steps (150+ degrees off). Ceres
  // reaches the same optimum as from the data-based start.
  const Species& bee = honeybee();
  for (const BorderTable* t : {&bee.lateral, &bee.frontal}) {
    BorderFitOptions good, bad;
    bad.start = FitStart::Bad;
    const BorderSideFit g = fit_border_side(*t, 10.0, good, "honeybee", "side");
    const BorderSideFit b = fit_border_side(*t, 10.0, bad, "honeybee", "side");
    EXPECT_TRUE(b.converged);
    EXPECT_NEAR(b.final_cost, g.final_cost, 1e-6 * g.final_cost + 1e-9);
    const FittedBorder fg(g, 0), fb(b, 0);
    for (double e = t->min_elevation_deg(); e <= t->max_elevation_deg(); e += 0.5)
      EXPECT_NEAR(fb.azimuth_deg(e), fg.azimuth_deg(e), 1e-3) << e;
  }
}

TEST(FittedBorder, PenaltyIsTheCrossValidationMinimum) {
  const Species& bee = honeybee();
  const BorderFitOptions o;
  for (const BorderTable* t : {&bee.lateral, &bee.frontal}) {
    const BorderSideFit f = fit_border_side_cv(*t, o, "honeybee", "side");
    ASSERT_EQ(f.cv_rms_arc_deg_per_penalty.size(), o.penalty_grid.size());
    std::size_t best = 0;
    for (std::size_t p = 0; p < o.penalty_grid.size(); ++p)
      if (f.cv_rms_arc_deg_per_penalty[p] < f.cv_rms_arc_deg_per_penalty[best] * (1 - 1e-9)) best = p;
    // Ties go to the smoother (larger) penalty.
    for (std::size_t p = best + 1; p < o.penalty_grid.size(); ++p)
      if (f.cv_rms_arc_deg_per_penalty[p] <= f.cv_rms_arc_deg_per_penalty[best] * (1 + 1e-9)) best = p;
    EXPECT_EQ(f.penalty, o.penalty_grid[best]);
    // Out-of-sample, the fitted border predicts left-out points better than
    // the linear interpolation (great-circle RMS).
    EXPECT_LT(f.cv_rms_arc_deg, f.cv_linear_rms_arc_deg);
    EXPECT_GT(f.cv_fc_rms_arc_deg, 0.0);
  }
}

TEST(FittedBorder, TooFewPointsIsAClearError) {
  const BorderTable six = table_of({{-70, 270}, {-40, 170}, {-10, 158}, {10, 158}, {40, 180}, {69, 270}});
  EXPECT_NO_THROW(fit_border_side(six, 1.0, {}, "my.json", "border.lateral"));
  try {
    fit_border_side_cv(six, {}, "my.json", "border.lateral");
    FAIL() << "expected InputError";
  } catch (const beeview::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("my.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("border.lateral"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("at least 7 points"), std::string::npos) << e.what();
  }
  const BorderTable five = table_of({{-70, 270}, {-40, 170}, {0, 158}, {40, 180}, {69, 270}});
  EXPECT_THROW(fit_border_side(five, 1.0, {}, "my.json", "border.lateral"), beeview::InputError);
  BorderFitOptions nan_scale;
  nan_scale.loss_scale_deg = NAN;
  EXPECT_THROW(fit_border_side(six, 1.0, nan_scale, "x", "y"), beeview::InputError);
  EXPECT_THROW(fit_border_side(six, NAN, {}, "x", "y"), beeview::InputError);
  // Through the zone routine's factory too.
  EXPECT_THROW(make_border(five, BorderMethod::Fitted, 300), beeview::InputError);
}

TEST(FittedBorder, DrivesTheZoneRoutine) {
  // The fitted border changes the eye only near the border: the count stays
  // within 2 % of the linear border's.
  const Eye lin = generate_eye(honeybee(), BorderMethod::Linear, clean_profile());
  const Eye fit = generate_eye(honeybee(), BorderMethod::Fitted, clean_profile());
  EXPECT_EQ(lin.ommatidia.size(), 5464u);
  EXPECT_NEAR(static_cast<double>(fit.ommatidia.size()), 5464.0, 0.02 * 5464);
  EXPECT_NE(fit.ommatidia.size(), lin.ommatidia.size());
}

TEST(FittedBorder, FlatDataGiveAFlatCurveAndBadTablesAreInputErrors) {
  // A plateau: the held steps keep the curve flat (no invented turning points).
  const BorderTable flat = table_of({{-70, 270}, {-50, 170}, {-30, 170}, {-10, 170}, {10, 170}, {30, 170},
                                     {50, 170}, {69, 270}});
  const BorderSideFit f = fit_border_side_cv(flat, {}, "flat", "border");
  const FittedBorder b(f, 0.0);
  for (double e = -50; e <= 50; e += 0.25) ASSERT_NEAR(b.azimuth_deg(e), 170.0, 1e-6) << e;
  // Unsorted, NaN or duplicate points given directly: InputError, not a crash.
  BorderTable raw;
  raw.points = {{-70, 270}, {-40, 170}, {-10, 158}, {10, 158}, {40, 180}, {69, 270}, {0, NAN}};
  EXPECT_THROW(fit_border_side(raw, 1.0, {}, "raw", "border"), beeview::InputError);
  raw.points.back() = {10, 150};
  EXPECT_THROW(fit_border_side(raw, 1.0, {}, "raw", "border"), beeview::InputError);
  raw.points.back() = {0, 157};  // unsorted but valid: sorted on the way in
  EXPECT_NO_THROW(fit_border_side(raw, 1.0, {}, "raw", "border"));
  EXPECT_THROW(FittedBorder(BorderSideFit{}, 0.0), std::invalid_argument);
}
