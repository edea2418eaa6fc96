// Eye metrics: ommatidia density by direction and by elevation (eye_metrics.h).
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

// ---------------------------------------------------------------------------
// Density

std::vector<DensityBin> density_map(const std::vector<Direction>& eye, double bin_az, double bin_el, double az_min) {
  if (!std::isfinite(bin_az) || !(bin_az > 0) || !is_multiple(360.0, bin_az) || !std::isfinite(bin_el) ||
      !(bin_el > 0) || !is_multiple(180.0, bin_el) || !std::isfinite(az_min))
    throw std::invalid_argument("density_map: bin sizes must divide 360 / 180 degrees");
  const int na = static_cast<int>(std::lround(360.0 / bin_az)), ne = static_cast<int>(std::lround(180.0 / bin_el));
  const double da = 360.0 / na, de = 180.0 / ne;
  std::vector<std::size_t> count(static_cast<std::size_t>(na) * ne, 0);
  for (const auto& d : checked(eye)) {
    const double a = wrap_deg(d.azimuth_deg, az_min);
    const double e = std::clamp(d.elevation_deg, -90.0, 90.0);
    const int ia = std::clamp(static_cast<int>(std::floor((a - az_min) / da)), 0, na - 1);
    const int ie = std::clamp(static_cast<int>(std::floor((e + 90.0) / de)), 0, ne - 1);
    ++count[static_cast<std::size_t>(ie) * na + ia];
  }
  std::vector<DensityBin> out;
  out.reserve(count.size());
  for (int ie = 0; ie < ne; ++ie) {
    const double e1 = -90.0 + ie * de, e2 = (ie + 1 == ne) ? 90.0 : e1 + de;
    for (int ia = 0; ia < na; ++ia) {
      const double a1 = az_min + ia * da, a2 = a1 + da;
      const double sr = (a2 - a1) * kDegToRad * (std::sin(e2 * kDegToRad) - std::sin(e1 * kDegToRad));
      const std::size_t n = count[static_cast<std::size_t>(ie) * na + ia];
      out.push_back({a1, a2, e1, e2, n, sr, sr > 0 ? static_cast<double>(n) / sr : 0.0});
    }
  }
  return out;
}

std::vector<DensityBand> density_by_elevation(const std::vector<Direction>& eye, const Coverage& fov, double band_deg) {
  if (!std::isfinite(band_deg) || !(band_deg > 0) || !is_multiple(180.0, band_deg) ||
      !is_multiple(band_deg, fov.latitude_step_deg()))
    throw std::invalid_argument("density_by_elevation: band must divide 180 and be a multiple of the latitude step");
  const int nb = static_cast<int>(std::lround(180.0 / band_deg));
  std::vector<std::size_t> count(nb, 0);
  for (const auto& d : checked(eye)) {
    const double e = std::clamp(d.elevation_deg, -90.0, 90.0);
    ++count[std::clamp(static_cast<int>(std::floor((e + 90.0) / band_deg)), 0, nb - 1)];
  }
  std::vector<DensityBand> out;
  for (int k = 0; k < nb; ++k) {
    const double e1 = -90.0 + k * band_deg, e2 = (k + 1 == nb) ? 90.0 : e1 + band_deg;
    const double band_sr = 2 * kPi * (std::sin(e2 * kDegToRad) - std::sin(e1 * kDegToRad));
    const double fov_sr = fov.solid_angle_sr(e1, e2).value;
    out.push_back({e1, e2, count[k], band_sr, fov_sr, fov_sr > 0 ? static_cast<double>(count[k]) / fov_sr : 0.0});
  }
  return out;
}

}  // namespace beeview::eye
