#include "beeview/eyemodel/fitted_border.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "beeview/core/angles.h"
#include "beeview/core/input_error.h"

namespace beeview::eye {

namespace {

constexpr int kDegree = 3;
// Bounds of the log-step parameters: steps between e^-30 (effectively flat)
// and e^12 (~1.6e5 degrees, far beyond any border) keep exp() finite.
constexpr double kLogStepMin = -30.0;
constexpr double kLogStepMax = 12.0;

// Index i of the knot span [t_i, t_{i+1}) holding x, for a clamped knot
// vector; x at the right end uses the last non-empty span.
int find_span(const std::vector<double>& t, int n_coef, double x) {
  if (x >= t[n_coef]) return n_coef - 1;
  if (x <= t[kDegree]) return kDegree;
  const auto it = std::upper_bound(t.begin() + kDegree, t.begin() + n_coef + 1, x);
  return static_cast<int>(it - t.begin()) - 1;
}

// Values of all K basis functions (or their `deriv`-th derivative, deriv in
// 0..2) at x. Cox–de Boor recursion up to degree 3 - deriv, then the
// derivative formula B'_{j,p} = p/(t_{j+p}-t_j) B_{j,p-1} - p/(t_{j+p+1}-t_{j+1}) B_{j+1,p-1}.
std::vector<double> basis(const std::vector<double>& t, double x, int deriv) {
  const int n_coef = static_cast<int>(t.size()) - kDegree - 1;
  x = std::clamp(x, t.front(), t.back());
  const int span = find_span(t, n_coef, x);
  // b[j] holds B_{j,p}(x) for the current degree p, j over all knot spans.
  const int n_spans = static_cast<int>(t.size()) - 1;
  std::vector<double> b(n_spans, 0.0);
  b[span] = 1.0;
  auto ratio = [](double num, double den) { return den > 0 ? num / den : 0.0; };
  for (int p = 1; p <= kDegree - deriv; ++p) {
    std::vector<double> nb(n_spans - p, 0.0);
    for (int j = 0; j < n_spans - p; ++j) {
      nb[j] = ratio(x - t[j], t[j + p] - t[j]) * b[j] + ratio(t[j + p + 1] - x, t[j + p + 1] - t[j + 1]) * b[j + 1];
    }
    b = std::move(nb);
  }
  for (int p = kDegree - deriv + 1; p <= kDegree; ++p) {
    std::vector<double> nb(n_spans - p, 0.0);
    for (int j = 0; j < n_spans - p; ++j) {
      nb[j] = ratio(p, t[j + p] - t[j]) * b[j] - ratio(p, t[j + p + 1] - t[j + 1]) * b[j + 1];
    }
    b = std::move(nb);
  }
  b.resize(n_coef);
  return b;
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

// Clamped cubic knot vector with the table elevations as interior knots.
std::vector<double> knots_at(const std::vector<double>& x) {
  std::vector<double> t;
  for (int i = 0; i < kDegree; ++i) t.push_back(x.front());
  t.insert(t.end(), x.begin(), x.end());
  for (int i = 0; i < kDegree; ++i) t.push_back(x.back());
  return t;
}

// Parameters theta = (c_0, u_0 .. u_{K-2}); coefficient steps
// d_j = sign_j exp(u_j) (sign +-1) or d_j = 0 (sign 0; u_j unused, held constant).
struct Parametrisation {
  std::vector<int> signs;  // K - 1
  void coefficients(const double* theta, std::vector<double>& c, std::vector<double>& dstep) const {
    const std::size_t k = signs.size() + 1;
    c.resize(k);
    dstep.resize(k - 1);
    c[0] = theta[0];
    for (std::size_t j = 0; j + 1 < k; ++j) {
      const double u = theta[j + 1];
      dstep[j] = signs[j] == 0 ? 0.0 : signs[j] * std::exp(u);
      c[j + 1] = c[j] + dstep[j];
    }
  }
};

// r = w (row . c(theta) - target), analytic Jacobian:
// dc_j/dc_0 = 1, dc_j/du_k = dstep_k for k < j.
class LinearResidual final : public ceres::CostFunction {
 public:
  LinearResidual(std::vector<double> row, double target, double weight, const Parametrisation* par)
      : row_(std::move(row)), target_(target), weight_(weight), par_(par) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(static_cast<int>(row_.size()));
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    std::vector<double> c, dstep;
    par_->coefficients(parameters[0], c, dstep);
    residuals[0] = weight_ * (dot(row_, c) - target_);
    if (!std::isfinite(residuals[0])) return false;
    if (jacobians && jacobians[0]) {
      const std::size_t k = row_.size();
      // d r / d u_m = w * dstep_m * sum_{j > m} row_j.
      double tail = 0;
      for (std::size_t m = k - 1; m >= 1; --m) {
        tail += row_[m];
        jacobians[0][m] = weight_ * dstep[m - 1] * tail;
      }
      jacobians[0][0] = weight_ * (tail + row_[0]);
    }
    return true;
  }

 private:
  std::vector<double> row_;
  double target_, weight_;
  const Parametrisation* par_;
};

// Median-of-3 smoothing (end points kept): a single wild point does not
// create a turning point in the shape constraint.
std::vector<double> median3(const std::vector<double>& y) {
  std::vector<double> m = y;
  for (std::size_t i = 1; i + 1 < y.size(); ++i) {
    double a = y[i - 1], b = y[i], c = y[i + 1];
    m[i] = std::max(std::min(a, b), std::min(std::max(a, b), c));
  }
  return m;
}

// Sign of each coefficient step: the sign of the smoothed data's secant on the
// data interval holding the midpoint of the two coefficients' Greville
// abscissae; where the smoothed data are flat (median-of-3 flattens an
// extreme), the raw data's secant; where those are flat too, 0 (the step is
// held at zero: flat data give a flat curve).
std::vector<int> step_signs_for(const std::vector<double>& t, const std::vector<double>& x,
                                const std::vector<double>& y) {
  const int k = static_cast<int>(t.size()) - kDegree - 1;
  const std::vector<double> ys = median3(y);
  std::vector<double> g(k);
  for (int j = 0; j < k; ++j) g[j] = (t[j + 1] + t[j + 2] + t[j + 3]) / 3.0;
  std::vector<int> signs(k - 1);
  auto sign = [](double v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); };
  for (int j = 0; j + 1 < k; ++j) {
    const double mid = 0.5 * (g[j] + g[j + 1]);
    int i = static_cast<int>(std::upper_bound(x.begin(), x.end(), mid) - x.begin()) - 1;
    i = std::clamp(i, 0, static_cast<int>(x.size()) - 2);
    signs[j] = sign(ys[i + 1] - ys[i]);
    if (signs[j] == 0) signs[j] = sign(y[i + 1] - y[i]);
  }
  return signs;
}

struct RawFit {
  BSplineCurve curve;
  std::vector<int> signs;
  int iterations = 0;
  bool converged = false;
  double cost = 0;
};

RawFit fit_points(const std::vector<double>& x, const std::vector<double>& y, double penalty,
                  const BorderFitOptions& options) {
  const std::vector<double> t = knots_at(x);
  const int k = static_cast<int>(t.size()) - kDegree - 1;
  Parametrisation par;
  par.signs = step_signs_for(t, x, y);

  // Start.
  std::vector<double> theta(k, 0.0);
  if (options.start == FitStart::DataBased) {
    const std::vector<double> ys = median3(y);
    std::vector<double> c(k);
    for (int j = 0; j < k; ++j) {
      const double g = (t[j + 1] + t[j + 2] + t[j + 3]) / 3.0;
      int i = static_cast<int>(std::upper_bound(x.begin(), x.end(), g) - x.begin()) - 1;
      i = std::clamp(i, 0, static_cast<int>(x.size()) - 2);
      const double f = (g - x[i]) / (x[i + 1] - x[i]);
      c[j] = ys[i] + f * (ys[i + 1] - ys[i]);
    }
    theta[0] = c[0];
    for (int j = 0; j + 1 < k; ++j) {
      const double d = c[j + 1] - c[j];
      if (par.signs[j] == 0) {
        theta[j + 1] = 0.0;
      } else {
        const double mag = d * par.signs[j];
        theta[j + 1] = std::clamp(std::log(std::max(mag, 1e-3)), kLogStepMin, kLogStepMax);
      }
    }
  }  // Bad: c_0 = 0 and every constrained step e^0 = 1 degree.

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  // Stage 1 uses the convex Huber loss (reliable from any start); stage 2
  // restarts from its solution with the redescending Cauchy loss, whose pull
  // fades for far-off points, so a wild point barely moves the curve.
  std::vector<ceres::LossFunctionWrapper*> losses;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double w = std::max(std::cos(x[i] * kPi / 180.0), 0.0);
    losses.push_back(new ceres::LossFunctionWrapper(new ceres::HuberLoss(options.loss_scale_deg),
                                                    ceres::TAKE_OWNERSHIP));
    problem.AddResidualBlock(new LinearResidual(basis(t, x[i], 0), y[i], w, &par), losses.back(),
                             theta.data());
  }
  if (penalty > 0) {
    // integral of s''^2 over [x_i, x_{i+1}] with s'' linear between p and q:
    // h/3 (p^2 + pq + q^2) = h/4 (p + q)^2 + h/12 (p - q)^2.
    for (std::size_t i = 0; i + 1 < x.size(); ++i) {
      const double h = x[i + 1] - x[i];
      // Curvature measured along the latitude circle, like the residuals:
      // weighted by cos^2 of the interval's middle elevation.
      const double c = std::cos(0.5 * (x[i] + x[i + 1]) * kPi / 180.0);
      const double wp = penalty * c * c;
      const std::vector<double> p = basis(t, x[i], 2);
      // The left limit at x_{i+1}: evaluate just inside the interval.
      const std::vector<double> q = basis(t, x[i + 1] - 1e-9 * h, 2);
      std::vector<double> sum(k), diff(k);
      for (int j = 0; j < k; ++j) {
        sum[j] = p[j] + q[j];
        diff[j] = p[j] - q[j];
      }
      problem.AddResidualBlock(new LinearResidual(sum, 0.0, std::sqrt(wp * h / 4.0), &par), nullptr,
                               theta.data());
      problem.AddResidualBlock(new LinearResidual(diff, 0.0, std::sqrt(wp * h / 12.0), &par), nullptr,
                               theta.data());
    }
  }
  std::vector<int> held;
  for (int j = 0; j + 1 < k; ++j) {
    if (par.signs[j] != 0) {
      problem.SetParameterLowerBound(theta.data(), j + 1, kLogStepMin);
      problem.SetParameterUpperBound(theta.data(), j + 1, kLogStepMax);
    } else {
      held.push_back(j + 1);
    }
  }
  if (!held.empty()) problem.SetManifold(theta.data(), new ceres::SubsetManifold(k, held));
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  ceres::Solver::Summary stage1, summary;
  ceres::Solve(so, &problem, &stage1);
  for (ceres::LossFunctionWrapper* loss : losses)
    loss->Reset(new ceres::CauchyLoss(options.loss_scale_deg), ceres::TAKE_OWNERSHIP);
  ceres::Solve(so, &problem, &summary);

  RawFit fit;
  std::vector<double> c, dstep;
  par.coefficients(theta.data(), c, dstep);
  fit.curve = BSplineCurve(t, c);
  fit.signs = par.signs;
  fit.iterations = static_cast<int>(stage1.iterations.size() + summary.iterations.size());
  fit.converged = stage1.termination_type == ceres::CONVERGENCE && summary.termination_type == ceres::CONVERGENCE;
  fit.cost = summary.final_cost;
  return fit;
}

void split(const BorderTable& table, std::vector<double>& x, std::vector<double>& y) {
  x.clear();
  y.clear();
  for (const BorderPoint& p : table.points) {
    x.push_back(p.elevation_deg);
    y.push_back(p.azimuth_deg);
  }
}

double rms(const std::vector<double>& v) {
  if (v.empty()) return 0;
  double s = 0;
  for (double a : v) s += a * a;
  return std::sqrt(s / static_cast<double>(v.size()));
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double a : v) m = std::max(m, std::abs(a));
  return m;
}

void check_options(const BorderFitOptions& o, const std::string& label, const std::string& field) {
  if (!(o.loss_scale_deg > 0) || !std::isfinite(o.loss_scale_deg))
    throw InputError(label, 0, field, "robust loss scale must be a positive number of degrees");
  if (o.penalty_grid.empty()) throw InputError(label, 0, field, "penalty grid is empty");
  for (double p : o.penalty_grid)
    if (!(p >= 0) || !std::isfinite(p)) throw InputError(label, 0, field, "penalties must be finite and >= 0");
  if (o.max_iterations < 1) throw InputError(label, 0, field, "max_iterations must be >= 1");
}

}  // namespace

// ---------------------------------------------------------------- BSplineCurve

BSplineCurve::BSplineCurve(std::vector<double> knots, std::vector<double> coefficients)
    : knots_(std::move(knots)), coef_(std::move(coefficients)) {
  if (knots_.size() < 2 * (kDegree + 1) || coef_.size() + kDegree + 1 != knots_.size())
    throw std::invalid_argument("BSplineCurve: need knots.size() == coefficients.size() + 4 >= 8");
  for (std::size_t i = 1; i < knots_.size(); ++i)
    if (!(knots_[i] >= knots_[i - 1])) throw std::invalid_argument("BSplineCurve: knots must be nondecreasing");
  if (!(knots_.back() > knots_.front())) throw std::invalid_argument("BSplineCurve: empty knot range");
  for (double c : coef_)
    if (!std::isfinite(c)) throw std::invalid_argument("BSplineCurve: non-finite coefficient");
}

double BSplineCurve::evaluate(double e_deg) const {
  if (std::isnan(e_deg)) return e_deg;
  return dot(basis(knots_, e_deg, 0), coef_);
}
double BSplineCurve::derivative(double e_deg) const {
  if (std::isnan(e_deg)) return e_deg;
  return dot(basis(knots_, e_deg, 1), coef_);
}
double BSplineCurve::second_derivative(double e_deg) const {
  if (std::isnan(e_deg)) return e_deg;
  return dot(basis(knots_, e_deg, 2), coef_);
}

// ---------------------------------------------------------------- fits

BorderSideFit fit_border_side(const BorderTable& raw_table, double penalty, const BorderFitOptions& options,
                              const std::string& label, const std::string& field) {
  check_options(options, label, field);
  // Sorted, finite, no duplicate elevations (tables built by hand may not be).
  const BorderTable table = make_border_table(raw_table.points, label, field);
  const std::size_t n = table.points.size();
  if (n < 6)
    throw InputError(label, 0, field,
                     "the fitted border needs at least 6 points (the 2 closing points and 4 for the "
                     "cubic spline), the table has " +
                         std::to_string(n));
  if (!(penalty >= 0) || !std::isfinite(penalty))
    throw InputError(label, 0, field, "penalty must be finite and >= 0");
  std::vector<double> x, y;
  split(table, x, y);
  const std::vector<double> xi(x.begin() + 1, x.end() - 1), yi(y.begin() + 1, y.end() - 1);
  RawFit raw = fit_points(xi, yi, penalty, options);
  BorderSideFit fit;
  fit.curve = std::move(raw.curve);
  fit.lower_cap = table.points.front();
  fit.upper_cap = table.points.back();
  fit.penalty = penalty;
  fit.step_signs = raw.signs;
  fit.iterations = raw.iterations;
  fit.converged = raw.converged;
  fit.final_cost = raw.cost;
  const FittedBorder border(fit, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = border.azimuth_deg(x[i]) - y[i];
    fit.residual_deg.push_back(r);
    // Horizontal great-circle angle between the two points on the latitude circle.
    const double s = std::clamp(std::cos(x[i] * kPi / 180.0) * std::sin(r * kPi / 360.0), -1.0, 1.0);
    fit.residual_arc_deg.push_back(2.0 * std::asin(s) * 180.0 / kPi);
  }
  fit.rms_deg = rms(fit.residual_deg);
  fit.max_abs_deg = max_abs(fit.residual_deg);
  fit.rms_arc_deg = rms(fit.residual_arc_deg);
  fit.max_abs_arc_deg = max_abs(fit.residual_arc_deg);
  return fit;
}

BorderSideFit fit_border_side_cv(const BorderTable& raw_table, const BorderFitOptions& options,
                                 const std::string& label, const std::string& field) {
  check_options(options, label, field);
  const BorderTable table = make_border_table(raw_table.points, label, field);
  const std::size_t n = table.points.size();
  if (n < 7)
    throw InputError(label, 0, field,
                     "the fitted border needs at least 7 points (the 2 closing points, 4 for the cubic "
                     "spline and one to leave out for cross-validation), the table has " +
                         std::to_string(n));
  std::vector<double> x, y;
  split(table, x, y);
  const double deg = kPi / 180.0;

  // Leave-one-out over the points whose removal leaves the spline's range
  // unchanged (2 .. n-3); each method predicts the left-out point with its
  // own border function.
  const std::size_t m = options.penalty_grid.size();
  std::vector<std::vector<double>> err(m), err_arc(m);
  std::vector<double> lin, lin_arc, fc, fc_arc;
  for (std::size_t i = 2; i + 2 < n; ++i) {
    std::vector<double> xs, ys;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      xs.push_back(x[j]);
      ys.push_back(y[j]);
    }
    const double w = std::cos(x[i] * deg);
    BorderTable reduced;
    for (std::size_t j = 0; j < xs.size(); ++j) reduced.points.push_back({xs[j], ys[j]});
    const double l = LinearBorder(reduced, 0.0).azimuth_deg(x[i]) - y[i];
    lin.push_back(l);
    lin_arc.push_back(w * l);
    const double f = MonotoneCubic(xs, ys).evaluate(x[i]) - y[i];
    fc.push_back(f);
    fc_arc.push_back(w * f);
    for (std::size_t p = 0; p < m; ++p) {
      const BorderSideFit reduced_fit = fit_border_side(reduced, options.penalty_grid[p], options, label, field);
      const double e = FittedBorder(reduced_fit, 0.0).azimuth_deg(x[i]) - y[i];
      err[p].push_back(e);
      err_arc[p].push_back(w * e);
    }
  }
  std::size_t best = 0;
  std::vector<double> cv(m), cv_arc(m);
  for (std::size_t p = 0; p < m; ++p) {
    cv[p] = rms(err[p]);
    cv_arc[p] = rms(err_arc[p]);
  }
  for (std::size_t p = 1; p < m; ++p) {
    // Ties (within 1e-9 relative) go to the larger penalty: the smoother curve.
    if (cv_arc[p] < cv_arc[best] * (1 - 1e-9) ||
        (cv_arc[p] <= cv_arc[best] * (1 + 1e-9) && options.penalty_grid[p] > options.penalty_grid[best]))
      best = p;
  }
  BorderSideFit fit = fit_border_side(table, options.penalty_grid[best], options, label, field);
  fit.cv_rms_deg_per_penalty = cv;
  fit.cv_rms_arc_deg_per_penalty = cv_arc;
  fit.cv_rms_deg = cv[best];
  fit.cv_rms_arc_deg = cv_arc[best];
  fit.cv_linear_rms_deg = rms(lin);
  fit.cv_linear_rms_arc_deg = rms(lin_arc);
  fit.cv_fc_rms_deg = rms(fc);
  fit.cv_fc_rms_arc_deg = rms(fc_arc);
  return fit;
}

// ---------------------------------------------------------------- FittedBorder

FittedBorder::FittedBorder(const BorderSideFit& fit, double outside_deg)
    : curve_(fit.curve.knots().empty() ? throw std::invalid_argument("FittedBorder: the fit has no curve") : fit.curve),
      lower_(fit.lower_cap),
      upper_(fit.upper_cap),
      lower_join_deg_(fit.curve.evaluate(fit.curve.knots().front())),
      upper_join_deg_(fit.curve.evaluate(fit.curve.knots().back())),
      outside_deg_(outside_deg) {}

double FittedBorder::azimuth_deg(double elevation_deg) const {
  const double e = elevation_deg;
  if (std::isnan(e)) return e;
  if (e < lower_.elevation_deg || e > upper_.elevation_deg) return outside_deg_;
  const double e1 = curve_.knots().front(), e2 = curve_.knots().back();
  if (e < e1) {
    const double f = (e - lower_.elevation_deg) / (e1 - lower_.elevation_deg);  // e1 > lower: sorted table
    return lower_.azimuth_deg + f * (lower_join_deg_ - lower_.azimuth_deg);
  }
  if (e > e2) {
    const double f = (upper_.elevation_deg - e) / (upper_.elevation_deg - e2);
    return upper_.azimuth_deg + f * (upper_join_deg_ - upper_.azimuth_deg);
  }
  return curve_.evaluate(e);
}

}  // namespace beeview::eye
