// Helpers shared by the eye metrics' source files (eye_outline.cpp,
// eye_coverage.cpp, eye_density.cpp): direction checks, angle wrapping and
// arcs on the circle of azimuths. Internal to the eye model.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "beeview/core/angles.h"
#include "beeview/core/input_error.h"
#include "beeview/eyemodel/eye_metrics.h"

namespace beeview::eye::detail {

using Vec3 = std::array<double, 3>;
using Arcs = std::vector<std::pair<double, double>>;

inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

inline double wrap_deg(double x, double lo) {
  double r = std::fmod(x - lo, 360.0);
  if (r < 0) r += 360.0;
  if (r >= 360.0) r = 0.0;
  return lo + r;
}

inline void check_direction(const Direction& d) {
  if (!std::isfinite(d.azimuth_deg) || !std::isfinite(d.elevation_deg))
    throw InputError("", 0, "direction", "azimuth and elevation must be finite");
}

// True if x is a multiple of step within 1e-9 (relative to step).
inline bool is_multiple(double x, double step) {
  const double q = x / step;
  return std::fabs(q - std::round(q)) <= 1e-9 * std::max(1.0, std::fabs(q));
}

// ---- arcs on [0, 360] ----------------------------------------------------

// Union of arcs already sorted by start (empty arcs dropped).
inline Arcs merge_sorted_arcs(const Arcs& v) {
  Arcs out;
  for (const auto& a : v) {
    if (!(a.second > a.first)) continue;
    if (!out.empty() && a.first <= out.back().second) {
      out.back().second = std::max(out.back().second, a.second);
    } else {
      out.push_back(a);
    }
  }
  return out;
}

inline Arcs merge_arcs(Arcs v) {
  std::sort(v.begin(), v.end());
  return merge_sorted_arcs(v);
}

// Adds the arc [c - w, c + w] (degrees, w in (0, 180]) to v, split at 360.
inline void add_arc(Arcs& v, double centre_deg, double half_deg) {
  if (!(half_deg > 0)) return;
  if (half_deg >= 180.0) {
    v.push_back({0.0, 360.0});
    return;
  }
  const double a0 = wrap_deg(centre_deg - half_deg, 0.0);
  const double a1 = a0 + 2.0 * half_deg;
  if (a1 <= 360.0) {
    v.push_back({a0, a1});
  } else {
    v.push_back({a0, 360.0});
    v.push_back({0.0, a1 - 360.0});
  }
}

// As merge_arcs for input that is almost sorted by start (insertion sort:
// O(n + inversions)).
inline Arcs merge_nearly_sorted_arcs(Arcs v) {
  for (std::size_t i = 1; i < v.size(); ++i) {
    const auto x = v[i];
    std::size_t j = i;
    while (j > 0 && x < v[j - 1]) {
      v[j] = v[j - 1];
      --j;
    }
    v[j] = x;
  }
  return merge_sorted_arcs(v);
}

inline Arcs intersect_arcs(const Arcs& a, const Arcs& b) {
  Arcs out;
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const double lo = std::max(a[i].first, b[j].first), hi = std::min(a[i].second, b[j].second);
    if (hi > lo) out.push_back({lo, hi});
    if (a[i].second < b[j].second) ++i;
    else ++j;
  }
  return out;
}

inline Arcs unite_arcs(const Arcs& a, const Arcs& b) {
  Arcs v;
  v.reserve(a.size() + b.size());
  std::merge(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(v));
  Arcs out;
  for (const auto& x : v) {
    if (!out.empty() && x.first <= out.back().second) out.back().second = std::max(out.back().second, x.second);
    else out.push_back(x);
  }
  return out;
}

inline Arcs complement_arcs(const Arcs& a) {
  Arcs out;
  double at = 0.0;
  for (const auto& x : a) {
    if (x.first > at) out.push_back({at, x.first});
    at = std::max(at, x.second);
  }
  if (at < 360.0) out.push_back({at, 360.0});
  return out;
}

inline double arcs_length(const Arcs& a) {
  double s = 0;
  for (const auto& x : a) s += x.second - x.first;
  return std::min(s, 360.0);
}

// Arcs of the azimuth range [from, to) (model azimuths), in [0, 360].
inline Arcs range_arcs(double from_deg, double to_deg) {
  Arcs v;
  const double len = to_deg - from_deg;
  if (!std::isfinite(len) || !(len > 0) || len > 360.0 + 1e-9)
    throw std::invalid_argument("azimuth range must have a length in (0, 360]");
  add_arc(v, from_deg + len / 2, len / 2);
  return merge_arcs(std::move(v));
}

// Half-width (degrees) of the arc cut by the cap (axis elevation ec, radius r,
// both degrees) from the latitude circle e; -1 if the cap misses it, 180 if it
// covers the whole circle.
inline double cap_half_width_deg(double e, double ec, double r) {
  const double ce = std::cos(e * kDegToRad), cc = std::cos(ec * kDegToRad);
  if (ce < 1e-12) {  // a pole: covered iff the pole is in the cap
    const double pole = e > 0 ? 90.0 : -90.0;
    return std::fabs(pole - ec) <= r ? 180.0 : -1.0;
  }
  if (cc < 1e-12) {  // the axis is at a pole: every point of the circle is |e - ec| away
    return std::fabs(e - ec) <= r ? 180.0 : -1.0;
  }
  const double q = (std::cos(r * kDegToRad) - std::sin(e * kDegToRad) * std::sin(ec * kDegToRad)) / (ce * cc);
  if (q <= -1.0) return 180.0;
  if (q >= 1.0) return -1.0;
  return std::acos(q) / kDegToRad;
}

inline std::vector<Direction> checked(const std::vector<Direction>& eye) {
  for (const auto& d : eye) check_direction(d);
  return eye;
}

}  // namespace beeview::eye::detail
