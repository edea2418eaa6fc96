#include "beeview/render/directions.h"
#include "beeview/core/angles.h"

#include <algorithm>
#include <cmath>

namespace beeview::render {
namespace {
}  // namespace

Eigen::Vector3d direction_from_angles(double azimuth_deg, double elevation_deg) {
  const double a = azimuth_deg * kDegToRad, e = elevation_deg * kDegToRad;
  return {std::cos(e) * std::sin(a), std::sin(e), -std::cos(e) * std::cos(a)};
}

void angles_from_direction(const Eigen::Vector3d& d, double& azimuth_deg, double& elevation_deg) {
  const double horizontal = std::hypot(d.x(), d.z());
  elevation_deg = std::atan2(d.y(), horizontal) / kDegToRad;
  azimuth_deg = horizontal > 0 ? std::atan2(d.x(), -d.z()) / kDegToRad : 0.0;
}

double angle_between_rad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace beeview::render
