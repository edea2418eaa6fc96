#include "cone_offsets.h"

#include <algorithm>
#include <cmath>

namespace beeview::render::detail {

ConeOffsets::ConeOffsets(const Sampler& sampler, bool mirror_x) {
  const int n = sampler.sample_count();
  r_.reserve(n), ux_.reserve(n), uy_.reserve(n), w_.reserve(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d& o = sampler.offsets()[i];
    const double x = mirror_x ? -o.x() : o.x(), y = o.y();
    const double r = std::hypot(x, y);
    r_.push_back(r);
    ux_.push_back(r > 0 ? x / r : 0.0);
    uy_.push_back(r > 0 ? y / r : 0.0);
    w_.push_back(static_cast<float>(sampler.weights()[i]));
    max_r_ = std::max(max_r_, r);
  }
}

std::vector<Eigen::Vector3d> ConeOffsets::directions(const Eigen::Vector3d& axis, const Eigen::Vector3d& e_azimuth,
                                                     const Eigen::Vector3d& e_elevation,
                                                     double acceptance_deg) const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(r_.size());
  const double scale = acceptance_deg * kDegToRad;
  for (std::size_t i = 0; i < r_.size(); ++i) {
    if (r_[i] == 0) {
      out.push_back(axis);
      continue;
    }
    const double rho = r_[i] * scale;
    out.push_back((std::cos(rho) * axis + std::sin(rho) * (ux_[i] * e_azimuth + uy_[i] * e_elevation)).normalized());
  }
  return out;
}

OffsetTable ConeOffsets::make_table() const {
  OffsetTable t;
  const std::size_t n = (r_.size() + 15) / 16 * 16;
  t.c.assign(n, 1.0f), t.sx.assign(n, 0.0f), t.sy.assign(n, 0.0f), t.w.assign(n, 0.0f);
  std::copy(w_.begin(), w_.end(), t.w.begin());
  return t;
}

}  // namespace beeview::render::detail
