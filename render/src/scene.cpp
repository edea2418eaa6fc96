#include "beeview/render/scene.h"

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <streambuf>
#include <string_view>
#include <system_error>
#include <utility>


#include "beeview/core/input_error.h"
#include "beeview/render/camera.h"
#include "sky_packet.h"
#include "scene_impl.h"

namespace beeview::render {

namespace {
void embree_error(void* user, RTCError code, const char* str) {
  auto* impl = static_cast<Scene::Impl*>(user);
  impl->error = "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (str ? str : "");
}
}  // namespace

int SceneBuilder::add_texture(Texture texture) {
  textures_.push_back(std::move(texture));
  return static_cast<int>(textures_.size()) - 1;
}

int SceneBuilder::add_material(Material material) {
  if (material.texture >= static_cast<int>(textures_.size()))
    throw std::invalid_argument("add_material: texture index out of range");
  materials_.push_back(std::move(material));
  return static_cast<int>(materials_.size()) - 1;
}

void SceneBuilder::add_mesh(std::vector<double> positions, std::vector<float> uvs, std::vector<std::uint32_t> triangles,
                            std::vector<std::int32_t> uv_triangles, int material, std::vector<float> vertex_rgb) {
  if (positions.size() % 3 != 0 || uvs.size() % 2 != 0 || triangles.size() % 3 != 0)
    throw std::invalid_argument("add_mesh: array sizes are not multiples of 3 / 2 / 3");
  if (!uv_triangles.empty() && uv_triangles.size() != triangles.size())
    throw std::invalid_argument("add_mesh: uv_triangles must match triangles");
  if (material < 0 || material >= static_cast<int>(materials_.size()))
    throw std::invalid_argument("add_mesh: material index out of range");
  const std::size_t nv = positions.size() / 3, nuv = uvs.size() / 2;
  if (nv > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("add_mesh: too many vertices");
  for (double p : positions)
    if (!std::isfinite(p)) throw std::invalid_argument("add_mesh: non-finite vertex coordinate");
  for (float t : uvs)
    if (!(std::fabs(t) <= 1e6f)) throw std::invalid_argument("add_mesh: texture coordinate not finite or beyond +-1e6");
  for (std::uint32_t i : triangles)
    if (i >= nv) throw std::invalid_argument("add_mesh: triangle refers to vertex " + std::to_string(i) +
                                             " of " + std::to_string(nv));
  for (std::int32_t i : uv_triangles)
    if (i >= static_cast<std::int64_t>(nuv))
      throw std::invalid_argument("add_mesh: triangle refers to texture coordinate " + std::to_string(i));
  if (!vertex_rgb.empty() && vertex_rgb.size() != positions.size())
    throw std::invalid_argument("add_mesh: vertex_rgb must have 3 values per vertex");
  for (float c : vertex_rgb)
    if (!(c >= 0 && c <= 1)) throw std::invalid_argument("add_mesh: vertex colour not in [0, 1]");
  meshes_.push_back({std::move(positions), std::move(uvs), std::move(triangles), std::move(uv_triangles), material,
                     std::move(vertex_rgb)});
}

bool SceneBuilder::add_grid(std::shared_ptr<const std::vector<float>> posts, std::uint32_t start, std::uint32_t stride,
                            int width, int height, int material, const std::vector<float>& uvs, double tol_texels) {
  if (!origin_) throw std::invalid_argument("add_grid: set the origin first");
  if (!posts || width < 2 || height < 2 || width > 32767 || height > 32767 || stride < static_cast<std::uint32_t>(width))
    throw std::invalid_argument("add_grid: width and height must be 2..32767 posts, stride >= width");
  if (material < 0 || material >= static_cast<int>(materials_.size()))
    throw std::invalid_argument("add_grid: material index out of range");
  const std::size_t last = start + static_cast<std::size_t>(height - 1) * stride + static_cast<std::size_t>(width - 1);
  if (posts->size() < 3 * (last + 1) + 1) throw std::invalid_argument("add_grid: the patch runs past the posts (or no padding)");
  const std::size_t n = static_cast<std::size_t>(width) * height;
  auto local = [&](std::size_t k) {
    const std::size_t i = 3 * (start + (k / width) * stride + k % width);
    return Eigen::Vector3d((*posts)[i], (*posts)[i + 1], (*posts)[i + 2]);
  };
  for (std::size_t k = 0; k < n; ++k)
    if (!local(k).allFinite()) throw std::invalid_argument("add_grid: non-finite post");
  std::optional<std::array<float, 12>> plane;
  const int tex = materials_[material].texture;
  if (!uvs.empty()) {
    if (uvs.size() != 2 * n) throw std::invalid_argument("add_grid: uvs must have 2 values per post");
    if (tex < 0) throw std::invalid_argument("add_grid: uvs given for a material without texture");
    const double side = std::max(textures_[tex].width(), textures_[tex].height());
    plane = detail::fit_uv_plane_points(
        n, local, [&](std::size_t k) { return Eigen::Vector2d(uvs[2 * k], uvs[2 * k + 1]); }, tol_texels / side);
    if (!plane) return false;
  }
  grids_.push_back({std::move(posts), start, stride, width, height, material, plane});
  return true;
}

Scene SceneBuilder::build(TextureFilter filter) && {
  auto impl = std::make_unique<Scene::Impl>();
  impl->bmin = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  impl->bmax = -impl->bmin;
  for (const auto& m : meshes_)
    for (std::size_t i = 0; i < m.positions.size(); i += 3) {
      const Eigen::Vector3d p(m.positions[i], m.positions[i + 1], m.positions[i + 2]);
      impl->bmin = impl->bmin.cwiseMin(p);
      impl->bmax = impl->bmax.cwiseMax(p);
    }
  for (const auto& g : grids_)
    for (int r = 0; r < g.height; ++r)
      for (int c = 0; c < g.width; ++c) {
        const float* q = &(*g.posts)[3 * (g.start + static_cast<std::size_t>(r) * g.stride + c)];
        const Eigen::Vector3d p = *origin_ + Eigen::Vector3d(q[0], q[1], q[2]);
        impl->bmin = impl->bmin.cwiseMin(p);
        impl->bmax = impl->bmax.cwiseMax(p);
      }
  if (origin_) {
    impl->origin = *origin_;
  } else if (impl->bmin.x() <= impl->bmax.x()) {
    impl->origin = ((impl->bmin + impl->bmax) / 2).array().round().matrix();
  }

  impl->device = rtcNewDevice(nullptr);
  if (!impl->device) throw std::runtime_error("cannot create an Embree device");
  rtcSetDeviceErrorFunction(impl->device, embree_error, impl.get());
  impl->scene = rtcNewScene(impl->device);
  rtcSetSceneBuildQuality(impl->scene, RTC_BUILD_QUALITY_MEDIUM);
  // Watertight intersection: without it a ray through a vertex or along an
  // edge shared by two triangles can pass between them (HardCases.RaysThrough
  // SharedVerticesAndEdgesDoNotLeakThroughAClosedMesh); the limit in bench
  // render traces the same scene, so it pays the same.
  // Terrain grids (millions of posts): Embree's compact BVH layout, for memory.
  rtcSetSceneFlags(impl->scene, grids_.empty() ? RTC_SCENE_FLAG_ROBUST
                                               : RTCSceneFlags(RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_COMPACT));

  std::vector<Scene::Mesh> shading;
  for (auto& m : meshes_) {
    const std::size_t nv = m.positions.size() / 3, nt = m.triangles.size() / 3;
    std::vector<float> local(m.positions.size() + 1, 0.0f);
    for (std::size_t i = 0; i < nv; ++i)
      for (int c = 0; c < 3; ++c)
        local[3 * i + c] = static_cast<float>(m.positions[3 * i + c] - impl->origin[c]);
    impl->positions.push_back(std::move(local));
    impl->triangles.push_back(std::move(m.triangles));
    RTCGeometry g = rtcNewGeometry(impl->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, impl->positions.back().data(), 0,
                               3 * sizeof(float), nv);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, impl->triangles.back().data(), 0,
                               3 * sizeof(std::uint32_t), nt);
    rtcCommitGeometry(g);
    rtcAttachGeometry(impl->scene, g);  // ids 0, 1, ... in order: geomID indexes `shading`
    rtcReleaseGeometry(g);
    impl->triangle_count += nt;
    impl->vertex_count += nv;
    const bool full_uv = !m.uv_triangles.empty() &&
                         std::all_of(m.uv_triangles.begin(), m.uv_triangles.end(), [](std::int32_t i) { return i >= 0; });
    Buffer<float> triangle_uv;
    if (full_uv) {
      triangle_uv.resize(2 * m.uv_triangles.size());
      for (std::size_t t = 0; t < nt; ++t) {
        const float* a = &m.uvs[2 * static_cast<std::size_t>(m.uv_triangles[3 * t])];
        const float* b = &m.uvs[2 * static_cast<std::size_t>(m.uv_triangles[3 * t + 1])];
        const float* c = &m.uvs[2 * static_cast<std::size_t>(m.uv_triangles[3 * t + 2])];
        float* o = &triangle_uv[6 * t];
        o[0] = a[0], o[1] = a[1], o[2] = b[0] - a[0], o[3] = b[1] - a[1], o[4] = c[0] - a[0], o[5] = c[1] - a[1];
      }
    }
    // log2 of texels (level 0) per metre of each triangle, for Filtered lookups:
    // sqrt(uv area x texture size / world area), isotropic.
    std::vector<float> log2_density;
    const int tex_index = materials_[m.material].texture;
    if (full_uv && tex_index >= 0) {
      const double texels = static_cast<double>(textures_[tex_index].width()) * textures_[tex_index].height();
      log2_density.resize(nt);
      for (std::size_t t = 0; t < nt; ++t) {
        const std::uint32_t* v = &impl->triangles.back()[3 * t];
        const Eigen::Vector3d p0(m.positions[3 * v[0]], m.positions[3 * v[0] + 1], m.positions[3 * v[0] + 2]);
        const Eigen::Vector3d p1(m.positions[3 * v[1]], m.positions[3 * v[1] + 1], m.positions[3 * v[1] + 2]);
        const Eigen::Vector3d p2(m.positions[3 * v[2]], m.positions[3 * v[2] + 1], m.positions[3 * v[2] + 2]);
        const double world = (p1 - p0).cross(p2 - p0).norm();
        const float* o = &triangle_uv[6 * t];
        const double uv = std::fabs(static_cast<double>(o[2]) * o[5] - static_cast<double>(o[3]) * o[4]);
        // Degenerate triangles read level 0.
        log2_density[t] = (world > 0 && uv > 0) ? static_cast<float>(0.5 * std::log2(uv * texels / world)) : -100.0f;
      }
    }
    std::optional<std::array<float, 12>> plane;
    if (full_uv && tex_index >= 0) {
      const Texture& tex = textures_[tex_index];
      plane = detail::fit_uv_plane(m.positions, impl->origin, impl->triangles.back(), m.uv_triangles, m.uvs,
                           1.0 / (256.0 * std::max(tex.width(), tex.height())));
    }
    shading.push_back({std::move(m.uvs), std::move(m.uv_triangles), m.material, full_uv, std::move(triangle_uv),
                       std::move(log2_density), plane, std::move(m.vertex_rgb), nullptr});
    // (The inner vector's buffer stays put when impl->triangles grows.)
    if (!shading.back().vertex_rgb.empty()) shading.back().vertex_index = impl->triangles.back().data();
    std::vector<double>().swap(m.positions);
  }
  // Grid patches after the meshes: their geometry ids follow.
  for (auto& g : grids_) {
    RTCGeometry geom = rtcNewGeometry(impl->device, RTC_GEOMETRY_TYPE_GRID);
    const std::size_t nposts = (g.posts->size() - 1) / 3;
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, g.posts->data(), 0,
                               3 * sizeof(float), nposts);
    auto* grid = static_cast<RTCGrid*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_GRID, 0, RTC_FORMAT_GRID, sizeof(RTCGrid), 1));
    if (!grid) throw std::runtime_error("building the scene failed: " + impl->error);
    grid->startVertexID = g.start;
    grid->stride = g.stride;
    grid->width = static_cast<unsigned short>(g.width);
    grid->height = static_cast<unsigned short>(g.height);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(impl->scene, geom);
    rtcReleaseGeometry(geom);
    if (impl->grid_posts.empty() || impl->grid_posts.back() != g.posts) impl->grid_posts.push_back(g.posts);
    const std::size_t cells = static_cast<std::size_t>(g.width - 1) * (g.height - 1);
    impl->triangle_count += 2 * cells;
    impl->vertex_count += static_cast<std::size_t>(g.width) * g.height;
    Scene::Mesh m;
    m.material = g.material;
    m.uv_plane = g.uv_plane;
    const int tex_index = materials_[g.material].texture;
    m.full_uv = g.uv_plane.has_value() && tex_index >= 0;  // textured through the plane alone
    if (m.full_uv) {
      // log2 texels per metre (level 0), one value for the grid's one primitive.
      const float* p = g.uv_plane->data();
      const Eigen::Vector3d au(p[0], p[1], p[2]), av(p[4], p[5], p[6]);
      const Texture& tex = textures_[tex_index];
      const double texels_per_m2 = au.cross(av).norm() * tex.width() * tex.height();
      m.log2_density.assign(1, texels_per_m2 > 0 ? static_cast<float>(0.5 * std::log2(texels_per_m2)) : -100.0f);
    }
    shading.push_back(std::move(m));
  }
  rtcCommitScene(impl->scene);
  if (!impl->error.empty()) throw std::runtime_error("building the scene failed: " + impl->error);
  Scene out(std::move(impl), std::move(shading), std::move(materials_), std::move(textures_), filter);
  out.warnings_ = std::move(warnings_);
  return out;
}

Scene::Scene(std::unique_ptr<Impl> impl, std::vector<Mesh> meshes, std::vector<Material> materials,
             std::vector<Texture> textures, TextureFilter filter)
    : impl_(std::move(impl)),
      meshes_(std::move(meshes)),
      materials_(std::move(materials)),
      textures_(std::move(textures)),
      filter_(filter) {
  set_filter(filter);
}

void Scene::set_filter(TextureFilter filter) {
  filter_ = filter;
  if (filter == TextureFilter::Filtered && mip_views_.empty()) {
    for (auto& t : textures_) t.build_mipmaps();
    // Plain views of every level for the vector kernel (textures do not move after this).
    for (const auto& t : textures_) {
      std::vector<detail::SkyLevel> v;
      for (int k = 0; k < t.levels(); ++k) v.push_back(detail::level_view(t.level(k)));
      mip_views_.push_back(std::move(v));
    }
  }
}

Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;
Scene::~Scene() = default;

const Eigen::Vector3d& Scene::origin() const { return impl_->origin; }
Eigen::Vector3d Scene::bounds_min() const { return impl_->bmin; }
Eigen::Vector3d Scene::bounds_max() const { return impl_->bmax; }
std::size_t Scene::triangle_count() const { return impl_->triangle_count; }
std::size_t Scene::vertex_count() const { return impl_->vertex_count; }
const std::vector<std::string>& Scene::warnings() const { return warnings_; }
std::size_t Scene::texture_bytes() const {
  std::size_t n = 0;
  for (const auto& t : textures_) n += t.bytes();
  return n;
}

std::optional<double> Scene::distance(const Eigen::Vector3d& position_m, const Eigen::Vector3d& direction) const {
  if (!position_m.allFinite() || !direction.allFinite() || !(direction.cwiseAbs().maxCoeff() > 0)) return std::nullopt;
  // Embree aborts on ray origins beyond ~1.8e18 in float: refuse them clearly.
  if (position_m.cwiseAbs().maxCoeff() > kMaxCoordinate_m)
    throw InputError("", 0, "position", "must be within 1e9 m of the scene origin on every axis");
  const Eigen::Vector3d d = unit_vector(direction);
  const Eigen::Vector3d o = position_m - impl_->origin;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh{};
  rh.ray.org_x = static_cast<float>(o.x());
  rh.ray.org_y = static_cast<float>(o.y());
  rh.ray.org_z = static_cast<float>(o.z());
  rh.ray.dir_x = static_cast<float>(d.x());
  rh.ray.dir_y = static_cast<float>(d.y());
  rh.ray.dir_z = static_cast<float>(d.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID || !std::isfinite(rh.ray.tfar) || rh.ray.tfar < 0)
    return std::nullopt;
  return static_cast<double>(rh.ray.tfar);
}

// ---------------------------------------------------------------- OBJ

}  // namespace beeview::render
