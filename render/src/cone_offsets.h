// The sample directions of one ommatidium's acceptance cone, from a
// Sampler's pattern (beeview/render/sampler.h): sample i, at offset (x, y)
// in units of Δρ, is the ray at angle ρ_i = r_i Δρ from the axis, r_i =
// |(x, y)|, towards the unit tangent (u_x, u_y) = (x, y) / r_i:
//   d_i = cos ρ_i axis + sin ρ_i (u_x e_azimuth + u_y e_elevation).
// One builder for both consumers: sample_directions (double, libm sin and cos)
// and the render kernels' per-ommatidium offset tables (float; see fill()).
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "beeview/render/sampler.h"

// fill() runs inside the kernels' packet loops: always inlined, so that it is
// compiled for the instruction set of the kernel that calls it.
#if defined(__GNUC__)
#define BEEVIEW_CONE_INLINE inline __attribute__((always_inline))
#else
#define BEEVIEW_CONE_INLINE inline
#endif

namespace beeview::render::detail {

// One acceptance angle's offset table, as the kernels read it: per sample
// cos ρ, sin ρ u_x, sin ρ u_y and the weight, padded to whole 16-ray packets
// (axis direction, weight 0) so that packet loops never read past the end.
struct OffsetTable {
  std::vector<float> c, sx, sy, w;
};

class ConeOffsets {
 public:
  // mirror_x flips x (the left eye).
  ConeOffsets(const Sampler& sampler, bool mirror_x);

  std::size_t size() const { return r_.size(); }

  // The unit sample directions for acceptance_deg around axis (unit), in
  // the frame of axis, e_azimuth, e_elevation (tangent_frame), in double:
  // sample_directions. A sample on the axis (r = 0) is the axis itself.
  std::vector<Eigen::Vector3d> directions(const Eigen::Vector3d& axis, const Eigen::Vector3d& e_azimuth,
                                          const Eigen::Vector3d& e_elevation, double acceptance_deg) const;

  // A table of the padded size with the weights set, for fill().
  OffsetTable make_table() const;
  // Sets t's cos and sin columns for acceptance_deg (t from make_table()),
  // without allocating and, for angles up to kSmallAngle, without libm calls:
  // a per-ommatidium std::sin / std::cos table would cost about as much as
  // tracing the ommatidium's rays. Rounded to float, the series' values are
  // libm's (tests/render/test_cone_offsets.cpp).
  BEEVIEW_CONE_INLINE void fill(OffsetTable& t, double acceptance_deg) const;

 private:
  // sin and cos of x for |x| <= kSmallAngle by their Taylor series to x^15
  // and x^16 (truncation error < 1e-16); plain arithmetic, so that loops over
  // it vectorise.
  static constexpr double kSmallAngle = 0.8;
  static BEEVIEW_CONE_INLINE void small_sincos(double x, double& s, double& c);

  std::vector<double> r_, ux_, uy_;  // radius (units of Δρ), unit tangent direction
  std::vector<float> w_;
  double max_r_ = 0;
};

BEEVIEW_CONE_INLINE void ConeOffsets::small_sincos(double x, double& s, double& c) {
  const double x2 = x * x;
  s = x * (1 + x2 * (-1.0 / 6 + x2 * (1.0 / 120 + x2 * (-1.0 / 5040 + x2 * (1.0 / 362880 + x2 * (-1.0 / 39916800 +
      x2 * (1.0 / 6227020800.0 + x2 * (-1.0 / 1307674368000.0))))))));
  c = 1 + x2 * (-0.5 + x2 * (1.0 / 24 + x2 * (-1.0 / 720 + x2 * (1.0 / 40320 + x2 * (-1.0 / 3628800 +
      x2 * (1.0 / 479001600.0 + x2 * (-1.0 / 87178291200.0 + x2 * (1.0 / 20922789888000.0))))))));
}

BEEVIEW_CONE_INLINE void ConeOffsets::fill(OffsetTable& t, double acceptance_deg) const {
  const double scale = acceptance_deg * kDegToRad;
  const std::size_t n = r_.size();
  if (max_r_ * scale <= kSmallAngle) {
    for (std::size_t i = 0; i < n; ++i) {
      double s, c;
      small_sincos(r_[i] * scale, s, c);
      t.c[i] = static_cast<float>(c);
      t.sx[i] = static_cast<float>(s * ux_[i]);
      t.sy[i] = static_cast<float>(s * uy_[i]);
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const double rho = r_[i] * scale, s = std::sin(rho);
      t.c[i] = static_cast<float>(std::cos(rho));
      t.sx[i] = static_cast<float>(s * ux_[i]);
      t.sy[i] = static_cast<float>(s * uy_[i]);
    }
  }
}

}  // namespace beeview::render::detail
