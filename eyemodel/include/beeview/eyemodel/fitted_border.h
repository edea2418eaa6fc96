// A smooth eye border fitted to the measured points with Ceres
// (`--border fitted`; docs/eyemodel.md "Fitted border").
//
// Representation: the first and last table points are the border's closing
// points (caps: in Seidl's table where the border meets the hard azimuth
// limits 270 / -90; there a(e) is nearly vertical and no smooth function of
// elevation can follow it). They are kept exactly, joined by straight
// segments to the curve. Between them (points 1 .. n-2) a clamped cubic
// B-spline in elevation whose knots are those points' elevations. Its shape
// is constrained through the coefficients: the coefficient sequence rises
// where the (median-of-3 smoothed) data rise and falls where they fall
// (where the smoothed data are flat, the raw data decide; where those are
// flat too, the step is held at 0). By the variation-diminishing property of
// B-splines the curve then has no more turning points than that sign pattern
// (no dents between neighbouring points), and on every knot interval whose
// three governing coefficient steps share a sign it is monotone. At a
// turning interval the smooth extreme may lie slightly beyond both
// neighbouring values.
//
// Objective (all in degrees): for every interior point the horizontal
// great-circle residual cos(e_i) (s(e_i) - a_i) under a robust loss of scale
// loss_scale_deg (solved first with Huber's loss, which converges from any
// start, then refined with Cauchy's, whose pull fades for far-off points: one
// bad point cannot bend the curve), plus
// penalty * integral of (cos(e) s''(e))^2 de over the spline's range
// (curvature along the latitude circle, like the residuals). The penalty is
// chosen from penalty_grid by leave-one-out cross-validation over the points
// whose removal leaves the spline's range unchanged (2 .. n-3; leaving out
// point 1 or n-2 would test the straight cap segment, which the penalty does
// not shape), each predicted by the reduced fit; the linear and
// Fritsch–Carlson interpolants are cross-validated on the same points.
#pragma once

#include <string>
#include <vector>

#include "beeview/eyemodel/border.h"
#include "beeview/eyemodel/species.h"

namespace beeview::eye {

// Where the solver starts. DataBased: coefficients from the points (normal
// use). Bad: all coefficients 0 and unit steps (used to show convergence
// from a deliberately poor start).
enum class FitStart { DataBased, Bad };

struct BorderFitOptions {
  double loss_scale_deg = 1.0;  // (0, inf): robust loss scale of the arc residuals
  // Candidate penalty weights, each >= 0 (deg^2 per (deg/deg^2)^2 deg). The
  // grid stops at 100: beyond it the curvature term outweighs the data term
  // so much that the robust fit starts to drop genuine steep points near the
  // caps (at 1000 the honeybee's frontal point at 68.1 deg is missed by 20 deg).
  std::vector<double> penalty_grid = {1e-3, 1e-2, 1e-1, 1.0, 10.0, 100.0};
  FitStart start = FitStart::DataBased;
  int max_iterations = 200;
};

// A cubic B-spline curve a(e) (degrees) on [e_min, e_max].
class BSplineCurve {
 public:
  BSplineCurve() = default;
  // knots: clamped knot vector (first and last value 4 times), nondecreasing;
  // coefficients: knots.size() - 4 values. Throws std::invalid_argument.
  BSplineCurve(std::vector<double> knots, std::vector<double> coefficients);
  // Value at e (clamped to the knot range).
  double evaluate(double e_deg) const;
  // First / second derivative at e (deg/deg, deg/deg^2), clamped like evaluate.
  double derivative(double e_deg) const;
  double second_derivative(double e_deg) const;
  const std::vector<double>& knots() const { return knots_; }
  const std::vector<double>& coefficients() const { return coef_; }

 private:
  std::vector<double> knots_, coef_;
};

// One fitted border side with its diagnostics.
struct BorderSideFit {
  BSplineCurve curve;                 // the smooth part, on [e_1, e_{n-2}]
  BorderPoint lower_cap{}, upper_cap{};  // the first and last table points, kept exactly
  double penalty = 0;                 // chosen from the grid
  std::vector<int> step_signs;        // sign of each coefficient step (+1, -1, 0 = free)
  std::vector<double> residual_deg;   // fitted - measured azimuth per table point (degrees; 0 at the caps)
  std::vector<double> residual_arc_deg;  // horizontal great-circle residual per point
  double rms_deg = 0, max_abs_deg = 0;   // of residual_deg
  double rms_arc_deg = 0, max_abs_arc_deg = 0;
  // Leave-one-out RMS prediction error over points 2 .. n-3 (azimuth
  // degrees and great-circle degrees) for the fitted curve at every grid
  // penalty, and for the linear and Fritsch–Carlson interpolants.
  std::vector<double> cv_rms_deg_per_penalty;
  std::vector<double> cv_rms_arc_deg_per_penalty;
  double cv_rms_deg = 0, cv_rms_arc_deg = 0;  // at the chosen penalty
  double cv_linear_rms_deg = 0, cv_linear_rms_arc_deg = 0;
  double cv_fc_rms_deg = 0, cv_fc_rms_arc_deg = 0;
  int iterations = 0;        // Ceres iterations of the final fit
  bool converged = false;    // Ceres reported convergence
  double final_cost = 0;     // objective at the solution
};

// Fits one side at a fixed penalty (no cross-validation). The table needs at
// least 6 points (2 caps and 4 for the cubic); throws InputError(label, 0,
// field, ...) otherwise.
BorderSideFit fit_border_side(const BorderTable& table, double penalty,
                              const BorderFitOptions& options, const std::string& label,
                              const std::string& field);

// Fits one side with the penalty chosen by leave-one-out cross-validation:
// the smallest cv_rms_arc_deg_per_penalty (ties: the larger, smoother penalty). Fills all diagnostics. Needs at least
// 7 points (one more than the fit, to leave out).
BorderSideFit fit_border_side_cv(const BorderTable& table, const BorderFitOptions& options,
                                 const std::string& label, const std::string& field);

// Border function of a fitted side: outside_deg outside [lower_cap, upper_cap]
// elevations, straight from each cap to the curve's end, the curve between.
class FittedBorder final : public BorderFunction {
 public:
  explicit FittedBorder(const BorderSideFit& fit, double outside_deg);
  double azimuth_deg(double elevation_deg) const override;
  const BSplineCurve& curve() const { return curve_; }

 private:
  BSplineCurve curve_;
  BorderPoint lower_, upper_;
  double lower_join_deg_, upper_join_deg_;  // curve values at its two ends
  double outside_deg_;
};

}  // namespace beeview::eye
