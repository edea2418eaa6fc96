// The acceptance function of an ommatidium, as a set of sample directions
// with weights: a 2D pattern of angular offsets around the ommatidium's axis
// (in units of the acceptance angle Δρ) and Gaussian weights whose full width
// at half maximum is Δρ: w(r) ∝ exp(-4 ln2 (r/Δρ)²), normalised to sum 1.
// The samples are spread evenly over their pattern, so weight x sample density
// is that Gaussian, normalised over the pattern.
//
// Truncation: `disk` and `vogel` cover r <= Δρ, which holds 1 - 2^-4 of the
// Gaussian: the outer 6.25 % (beyond Δρ) is not sampled. `square` covers the
// square of half-side Δρ, reaching sqrt(2) Δρ in its corners, and misses
// 1 - erf(2 sqrt(ln 2))² = 3.7 %. The missing part is dropped, not folded in:
// the weights are renormalised over what is sampled.
//
// Counts: `disk` and `square` lay an n x n grid of cell centres with
// n = max(1, round(sqrt(N))) for a requested count N (so 462 -> 441 = 21²);
// `vogel` gives exactly N. sample_count() is what is traced.
#pragma once

#include "beeview/core/angles.h"

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace beeview::render {

enum class SamplerKind {
  Disk,    // n x n grid mapped onto the disk of radius Δρ (Roşca's area-preserving concentric map)
  Square,  // n x n grid on the square of half-side Δρ
  Vogel,   // Vogel (golden-angle) spiral filling the disk of radius Δρ
};
std::string to_string(SamplerKind kind);
SamplerKind parse_sampler_kind(const std::string& name);  // "disk" / "square" / "vogel"

class Sampler {
 public:
  // requested_count >= 1 (throws InputError otherwise).
  Sampler(SamplerKind kind, int requested_count);

  SamplerKind kind() const { return kind_; }
  int sample_count() const { return static_cast<int>(offsets_.size()); }
  // Offsets (x, y) in units of Δρ: x along increasing azimuth, y along
  // increasing elevation, in the ommatidium's tangent plane.
  const std::vector<Eigen::Vector2d>& offsets() const { return offsets_; }
  // Normalised weights (sum 1 to rounding).
  const std::vector<double>& weights() const { return weights_; }
  // Largest angular distance of a sample from the axis that the pattern is
  // designed for, in units of Δρ: 1 for disk and vogel, sqrt(2) for square.
  double design_radius() const { return kind_ == SamplerKind::Square ? 1.4142135623730951 : 1.0; }
  // Width of the patch of the pattern each sample stands for, in units of Δρ:
  // sqrt(pattern area / sample_count()) (area π for disk and vogel, 4 for
  // square). Filtered texture lookups use it as their footprint.
  double cell_width() const {
    return std::sqrt((kind_ == SamplerKind::Square ? 4.0 : kPi) / sample_count());
  }

 private:
  SamplerKind kind_;
  std::vector<Eigen::Vector2d> offsets_;
  std::vector<double> weights_;
};

// Unit sample directions of an ommatidium at (azimuth_deg, elevation_deg)
// in the camera frame (see directions.h): the offset (x, y) becomes the great
// circle of length |(x, y)| Δρ from the axis towards the tangent direction
// x e_azimuth + y e_elevation, so the footprint is round at every elevation,
// the poles included. mirror_x flips x (used for the left eye).
std::vector<Eigen::Vector3d> sample_directions(const Sampler& sampler, double azimuth_deg, double elevation_deg,
                                               double acceptance_deg, bool mirror_x = false);

// The tangent frame used above: unit vectors along increasing azimuth and
// increasing elevation at (azimuth_deg, elevation_deg), in the camera frame.
void tangent_frame(double azimuth_deg, double elevation_deg, Eigen::Vector3d& axis, Eigen::Vector3d& e_azimuth,
                   Eigen::Vector3d& e_elevation);

}  // namespace beeview::render
