// Eye metrics: the direction index, the outline and the zones (eye_metrics.h).
#include "beeview/eyemodel/eye_metrics.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <queue>
#include <stdexcept>
#include <string>
#include <thread>

#include "beeview/core/angles.h"
#include "beeview/core/input_error.h"
#include "metrics_common.h"

namespace beeview::eye {
using namespace detail;

DirectionIndex direction_index(const std::vector<Direction>& directions) {
  std::vector<std::array<double, 3>> v;
  v.reserve(directions.size());
  for (const auto& d : directions) v.push_back(direction_to_vector(d));
  return DirectionIndex(std::move(v));
}

// ---------------------------------------------------------------------------
// Outline

EyeOutline eye_outline(const std::vector<Direction>& right_eye, double band_width_deg) {
  if (!std::isfinite(band_width_deg) || band_width_deg < 0)
    throw std::invalid_argument("eye_outline: band width must be finite and >= 0");
  if (right_eye.empty()) throw InputError("", 0, "direction", "the eye has no ommatidia");
  struct Extremes {
    Direction lo, hi;
  };
  std::map<double, Extremes> bands;  // key: elevation (rows) or band index
  for (const auto& d0 : right_eye) {
    check_direction(d0);
    const Direction d{wrap_deg(d0.azimuth_deg, -90.0), std::clamp(d0.elevation_deg, -90.0, 90.0)};
    const double key = band_width_deg > 0 ? std::floor(d.elevation_deg / band_width_deg) : d.elevation_deg;
    auto it = bands.find(key);
    if (it == bands.end()) {
      bands.emplace(key, Extremes{d, d});
    } else {
      if (d.azimuth_deg < it->second.lo.azimuth_deg) it->second.lo = d;
      if (d.azimuth_deg > it->second.hi.azimuth_deg) it->second.hi = d;
    }
  }
  EyeOutline out;
  out.band_width_deg = band_width_deg;
  for (const auto& [key, x] : bands) {
    out.frontal.push_back(x.lo);
    out.lateral.push_back(x.hi);
  }
  // Within a band the extremes may sit at different elevations: order by elevation.
  auto by_e = [](const Direction& a, const Direction& b) { return a.elevation_deg < b.elevation_deg; };
  std::stable_sort(out.frontal.begin(), out.frontal.end(), by_e);
  std::stable_sort(out.lateral.begin(), out.lateral.end(), by_e);
  return out;
}

double distance_to_polyline_deg(const Direction& p, const std::vector<Direction>& polyline) {
  if (polyline.empty()) throw std::invalid_argument("distance_to_polyline_deg: empty polyline");
  const Vec3 x = direction_to_vector(p);
  std::vector<Vec3> v;
  v.reserve(polyline.size());
  for (const auto& d : polyline) v.push_back(direction_to_vector(d));
  double best = angle_between_deg(x, v[0]);
  for (std::size_t k = 0; k + 1 < v.size(); ++k) {
    const Vec3& u = v[k];
    const Vec3& w = v[k + 1];
    best = std::min(best, angle_between_deg(x, w));
    const Vec3 n = cross(u, w);
    const double nl = norm(n);
    if (!(nl > 1e-15)) continue;  // coincident or antipodal vertices: endpoints only
    const Vec3 nh = {n[0] / nl, n[1] / nl, n[2] / nl};
    const double h = dot(x, nh);
    const Vec3 f = {x[0] - h * nh[0], x[1] - h * nh[1], x[2] - h * nh[2]};
    const double fl = norm(f);
    if (!(fl > 1e-15)) continue;  // x is a pole of the arc's circle: 90 degrees from all of it
    // The foot lies on the minor arc u -> w iff it is on the inner side of both ends.
    if (dot(cross(u, f), n) >= 0 && dot(cross(f, w), n) >= 0)
      best = std::min(best, std::atan2(std::fabs(h), fl) / kDegToRad);
  }
  return best;
}

namespace {
SideDistances side_distances(const std::vector<Direction>& outline, const BorderTable& table) {
  SideDistances s;
  s.points = table.points;
  double ss = 0;
  for (const auto& bp : table.points) {
    const double d = distance_to_polyline_deg({bp.azimuth_deg, bp.elevation_deg}, outline);
    s.distance_deg.push_back(d);
    ss += d * d;
    s.max_deg = std::max(s.max_deg, d);
  }
  if (!s.distance_deg.empty()) s.rms_deg = std::sqrt(ss / static_cast<double>(s.distance_deg.size()));
  return s;
}
}  // namespace

OutlineDistances border_to_outline_distances(const EyeOutline& outline, const BorderTable& lateral,
                                             const BorderTable& frontal) {
  if (outline.lateral.empty() || outline.frontal.empty())
    throw std::invalid_argument("border_to_outline_distances: empty outline");
  return {side_distances(outline.lateral, lateral), side_distances(outline.frontal, frontal)};
}

// ---------------------------------------------------------------------------
// Zones

int zone_of(const Direction& d) {
  check_direction(d);
  const double a = wrap_deg(d.azimuth_deg, -90.0);
  if (a >= 0) return d.elevation_deg >= 0 ? 1 : 2;
  return d.elevation_deg >= 0 ? 4 : 3;
}

std::array<std::size_t, 4> count_per_zone(const std::vector<Direction>& right_eye) {
  std::array<std::size_t, 4> n{};
  for (const auto& d : right_eye) ++n[static_cast<std::size_t>(zone_of(d) - 1)];
  return n;
}

}  // namespace beeview::eye
