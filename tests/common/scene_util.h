// Small test scenes built in memory.
#pragma once

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "beeview/render/scene.h"
#include "beeview/core/angles.h"
#include "beeview/render/texture.h"

namespace beeview::test {

// Double-precision ray-triangle intersection (Möller and Trumbore 1997, "Fast,
// minimum storage ray-triangle intersection"): the ray o + t d meets triangle
// (a, b, c) at t > 0 with barycentrics u (of b) and v (of c).
inline bool intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                      const Eigen::Vector3d& b, const Eigen::Vector3d& c, double& t, double& u, double& v) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::fabs(det) < 1e-15) return false;
  const Eigen::Vector3d s = o - a;
  u = s.dot(p) / det;
  if (u < 0 || u > 1) return false;
  const Eigen::Vector3d q = s.cross(e1);
  v = d.dot(q) / det;
  if (v < 0 || u + v > 1) return false;
  t = e2.dot(q) / det;
  return t > 0;
}

// Adds a UV sphere of radius r around c (48 x 24 quads) with material
// `material` to a builder: uv = (longitude / 2 pi, (latitude + pi/2) / pi).
inline void add_sphere(render::SceneBuilder& sb, const Eigen::Vector3d& c, double r, int material) {
  using beeview::kPi;
  const int nlon = 48, nlat = 24;
  std::vector<double> pos;
  std::vector<float> uv;
  std::vector<std::uint32_t> tri;
  for (int j = 0; j <= nlat; ++j)
    for (int i = 0; i <= nlon; ++i) {
      const double lon = 2 * kPi * i / nlon, lat = -kPi / 2 + kPi * j / nlat;
      pos.insert(pos.end(), {c.x() + r * std::cos(lat) * std::sin(lon), c.y() + r * std::sin(lat),
                             c.z() + r * std::cos(lat) * std::cos(lon)});
      uv.insert(uv.end(), {static_cast<float>(static_cast<double>(i) / nlon), static_cast<float>(static_cast<double>(j) / nlat)});
    }
  for (int j = 0; j < nlat; ++j)
    for (int i = 0; i < nlon; ++i) {
      const std::uint32_t a = j * (nlon + 1) + i, b = a + 1, cc = a + nlon + 1, d = cc + 1;
      tri.insert(tri.end(), {a, b, d, a, d, cc});
    }
  std::vector<std::int32_t> uvt(tri.begin(), tri.end());
  sb.add_mesh(pos, uv, tri, uvt, material);
}

// The inside of a textured UV sphere of radius r around c: every ray from
// near c hits it.
inline render::Scene inside_sphere(const Eigen::Vector3d& c, double r, render::Texture texture,
                                   render::TextureFilter filter) {
  render::SceneBuilder sb;
  const int t = sb.add_texture(std::move(texture));
  const int m = sb.add_material({"sphere", {1, 0, 1}, t, render::TextureWrap::Repeat});
  add_sphere(sb, c, r, m);
  return std::move(sb).build(filter);
}

}  // namespace beeview::test
