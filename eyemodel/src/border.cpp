#include "beeview/eyemodel/border.h"

#include "beeview/eyemodel/fitted_border.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace beeview::eye {

std::string to_string(BorderMethod method) {
  switch (method) {
    case BorderMethod::Linear: return "linear";
    case BorderMethod::FritschCarlson: return "fritsch-carlson";
    case BorderMethod::Fitted: return "fitted";
  }
  return "?";
}

BorderMethod parse_border_method(const std::string& name) {
  if (name == "linear") return BorderMethod::Linear;
  if (name == "fritsch-carlson") return BorderMethod::FritschCarlson;
  if (name == "fitted") return BorderMethod::Fitted;
  throw std::invalid_argument("unknown border method '" + name +
                              "' (expected linear, fritsch-carlson or fitted)");
}

// ---------------------------------------------------------------- linear

LinearBorder::LinearBorder(BorderTable table, double outside_deg)
    : table_(std::move(table)), outside_deg_(outside_deg) {
  if (table_.points.size() < 2) throw std::invalid_argument("LinearBorder: needs >= 2 points");
}

double LinearBorder::azimuth_deg(double e) const {
  if (std::isnan(e)) return std::numeric_limits<double>::quiet_NaN();
  const auto& p = table_.points;
  if (e < p.front().elevation_deg || e > p.back().elevation_deg) return outside_deg_;
  // First point with elevation >= e.
  auto it = std::lower_bound(p.begin(), p.end(), e, [](const BorderPoint& q, double x) {
    return q.elevation_deg < x;
  });
  if (it->elevation_deg == e) return it->azimuth_deg;  // at a table point: its value
  const BorderPoint& hi = *it;
  const BorderPoint& lo = *(it - 1);
  // Same operation order as R's approx(): y0 + (y1 - y0) * ((x - x0) / (x1 - x0)).
  return lo.azimuth_deg + (hi.azimuth_deg - lo.azimuth_deg) *
                              ((e - lo.elevation_deg) / (hi.elevation_deg - lo.elevation_deg));
}

// ------------------------------------------------------- Fritsch–Carlson

namespace {

MonotoneCubic spline_of(const BorderTable& table) {
  std::vector<double> x, y;
  for (const auto& p : table.points) {
    x.push_back(p.elevation_deg);
    y.push_back(p.azimuth_deg);
  }
  return MonotoneCubic(std::move(x), std::move(y));
}
}  // namespace

FritschCarlsonBorder::FritschCarlsonBorder(const BorderTable& table, double outside_deg)
    : spline_(spline_of(table)),
      min_e_(table.min_elevation_deg()),
      max_e_(table.max_elevation_deg()),
      outside_deg_(outside_deg) {}

double FritschCarlsonBorder::azimuth_deg(double e) const {
  if (std::isnan(e)) return e;
  if (e < min_e_ || e > max_e_) return outside_deg_;
  return spline_.evaluate(e);
}

std::unique_ptr<BorderFunction> make_border(const BorderTable& table, BorderMethod method,
                                            double outside_deg) {
  switch (method) {
    case BorderMethod::Linear: return std::make_unique<LinearBorder>(table, outside_deg);
    case BorderMethod::FritschCarlson:
      return std::make_unique<FritschCarlsonBorder>(table, outside_deg);
    case BorderMethod::Fitted: {
      const BorderSideFit fit = fit_border_side_cv(table, BorderFitOptions{}, "", "border table");
      return std::make_unique<FittedBorder>(fit, outside_deg);
    }
  }
  throw std::invalid_argument("make_border: unknown method");
}

}  // namespace beeview::eye
