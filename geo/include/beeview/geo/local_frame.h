// A local east-north-up (ENU) frame tangent to the WGS84 ellipsoid at an
// origin, on top of GeographicLib::LocalCartesian. All double precision.
//
// Latitude in degrees [-90, 90], longitude in degrees [-540, 540), heights in
// metres above the ellipsoid. ENU coordinates in metres: x east, y north, z up.
#pragma once

#include <array>
#include <memory>

namespace beeview::geo {

struct LatLonHeight {
  double lat_deg;
  double lon_deg;
  double height_m;  // ellipsoidal
};

class LocalFrame {
 public:
  // Throws beeview::InputError if the origin is not finite or out of range.
  explicit LocalFrame(const LatLonHeight& origin);
  ~LocalFrame();
  LocalFrame(LocalFrame&&) noexcept;
  LocalFrame& operator=(LocalFrame&&) noexcept;

  const LatLonHeight& origin() const { return origin_; }
  // Geodetic -> ENU metres. Throws InputError on non-finite / out-of-range input.
  std::array<double, 3> to_enu(const LatLonHeight& p) const;
  // ENU metres -> geodetic. Throws InputError on non-finite input.
  LatLonHeight to_geodetic(const std::array<double, 3>& enu_m) const;

 private:
  struct Impl;
  LatLonHeight origin_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace beeview::geo
