// Scene's private state, shared by its source files: scene.cpp (the builder),
// scene_kernels.cpp (what the ray kernels read), obj_loader.cpp, ply_loader.cpp; and the
// planar-uv fit of uv_plane_fit.cpp.
#pragma once

#include <embree3/rtcore.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "beeview/render/scene.h"

namespace beeview::render {

struct Scene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d bmin, bmax;
  // One position buffer per mesh (float, relative to origin, padded by one
  // float: Embree may read 16 bytes at the last vertex).
  std::vector<std::vector<float>> positions;
  std::vector<std::vector<std::uint32_t>> triangles;
  // The post arrays of grid patches (SceneBuilder::add_grid), shared by them.
  std::vector<std::shared_ptr<const std::vector<float>>> grid_posts;
  std::size_t triangle_count = 0, vertex_count = 0;
  std::string error;  // last Embree error

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace detail {

// A scene file's point (x, y, z) in beeview's right-handed, y-up world, as
// SceneOptions::axes says the file's axes are (scene.h, AxisConvention).
inline Eigen::Vector3d to_world_axes(double x, double y, double z, AxisConvention axes) {
  switch (axes) {
    case AxisConvention::YUpRightHanded: return {x, y, z};
    case AxisConvention::ZUpRightHanded: return {x, z, -y};
    case AxisConvention::YUpLeftHanded: return {x, y, -z};
  }
  return {x, y, z};
}

// The affine map uv = A (p - c) + uv_c (p in scene-local metres, c the mesh's
// centroid as a float, uv_c the uv there) that reproduces every corner's uv to
// within tol_uv, if there is one (least squares through the centroid; minimum
// norm where the mesh is flat or a line). Checked as the kernels evaluate it:
// in float, from the float corner positions Embree traces. Anchoring at the
// mesh keeps the float error relative to the mesh's size and the viewing
// distance, not to the distance from the scene's origin.
std::optional<std::array<float, 12>> fit_uv_plane(const std::vector<double>& positions, const Eigen::Vector3d& origin,
                                                  const std::vector<std::uint32_t>& triangles,
                                                  const std::vector<std::int32_t>& uv_triangles,
                                                  const std::vector<float>& uvs, double tol_uv);
// The same fit for n points given directly: local(k) is point k in
// scene-local metres (checked as Embree has it, in float), uv(k) its
// texture coordinates.
std::optional<std::array<float, 12>> fit_uv_plane_points(std::size_t n, const std::function<Eigen::Vector3d(std::size_t)>& local,
                                                         const std::function<Eigen::Vector2d(std::size_t)>& uv,
                                                         double tol_uv);

}  // namespace detail
}  // namespace beeview::render
