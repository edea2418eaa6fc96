// Eye border functions: the largest |azimuth| an eye row may reach at a given
// elevation, interpolated from a measured border table (Seidl & Kaiser 1981).
//
// All angles in degrees. Inside the table's elevation range the function
// interpolates; outside it returns the table's "outside" constant (300 for the
// lateral border, -200 for the frontal one in the published routine), so that
// the zone routine's hard azimuth limits take over at the dorsal/ventral caps.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "beeview/eyemodel/species.h"

namespace beeview::eye {

enum class BorderMethod {
  Linear,          // piecewise linear between the table points (published data)
  FritschCarlson,  // monotone cubic Hermite, identical to R's splinefun(method = "monoH.FC")
  Fitted,          // shape-constrained smoothing B-spline fitted with Ceres (fitted_border.h)
};

// "linear" / "fritsch-carlson" / "fitted"; parse throws std::invalid_argument on other names.
std::string to_string(BorderMethod method);
BorderMethod parse_border_method(const std::string& name);

// A border: elevation (degrees) -> azimuth (degrees). Never returns NaN for a
// finite argument; a NaN argument returns NaN.
class BorderFunction {
 public:
  virtual ~BorderFunction() = default;
  virtual double azimuth_deg(double elevation_deg) const = 0;
};

// Piecewise-linear interpolant through the table points.
class LinearBorder final : public BorderFunction {
 public:
  LinearBorder(BorderTable table, double outside_deg);
  double azimuth_deg(double elevation_deg) const override;

 private:
  BorderTable table_;
  double outside_deg_;
};

// Fritsch–Carlson monotone cubic Hermite interpolant, exactly as R's
// splinefun(x, y, method = "monoH.FC"):
//  1. secants S_k = (y_{k+1} - y_k) / (x_{k+1} - x_k);
//  2. initial knot slopes m_0 = S_0, m_{n-1} = S_{n-2}, interior
//     m_k = (S_{k-1} + S_k) / 2 (no zeroing at local extrema, unlike the
//     textbook algorithm: R's spline can overshoot there);
//  3. for each interval k in increasing order: if S_k == 0, m_k = m_{k+1} = 0;
//     else with a = m_k / S_k, b = m_{k+1} / S_k, if 2a+b-3 > 0, a+2b-3 > 0 and
//     a(2a+b-3 + a+2b-3) < (2a+b-3)^2, both slopes are scaled by 3/sqrt(a²+b²);
//  4. cubic Hermite evaluation per interval; linear extrapolation with the end
//     slopes outside [x_0, x_{n-1}] (see evaluate()).
// Extrema::Flat adds the textbook step between 2 and 3: m_k = 0 where S_{k-1}
// and S_k differ in sign or one is 0, so that every interval stays within its
// two knot values (no overshoot at local extrema; used for flight paths).
class MonotoneCubic {
 public:
  enum class Extrema {
    AsR,   // R's splinefun: may overshoot next to a local extremum of the data
    Flat,  // zero slope at local extrema: each piece is monotone between its knots
  };
  // x strictly increasing, same length as y, at least 2 points (checked by
  // BorderTable); throws std::invalid_argument otherwise.
  MonotoneCubic(std::vector<double> x, std::vector<double> y, Extrema extrema = Extrema::AsR);

  // Value at x; outside the knot range linear extrapolation (as R does).
  double evaluate(double x) const;
  // First derivative at x. At a knot, `from_left` picks the interval that ends
  // there (true) or the one that starts there (false).
  double derivative(double x, bool from_left = false) const;
  // Final knot slopes m_k (after the monotonicity rescaling).
  const std::vector<double>& slopes() const { return m_; }
  // Indices k of intervals [x_k, x_{k+1}] whose slopes were rescaled in step 3.
  const std::vector<int>& rescaled_intervals() const { return rescaled_; }
  const std::vector<double>& knots() const { return x_; }

 private:
  int interval(double x, bool from_left) const;
  std::vector<double> x_, y_, m_;
  std::vector<int> rescaled_;
};

// Border using MonotoneCubic inside the table range and `outside_deg` outside.
class FritschCarlsonBorder final : public BorderFunction {
 public:
  FritschCarlsonBorder(const BorderTable& table, double outside_deg);
  double azimuth_deg(double elevation_deg) const override;
  const MonotoneCubic& spline() const { return spline_; }

 private:
  MonotoneCubic spline_;
  double min_e_, max_e_, outside_deg_;
};

// The border of `table` with `method`. Fitted runs fit_border_side_cv with
// default options (about a second); it throws InputError for tables
// with fewer than 7 points.
std::unique_ptr<BorderFunction> make_border(const BorderTable& table, BorderMethod method,
                                            double outside_deg);

}  // namespace beeview::eye
