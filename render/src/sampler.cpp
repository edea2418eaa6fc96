#include "beeview/render/sampler.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "beeview/core/angles.h"
#include "beeview/core/input_error.h"
#include "cone_offsets.h"

namespace beeview::render {
namespace {
constexpr double kGoldenAngle = 2.3999632297286533;  // pi (3 - sqrt 5)

// Roşca (2010) area-preserving map of the square [-1, 1]² onto the disk of
// radius 2/sqrt(pi); concentric squares become concentric circles.
Eigen::Vector2d rosca(double x, double y) {
  if (x == 0 && y == 0) return {0, 0};
  const double k = 2 / std::sqrt(kPi);
  if (std::fabs(y) <= std::fabs(x)) {
    const double t = kPi * y / (4 * x);
    return {k * x * std::cos(t), k * x * std::sin(t)};
  }
  const double t = kPi * x / (4 * y);
  return {k * y * std::sin(t), k * y * std::cos(t)};
}
}  // namespace

std::string to_string(SamplerKind kind) {
  switch (kind) {
    case SamplerKind::Disk: return "disk";
    case SamplerKind::Square: return "square";
    case SamplerKind::Vogel: return "vogel";
  }
  return "?";
}

SamplerKind parse_sampler_kind(const std::string& name) {
  if (name == "disk") return SamplerKind::Disk;
  if (name == "square") return SamplerKind::Square;
  if (name == "vogel") return SamplerKind::Vogel;
  throw InputError("", 0, "sampler", "unknown sampler '" + name + "' (expected disk, square or vogel)");
}

Sampler::Sampler(SamplerKind kind, int requested_count) : kind_(kind) {
  if (requested_count < 1 || requested_count > 1'000'000)
    throw InputError("", 0, "samples", "must be in [1, 1000000], got " + std::to_string(requested_count));
  if (kind == SamplerKind::Vogel) {
    for (int i = 0; i < requested_count; ++i) {
      const double r = requested_count == 1 ? 0.0 : std::sqrt((i + 0.5) / requested_count);
      offsets_.emplace_back(r * std::cos(i * kGoldenAngle), r * std::sin(i * kGoldenAngle));
    }
    // Traced in Morton (Z-curve) order of their position, so that 16
    // consecutive points (one packet) are a compact patch of the disk; the
    // spiral's own order scatters them over all of it (incoherent packets).
    auto morton = [](const Eigen::Vector2d& p) {
      auto spread = [](std::uint32_t v) {  // bits of v into the even bits
        v &= 0xFFFF;
        v = (v | (v << 8)) & 0x00FF00FF;
        v = (v | (v << 4)) & 0x0F0F0F0F;
        v = (v | (v << 2)) & 0x33333333;
        return (v | (v << 1)) & 0x55555555;
      };
      const auto q = [](double c) { return static_cast<std::uint32_t>(std::lround((c + 1) * 0.5 * 65535)); };
      return spread(q(p.x())) | (spread(q(p.y())) << 1);
    };
    std::stable_sort(offsets_.begin(), offsets_.end(),
                     [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return morton(a) < morton(b); });
  } else {
    const int n = std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<double>(requested_count)))));
    // Cell order: first the whole 4 x 4 blocks (row-major within a block,
    // blocks row-major), then the leftover cells of the last rows / columns
    // (row-major). The renderer traces 16 consecutive samples as one packet,
    // so a packet is a compact patch of the cone (coherent traversal, nearby
    // texels) rather than a strip across it.
    std::vector<std::pair<int, int>> cells;
    const int whole = n / 4 * 4;
    for (int bj = 0; bj < whole; bj += 4)
      for (int bi = 0; bi < whole; bi += 4)
        for (int j = bj; j < bj + 4; ++j)
          for (int i = bi; i < bi + 4; ++i) cells.emplace_back(i, j);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if (i >= whole || j >= whole) cells.emplace_back(i, j);
    for (const auto& [i, j] : cells) {
      // Cell centres of an n x n grid on [-1, 1]²: no duplicates, (0,0) only for odd n.
      const double x = (2.0 * i + 1) / n - 1, y = (2.0 * j + 1) / n - 1;
      if (kind == SamplerKind::Square)
        offsets_.emplace_back(x, y);
      else
        offsets_.push_back(rosca(x, y) * (std::sqrt(kPi) / 2));  // onto the unit disk
    }
  }
  // Gaussian with FWHM 1 (in units of Δρ): exp(-4 ln 2 r²).
  double sum = 0;
  for (const auto& o : offsets_) {
    weights_.push_back(std::exp(-4 * std::log(2.0) * o.squaredNorm()));
    sum += weights_.back();
  }
  for (double& w : weights_) w /= sum;
}

void tangent_frame(double azimuth_deg, double elevation_deg, Eigen::Vector3d& axis, Eigen::Vector3d& e_az,
                   Eigen::Vector3d& e_el) {
  const double a = azimuth_deg * kDegToRad, e = elevation_deg * kDegToRad;
  const double ca = std::cos(a), sa = std::sin(a), ce = std::cos(e), se = std::sin(e);
  axis = {ce * sa, se, -ce * ca};
  e_az = {ca, 0, sa};             // d(axis)/da / cos e: defined at the poles too
  e_el = {-se * sa, ce, se * ca};  // d(axis)/de
}

std::vector<Eigen::Vector3d> sample_directions(const Sampler& sampler, double azimuth_deg, double elevation_deg,
                                               double acceptance_deg, bool mirror_x) {
  Eigen::Vector3d d, ea, ee;
  tangent_frame(azimuth_deg, elevation_deg, d, ea, ee);
  return detail::ConeOffsets(sampler, mirror_x).directions(d, ea, ee, acceptance_deg);
}

}  // namespace beeview::render
