// The planar texture mapping of a mesh (an orthophoto draped on a terrain),
// found at load time: scene_impl.h.
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <cmath>

#include "scene_impl.h"

namespace beeview::render::detail {

std::optional<std::array<float, 12>> fit_uv_plane_points(std::size_t n,
                                                         const std::function<Eigen::Vector3d(std::size_t)>& local,
                                                         const std::function<Eigen::Vector2d(std::size_t)>& uv,
                                                         double tol_uv) {
  if (n == 0) return std::nullopt;
  const auto& pos = local;
  Eigen::Vector3d pm = Eigen::Vector3d::Zero();
  Eigen::Vector2d um = Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < n; ++k) pm += pos(k), um += uv(k);
  pm /= static_cast<double>(n), um /= static_cast<double>(n);
  Eigen::Matrix3d ppt = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 3, 2> pu = Eigen::Matrix<double, 3, 2>::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d dp = pos(k) - pm;
    ppt += dp * dp.transpose();
    pu += dp * (uv(k) - um).transpose();
  }
  const Eigen::CompleteOrthogonalDecomposition<Eigen::Matrix3d> cod(ppt);
  const Eigen::Matrix<double, 3, 2> a = cod.solve(pu);  // columns: gradients of u and v (per metre)
  if (!a.allFinite() || !pm.allFinite()) return std::nullopt;
  const Eigen::Vector3f c = pm.cast<float>();
  const Eigen::Vector2d uv_c = um + a.transpose() * (c.cast<double>() - pm);
  std::array<float, 12> plane{};
  for (int k = 0; k < 2; ++k) {
    for (int d = 0; d < 3; ++d) plane[4 * k + d] = static_cast<float>(a(d, k));
    plane[4 * k + 3] = static_cast<float>(uv_c(k));
  }
  for (int d = 0; d < 3; ++d) plane[8 + d] = c(d);
  for (const float x : plane)
    if (!std::isfinite(x)) return std::nullopt;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3f p = local(k).cast<float>();  // as Embree has it
    const float dx = p.x() - c.x(), dy = p.y() - c.y(), dz = p.z() - c.z();
    const Eigen::Vector2d want = uv(k);
    for (int j = 0; j < 2; ++j) {
      const float* q = &plane[4 * j];
      const float got = std::fma(q[2], dz, std::fma(q[1], dy, std::fma(q[0], dx, q[3])));
      if (!(std::fabs(got - want(j)) <= tol_uv)) return std::nullopt;
    }
  }
  return plane;
}

std::optional<std::array<float, 12>> fit_uv_plane(const std::vector<double>& positions, const Eigen::Vector3d& origin,
                                                  const std::vector<std::uint32_t>& triangles,
                                                  const std::vector<std::int32_t>& uv_triangles,
                                                  const std::vector<float>& uvs, double tol_uv) {
  if (uv_triangles.size() != triangles.size()) return std::nullopt;
  // Every triangle corner counts (shared vertices more than once).
  return fit_uv_plane_points(
      triangles.size(),
      [&](std::size_t k) {
        const std::size_t i = 3 * static_cast<std::size_t>(triangles[k]);
        return Eigen::Vector3d(positions[i] - origin.x(), positions[i + 1] - origin.y(), positions[i + 2] - origin.z());
      },
      [&](std::size_t k) {
        const std::size_t i = 2 * static_cast<std::size_t>(uv_triangles[k]);
        return Eigen::Vector2d(uvs[i], uvs[i + 1]);
      },
      tol_uv);
}

}  // namespace beeview::render::detail
