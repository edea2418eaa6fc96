#include "beeview/geo/local_frame.h"

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <string>

#include "beeview/core/input_error.h"

namespace beeview::geo {
namespace {
void check_lla(const LatLonHeight& p, const char* what) {
  const std::string w = what;
  if (!std::isfinite(p.lat_deg) || p.lat_deg < -90 || p.lat_deg > 90)
    throw InputError("", 0, w + ".lat_deg", "must be a finite latitude in [-90, 90]");
  if (!std::isfinite(p.lon_deg) || p.lon_deg < -540 || p.lon_deg >= 540)
    throw InputError("", 0, w + ".lon_deg", "must be a finite longitude in [-540, 540)");
  if (!std::isfinite(p.height_m))
    throw InputError("", 0, w + ".height_m", "must be a finite height in metres");
}
}  // namespace

struct LocalFrame::Impl {
  GeographicLib::LocalCartesian lc;
};

LocalFrame::LocalFrame(const LatLonHeight& origin) : origin_(origin) {
  check_lla(origin, "origin");
  impl_ = std::make_unique<Impl>(
      Impl{GeographicLib::LocalCartesian(origin.lat_deg, origin.lon_deg, origin.height_m)});
}
LocalFrame::~LocalFrame() = default;
LocalFrame::LocalFrame(LocalFrame&&) noexcept = default;
LocalFrame& LocalFrame::operator=(LocalFrame&&) noexcept = default;

std::array<double, 3> LocalFrame::to_enu(const LatLonHeight& p) const {
  check_lla(p, "point");
  std::array<double, 3> enu{};
  impl_->lc.Forward(p.lat_deg, p.lon_deg, p.height_m, enu[0], enu[1], enu[2]);
  return enu;
}

LatLonHeight LocalFrame::to_geodetic(const std::array<double, 3>& enu) const {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(enu[i]))
      throw InputError("", 0, std::string("enu_m[") + std::to_string(i) + "]",
                       "must be a finite coordinate in metres");
  LatLonHeight p{};
  impl_->lc.Reverse(enu[0], enu[1], enu[2], p.lat_deg, p.lon_deg, p.height_m);
  return p;
}

}  // namespace beeview::geo
