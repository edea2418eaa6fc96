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

#include "beeview/core/monotone_cubic.h"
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

// Border using MonotoneCubic (beeview/core/monotone_cubic.h, exactly R's
// splinefun(method = "monoH.FC")) inside the table range and `outside_deg` outside.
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
