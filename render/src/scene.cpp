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

#ifndef TINYOBJLOADER_USE_DOUBLE
#define TINYOBJLOADER_USE_DOUBLE
#endif
#include <tiny_obj_loader.h>

#include "beeview/core/input_error.h"
#include "beeview/render/camera.h"
#include "sky_packet.h"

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
  std::size_t triangle_count = 0, vertex_count = 0;
  std::string error;  // last Embree error

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace {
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
                                                  const std::vector<float>& uvs, double tol_uv) {
  const std::size_t n = triangles.size();
  if (n == 0 || uv_triangles.size() != n) return std::nullopt;
  auto pos = [&](std::size_t k) {
    const std::size_t i = 3 * static_cast<std::size_t>(triangles[k]);
    return Eigen::Vector3d(positions[i] - origin.x(), positions[i + 1] - origin.y(), positions[i + 2] - origin.z());
  };
  auto uv = [&](std::size_t k) {
    const std::size_t i = 2 * static_cast<std::size_t>(uv_triangles[k]);
    return Eigen::Vector2d(uvs[i], uvs[i + 1]);
  };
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
    const Eigen::Vector3f p = pos(k).cast<float>();  // as Embree has it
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
                            std::vector<std::int32_t> uv_triangles, int material) {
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
  meshes_.push_back({std::move(positions), std::move(uvs), std::move(triangles), std::move(uv_triangles), material});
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
  rtcSetSceneFlags(impl->scene, RTC_SCENE_FLAG_ROBUST);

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
      plane = fit_uv_plane(m.positions, impl->origin, impl->triangles.back(), m.uv_triangles, m.uvs,
                           1.0 / (256.0 * std::max(tex.width(), tex.height())));
    }
    shading.push_back({std::move(m.uvs), std::move(m.uv_triangles), m.material, full_uv, std::move(triangle_uv),
                       std::move(log2_density), plane});
    std::vector<double>().swap(m.positions);
  }
  rtcCommitScene(impl->scene);
  if (!impl->error.empty()) throw std::runtime_error("building the scene failed: " + impl->error);
  return Scene(std::move(impl), std::move(shading), std::move(materials_), std::move(textures_), filter);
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

#if defined(__x86_64__)
void shade_packet16_filtered_avx512(const float* triangle_uv, const float* plane, const float* log2_density,
                                    const RTCRayHit16& rh, const float* log2_fp, const float* w,
                                    const detail::SkyLevel* levels, int level_count, bool repeat, float* acc_r,
                                    float* acc_g, float* acc_b);
#endif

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

void Scene::accumulate16_filtered(unsigned geom_id, const RTCRayHit16& hits, const float* log2_footprint_m,
                                  const float* w, float* acc_r, float* acc_g, float* acc_b) const {
  TextureWrap wrap;
  const Texture* tex = packet_texture(geom_id, wrap);
  const Mesh& m = meshes_[geom_id];
#if defined(__x86_64__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  const int t = materials_[m.material].texture;
  if (avx512 && static_cast<std::size_t>(t) < mip_views_.size() && !mip_views_[t].empty())
    return shade_packet16_filtered_avx512(m.triangle_uv.data(), uv_plane(geom_id), m.log2_density.data(), hits,
                                          log2_footprint_m, w, mip_views_[t].data(),
                                          static_cast<int>(mip_views_[t].size()), wrap == TextureWrap::Repeat,
                                          acc_r, acc_g, acc_b);
#endif
  alignas(64) float su[16], sv[16], lod[16];
  hit_uv16(geom_id, hits, w, su, sv);
  for (int l = 0; l < 16; ++l) lod[l] = w[l] > 0 ? log2_footprint_m[l] + m.log2_density[hits.hit.primID[l]] : 0.0f;
  tex->accumulate16_lod(su, sv, lod, w, wrap, acc_r, acc_g, acc_b);
}
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;
Scene::~Scene() = default;

#if defined(__x86_64__)
void interpolate_uv16_avx2(const float* triangle_uv, const unsigned* prim_id, const float* bu, const float* bv,
                           const float* w, float* su, float* sv);
void hit_uv16_avx512(const float* triangle_uv, const float* plane, const RTCRayHit16& rh, const float* w, float* su,
                     float* sv);
void plane_uv16_avx2(const float* plane, const float* const org[3], const float* const dir[3], const float* tfar,
                     const float* w, float* su, float* sv);
void shade_packet16_avx512(const float* triangle_uv, const float* plane, const RTCRayHit16& rh, const float* w,
                           const std::uint32_t* tiles, int width, int height, int tiles_x, bool bilinear, bool repeat,
                           float* acc_r, float* acc_g, float* acc_b);
#endif

void Scene::accumulate16(unsigned geom_id, const RTCRayHit16& hits, const float* w, float* acc_r, float* acc_g,
                         float* acc_b) const {
  TextureWrap wrap;
  const Texture* tex = packet_texture(geom_id, wrap);
#if defined(__x86_64__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (avx512)
    return shade_packet16_avx512(meshes_[geom_id].triangle_uv.data(), uv_plane(geom_id), hits, w, tex->tiles(),
                                 tex->width(), tex->height(), tex->tiles_x(), filter_ != TextureFilter::Nearest,
                                 wrap == TextureWrap::Repeat, acc_r, acc_g, acc_b);
#endif
  alignas(64) float su[16], sv[16];
  hit_uv16(geom_id, hits, w, su, sv);
  tex->accumulate16(su, sv, w, filter_, wrap, acc_r, acc_g, acc_b);
}

// Planar-mapped uv of 16 hits in plain C++: the same fused multiply-adds, in
// the same order, as plane_uv16_avx2 and plane_uv_regs, so the same values
// (UvPlane.ScalarAvx2AndAvx512FormsGiveTheSameBits).
void plane_uv16_scalar(const float* plane, const float* const org[3], const float* const dir[3], const float* tfar,
                       const float* w, float* su, float* sv) {
  for (int l = 0; l < 16; ++l) {
    const float px = std::fma(tfar[l], dir[0][l], org[0][l] - plane[8]);
    const float py = std::fma(tfar[l], dir[1][l], org[1][l] - plane[9]);
    const float pz = std::fma(tfar[l], dir[2][l], org[2][l] - plane[10]);
    const float u = std::fma(plane[2], pz, std::fma(plane[1], py, std::fma(plane[0], px, plane[3])));
    const float v = std::fma(plane[6], pz, std::fma(plane[5], py, std::fma(plane[4], px, plane[7])));
    su[l] = w[l] > 0 ? u : 0.0f;
    sv[l] = w[l] > 0 ? v : 0.0f;
  }
}

void Scene::hit_uv16(unsigned geom_id, const RTCRayHit16& hits, const float* w, float* su, float* sv) const {
  const Mesh& m = meshes_[geom_id];
  const float* plane = uv_plane(geom_id);
#if defined(__x86_64__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (avx512) return hit_uv16_avx512(m.triangle_uv.data(), plane, hits, w, su, sv);
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#endif
  if (plane) {
    const RTCRay16& r = hits.ray;
    const float* org[3] = {r.org_x, r.org_y, r.org_z};
    const float* dir[3] = {r.dir_x, r.dir_y, r.dir_z};
#if defined(__x86_64__)
    if (avx2) return plane_uv16_avx2(plane, org, dir, r.tfar, w, su, sv);
#endif
    return plane_uv16_scalar(plane, org, dir, r.tfar, w, su, sv);
  }
#if defined(__x86_64__)
  if (avx2) return interpolate_uv16_avx2(m.triangle_uv.data(), hits.hit.primID, hits.hit.u, hits.hit.v, w, su, sv);
#endif
  for (int l = 0; l < 16; ++l) {
    su[l] = sv[l] = 0.0f;
    if (!(w[l] > 0)) continue;
    const float* t = &m.triangle_uv[6 * static_cast<std::size_t>(hits.hit.primID[l])];
    su[l] = t[0] + hits.hit.u[l] * t[2] + hits.hit.v[l] * t[4];
    sv[l] = t[1] + hits.hit.u[l] * t[3] + hits.hit.v[l] * t[5];
  }
}

RTCScene Scene::embree() const { return impl_->scene; }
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

namespace {

Eigen::Vector3d convert_axes(double x, double y, double z, AxisConvention axes) {
  switch (axes) {
    case AxisConvention::YUpRightHanded: return {x, y, z};
    case AxisConvention::ZUpRightHanded: return {x, z, -y};
    case AxisConvention::YUpLeftHanded: return {x, y, -z};
  }
  return {x, y, z};
}

// A face record's references: each corner v[/vt[/vn]] must name a vertex (and
// texture coordinate) defined on an earlier line: 1-based, or negative
// (relative to the last one). tinyobjloader drops a face that does not, without
// a word.
struct ForwardRef {  // the largest positive reference beyond what was defined so far
  long index = 0;
  int line = 0, corner = 0;
};
void check_face(const std::string& path, int line_no, const std::string& line, long v_count, long vt_count,
                ForwardRef forward[2]) {
  // Scanned in place (a scene has a face line per triangle or quad: no
  // streams or temporary strings here).
  static const char* const kWhat[2] = {"vertex", "texture coordinate"};
  static const char* const kWhats[2] = {"vertices", "texture coordinates"};
  const char* c = line.c_str() + 1;
  int k = 0;
  auto blank = [](char ch) { return ch == ' ' || ch == '\t' || ch == '\r'; };
  while (true) {
    while (blank(*c)) ++c;
    if (*c == '\0' || *c == '#') break;
    const char* token = c;
    while (*c != '\0' && !blank(*c)) ++c;
    const std::string_view corner(token, static_cast<std::size_t>(c - token));
    ++k;
    const char* p = token;
    for (int part = 0; part < 2 && p < c; ++part) {
      if (part == 1 && *p == '/') {  // v//vn: no texture coordinate
        ++p;
        continue;
      }
      const bool negative = *p == '-';
      if (*p == '-' || *p == '+') ++p;
      long i = 0;
      int digits = 0;
      for (; p < c && *p >= '0' && *p <= '9' && digits < 18; ++p, ++digits) i = 10 * i + (*p - '0');
      if (digits == 0 || (p < c && *p != '/'))
        throw InputError(path, line_no, "f",
                         "corner " + std::to_string(k) + ": '" + std::string(corner) + "' is not v[/vt[/vn]]");
      if (p < c) ++p;  // the '/'
      if (negative) i = -i;
      const long count = part == 0 ? v_count : vt_count;
      if (i == 0 || (i < 0 && -i > count))
        throw InputError(path, line_no, "f",
                         "corner " + std::to_string(k) + " refers to " + kWhat[part] + " " + std::to_string(i) +
                             ", but " + std::to_string(count) + " " + (count == 1 ? kWhat[part] : kWhats[part]) +
                             (count == 1 ? " is" : " are") + " defined before it");
      if (i > count && i > forward[part].index) forward[part] = {i, line_no, k};
    }
  }
  if (k < 3) throw InputError(path, line_no, "f", "a face needs at least 3 corners, got " + std::to_string(k));
}

// The pre-scan below reads the OBJ (and each MTL file it names) once before
// tinyobjloader parses them, only to check and to find line numbers:
// tinyobjloader reads an unparsable number as 0, drops a face with a bad
// reference, opens whatever an mtllib record names (/dev/zero never ends) and
// renders a usemtl name no MTL defines grey, all without a word, and its
// messages carry no line. The parsing itself stays tinyobjloader's; the
// pre-scan follows its reading of the records (tiny_obj_loader.h, 2.0.0rc10:
// LoadObj, LoadMtl) so that both see the same lines and names.

constexpr bool is_blank(char c) { return c == ' ' || c == '\t'; }  // tinyobjloader's IS_SPACE

// Lines as tinyobjloader's safeGetline splits them: a line ends at "\n",
// "\r\n" or a lone "\r", so that the pre-scan's line numbers are its.
class LineReader {
 public:
  explicit LineReader(std::istream& in) : in_(in) {}
  bool next(std::string& line) {
    if (rest_ == std::string::npos) {
      if (!std::getline(in_, line)) return false;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.find('\r') == std::string::npos) return true;
      buffer_.swap(line);  // old Mac line ends inside: split it further
      rest_ = 0;
    }
    const std::size_t cr = buffer_.find('\r', rest_);
    line.assign(buffer_, rest_, cr == std::string::npos ? std::string::npos : cr - rest_);
    rest_ = cr == std::string::npos ? std::string::npos : cr + 1;
    return true;
  }

 private:
  std::istream& in_;
  std::string buffer_;
  std::size_t rest_ = std::string::npos;  // where the next line starts in buffer_, npos: read another
};

// A stream over text in memory, without a copy.
class TextBuf : public std::streambuf {
 public:
  explicit TextBuf(std::string& text) { setg(text.data(), text.data(), text.data() + text.size()); }
};

// One material as tinyobjloader's LoadMtl pushes it, with the lines of the
// records that set its colour and texture (the last of each; 0 = none).
struct MtlMaterial {
  std::string name;
  int kd_line = 0, map_kd_line = 0;
};

// An MTL file an mtllib record names.
struct MtlFile {
  int obj_line = 0;                     // of the first mtllib record that names it
  std::vector<MtlMaterial> materials;  // in LoadMtl's order
};

// What the pre-scan learnt of an OBJ file.
struct ObjScan {
  std::string obj;                       // the OBJ's path
  std::filesystem::path folder;          // relative mtllib names are looked up here
  std::map<std::string, MtlFile> mtl;    // every mtllib target, by the path it is read from
  std::vector<std::string> warnings;     // in line order, at most kMaxWarnings + 1
};

// A larger mtllib target is refused: MTL files are text of a few kB. The
// read stops there too (a file may grow after the check, and some, in /proc,
// hold more than their size says).
constexpr std::uintmax_t kMaxMtlBytes = std::uintmax_t{256} << 20;
constexpr std::size_t kMaxWarnings = 20;

const char* file_kind(std::filesystem::file_type t) {  // nullptr: no name for it
  switch (t) {
    case std::filesystem::file_type::directory: return "a folder";
    case std::filesystem::file_type::character: return "a character device";
    case std::filesystem::file_type::block: return "a block device";
    case std::filesystem::file_type::fifo: return "a FIFO";
    case std::filesystem::file_type::socket: return "a socket";
    default: return nullptr;
  }
}

// Checks an mtllib target before anything opens it: it must be a regular
// file of at most kMaxMtlBytes (opening a FIFO blocks; /dev/zero never ends).
// Errors name the OBJ's mtllib line.
void check_mtl_target(const ObjScan& scan, int line, const std::string& name, const std::string& file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(file, ec);
  if (st.type() == fs::file_type::not_found) {
    const std::string where = scan.folder.empty() ? std::string("the current folder") : scan.folder.string();
    throw InputError(scan.obj, line, "mtllib",
                     "no such material file '" + name + "'" +
                         (fs::path(name).is_absolute() ? std::string() : " (looked in " + where + ")"));
  }
  if (ec) throw InputError(scan.obj, line, "mtllib", "cannot read material file '" + file + "': " + ec.message());
  if (st.type() != fs::file_type::regular) {
    const char* kind = file_kind(st.type());
    throw InputError(scan.obj, line, "mtllib",
                     "material file '" + file + "' is " +
                         (kind ? std::string(kind) + ", not a regular file" : std::string("not a regular file")));
  }
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) throw InputError(scan.obj, line, "mtllib", "cannot read material file '" + file + "': " + ec.message());
  if (size > kMaxMtlBytes)
    throw InputError(scan.obj, line, "mtllib",
                     "material file '" + file + "' is " + std::to_string(size) + " bytes; at most 256 MiB are read");
}

// The whole of a checked MTL file, reading at most kMaxMtlBytes + 1 bytes
// (it may have changed since it was checked).
std::string read_mtl(const ObjScan& scan, int line, const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(scan.obj, line, "mtllib", "cannot open material file '" + file + "' for reading");
  std::string text;
  char chunk[1 << 16];
  while (in) {
    in.read(chunk, sizeof chunk);
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxMtlBytes)
      throw InputError(scan.obj, line, "mtllib", "material file '" + file + "' is larger than 256 MiB");
  }
  if (in.bad()) throw InputError(scan.obj, line, "mtllib", "read error in material file '" + file + "'");
  return text;
}

// The materials of an MTL file as LoadMtl pushes them: one per newmtl with a
// name, and the last one always (even without a name: then it holds what
// came before any newmtl).
std::vector<MtlMaterial> scan_mtl(std::string& text) {
  TextBuf buf(text);
  std::istream in(&buf);
  LineReader lines(in);
  std::vector<MtlMaterial> out;
  MtlMaterial current;
  std::string line;
  int n = 0;
  while (lines.next(line)) {
    ++n;
    line.erase(line.find_last_not_of(" \t") + 1);
    const char* t = line.c_str();  // as LoadMtl: up to a NUL
    t += std::strspn(t, " \t");
    if (*t == '\0' || *t == '#') continue;
    if (std::strncmp(t, "newmtl", 6) == 0 && is_blank(t[6])) {
      if (!current.name.empty()) out.push_back(std::move(current));
      current = MtlMaterial{t + 7};
    } else if (t[0] == 'K' && t[1] == 'd' && is_blank(t[2])) {
      current.kd_line = n;
    } else if (std::strncmp(t, "map_Kd", 6) == 0 && is_blank(t[6])) {
      current.map_kd_line = n;
    }
  }
  out.push_back(std::move(current));
  return out;
}

// The file names of an mtllib record as LoadObj splits them (SplitString:
// at ' ', '\' takes the next character as it is); empty ones left out.
std::vector<std::string> split_mtllib(const char* s) {
  std::vector<std::string> names;
  std::string name;
  bool escaped = false;
  for (; *s != '\0'; ++s) {
    if (!escaped && *s == '\\') {
      escaped = true;
      continue;
    }
    if (!escaped && *s == ' ') {
      if (!name.empty()) names.push_back(std::move(name));
      name.clear();
      continue;
    }
    escaped = false;
    name += *s;
  }
  if (!name.empty()) names.push_back(std::move(name));
  return names;
}

// The path an mtllib name is read from: relative names from the OBJ's
// folder, absolute names as they are.
std::string mtl_path(const ObjScan& scan, const std::string& name) { return (scan.folder / name).string(); }

// tinyobjloader reads an unparsable number ("nan", "1.2.3", "abc") as 0
// without a word. Scan the numeric records (v, vt, vn) first: only digits,
// signs, '.', 'e'/'E' and blanks may appear there. Names line and field.
// Also checks every face's references, every mtllib target (and reads the
// MTL files' material names and lines) and notes usemtl names that no mtllib
// before them defines.
ObjScan prescan_obj(const std::string& path) {
  ObjScan scan;
  scan.obj = path;
  scan.folder = std::filesystem::path(path).parent_path();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open scene file for reading");
  LineReader lines(in);
  std::string line;
  int n = 0;
  long v_count = 0, vt_count = 0;
  ForwardRef forward[2];
  std::map<std::string, int> defined;                  // material name -> first mtllib line that defines it
  std::vector<std::pair<int, std::string>> undefined;  // first use of each name not defined before it
  std::set<std::string> undefined_names;
  std::vector<std::pair<int, std::string>> notes;      // (line, warning)
  while (lines.next(line)) {
    ++n;
    const std::size_t first = line.find_first_not_of(" \t");  // LoadObj skips leading blanks
    if (first == std::string::npos) continue;
    if (first > 0) line.erase(0, first);
    if (line.compare(0, 6, "usemtl") == 0) {  // LoadObj: no blank needed after it
      const char* s = line.c_str() + 6;
      s += std::strspn(s, " \t");
      std::string name(s, std::strcspn(s, " \t\r"));
      if (defined.count(name) == 0 && undefined_names.insert(name).second) undefined.emplace_back(n, std::move(name));
      continue;
    }
    if (line.compare(0, 6, "mtllib") == 0 && line.size() > 6 && is_blank(line[6])) {
      const std::vector<std::string> names = split_mtllib(line.c_str() + 7);
      if (names.empty()) notes.emplace_back(n, path + ":" + std::to_string(n) + ": mtllib names no file; ignored");
      for (const std::string& name : names) {
        const std::string file = mtl_path(scan, name);
        auto it = scan.mtl.find(file);
        if (it == scan.mtl.end()) {
          check_mtl_target(scan, n, name, file);
          std::string text = read_mtl(scan, n, file);
          it = scan.mtl.emplace(file, MtlFile{n, scan_mtl(text)}).first;
        }
        for (const MtlMaterial& m : it->second.materials) defined.emplace(m.name, n);
      }
      continue;
    }
    if (line.size() >= 2 && line[0] == 'f' && is_blank(line[1])) {
      check_face(path, n, line, v_count, vt_count, forward);
      continue;
    }
    if (line.size() < 2 || line[0] != 'v') continue;
    if (is_blank(line[1])) ++v_count;
    if (line[1] == 't' && line.size() > 2 && is_blank(line[2])) ++vt_count;
    std::size_t start;
    const char* field;
    if (is_blank(line[1])) {
      start = 1, field = "v";
    } else if ((line[1] == 't' || line[1] == 'n') && line.size() > 2 && is_blank(line[2])) {
      start = 2, field = line[1] == 't' ? "vt" : "vn";
    } else {
      continue;
    }
    int values = 0;
    bool in_token = false;
    for (std::size_t i = start; i < line.size(); ++i) {
      const char c = line[i];
      if (c == ' ' || c == '\t' || c == '\r') {
        in_token = false;
        continue;
      }
      if (c == '#') break;
      if (!((c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E'))
        throw InputError(path, n, field, "not a number: '" + line.substr(start + 1) + "'");
      if (!in_token) ++values, in_token = true;
    }
    if (values < (field[1] == 't' ? 1 : 3))
      throw InputError(path, n, field, "expects " + std::string(field[1] == 't' ? "at least 1" : "3") +
                                           " numbers, got " + std::to_string(values));
  }
  const long total[2] = {v_count, vt_count};
  for (int part = 0; part < 2; ++part)
    if (forward[part].index > total[part]) {
      const std::string what = part == 0 ? "vertex" : "texture coordinate";
      const std::string whats = part == 0 ? "vertices" : "texture coordinates";
      throw InputError(path, forward[part].line, "f",
                       "corner " + std::to_string(forward[part].corner) + " refers to " + what + " " +
                           std::to_string(forward[part].index) + ", but the file defines " +
                           std::to_string(total[part]) + " " + (total[part] == 1 ? what : whats));
    }
  // Faces after a usemtl that names no material get the default one, as in
  // the thesis system: not an error, but the user hears of it (once a name).
  for (auto& [line_no, name] : undefined) {
    const auto later = defined.find(name);
    notes.emplace_back(line_no, path + ":" + std::to_string(line_no) + ": usemtl '" + name + "' " +
                                    (later == defined.end()
                                         ? std::string("is not defined in any mtllib file")
                                         : "comes before the mtllib that defines it (line " +
                                               std::to_string(later->second) + ")") +
                                    "; its faces get the default grey material");
  }
  std::stable_sort(notes.begin(), notes.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t i = 0; i < notes.size() && i < kMaxWarnings; ++i)
    scan.warnings.push_back(std::move(notes[i].second));
  if (notes.size() > kMaxWarnings)
    scan.warnings.push_back(path + ": and " + std::to_string(notes.size() - kMaxWarnings) + " more warnings");
  return scan;
}

// Hands LoadObj the MTL files the pre-scan checked, and only those, from the
// paths it checked (tinyobjloader's own MaterialFileReader would open any
// path, join even an absolute name to the OBJ's folder and split that folder
// at ':'). Every file of an mtllib record is read, in order, each once (the
// Wavefront OBJ format, display/render attributes: "mtllib filename1
// filename2 ...", the first file searched first; LoadMtl keeps a name's first
// definition): LoadObj stops at the first file the reader reports read, so it
// reports none. Notes where each material came from, for errors naming its
// MTL line.
class CheckedMtlReader : public tinyobj::MaterialReader {
 public:
  struct Source {
    std::string file;  // the MTL file (the OBJ where unknown)
    MtlMaterial lines;
  };
  explicit CheckedMtlReader(const ObjScan& scan) : scan_(scan) {}

  bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* material_map, std::string* /*warn*/, std::string* /*err*/) override {
    if (failure_ || name.empty()) return false;
    try {
      const std::string file = mtl_path(scan_, name);
      const auto it = scan_.mtl.find(file);
      if (it == scan_.mtl.end() || !read_.insert(file).second) return false;
      std::string text = read_mtl(scan_, it->second.obj_line, file);
      TextBuf buf(text);
      std::istream in(&buf);
      const std::size_t before = materials->size();
      std::string warn, err;
      tinyobj::LoadMtl(material_map, materials, &in, &warn, &err);
      // The pre-scan's lines hold if it saw the same materials (else: line 0).
      const std::vector<MtlMaterial>& seen = it->second.materials;
      bool same = materials->size() - before == seen.size();
      for (std::size_t i = 0; same && i < seen.size(); ++i) same = (*materials)[before + i].name == seen[i].name;
      sources_.resize(materials->size());
      for (std::size_t i = before; i < materials->size(); ++i)
        sources_[i] = {file, same ? seen[i - before] : MtlMaterial{(*materials)[i].name}};
    } catch (...) {
      failure_ = std::current_exception();
    }
    return false;
  }

  // Rethrows what went wrong while reading an MTL file (LoadObj cannot pass it on).
  void rethrow_failure() const {
    if (failure_) std::rethrow_exception(failure_);
  }
  Source source(std::size_t material) const {
    return material < sources_.size() ? sources_[material] : Source{scan_.obj, {}};
  }

 private:
  const ObjScan& scan_;
  std::set<std::string> read_;
  std::vector<Source> sources_;  // by material index
  std::exception_ptr failure_;
};

}  // namespace

Scene Scene::load_obj(const std::string& path, const SceneOptions& options) {
  namespace fs = std::filesystem;
  if (!fs::is_regular_file(path)) throw InputError(path, 0, "", "no such scene file");
  ObjScan scan = prescan_obj(path);
  std::ifstream obj(path, std::ios::binary);
  if (!obj) throw InputError(path, 0, "", "cannot open scene file for reading");
  CheckedMtlReader mtl(scan);
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> mats;
  std::string warn, err;
  const bool parsed = tinyobj::LoadObj(&attrib, &shapes, &mats, &warn, &err, &obj, &mtl, /*triangulate=*/true,
                                       /*default_vcols_fallback=*/false);
  mtl.rethrow_failure();
  if (!parsed) {
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    throw InputError(path, 0, "", "cannot parse OBJ: " + err);
  }
  // tinyobjloader's `warn` is not passed on: the pre-scan has reported what
  // matters in it (missing MTL files, usemtl names no MTL defines) with lines.

  SceneBuilder b;
  const fs::path base = fs::path(path).parent_path();
  std::vector<int> texture_of_file;  // material index -> builder material
  std::map<std::string, int> loaded;
  for (std::size_t i = 0; i < mats.size(); ++i) {
    const auto& m = mats[i];
    const CheckedMtlReader::Source source = mtl.source(i);
    Material out;
    out.name = m.name;
    out.diffuse = {static_cast<float>(m.diffuse[0]), static_cast<float>(m.diffuse[1]),
                   static_cast<float>(m.diffuse[2])};
    // tinyobjloader reads Kd 1e999 as inf (and 1e39 is inf in float).
    if (!std::isfinite(out.diffuse.r) || !std::isfinite(out.diffuse.g) || !std::isfinite(out.diffuse.b))
      throw InputError(source.file, source.lines.kd_line, "Kd",
                       "material '" + m.name + "': the colour is not finite (beyond the float range)");
    if (!m.diffuse_texname.empty()) {
      const std::string tex = (base / m.diffuse_texname).string();
      auto it = loaded.find(tex);
      if (it == loaded.end()) {
        try {
          it = loaded.emplace(tex, b.add_texture(Texture::load(tex))).first;
        } catch (const InputError& e) {
          throw InputError(source.file, source.lines.map_kd_line, "map_Kd", "material '" + m.name + "': " + e.what());
        }
      }
      out.texture = it->second;
      out.wrap = m.diffuse_texopt.clamp ? TextureWrap::Clamp : TextureWrap::Repeat;
    }
    texture_of_file.push_back(b.add_material(out));
  }
  const int default_material = b.add_material(Material{"(default)", {0.8f, 0.8f, 0.8f}, -1, TextureWrap::Repeat});

  const std::size_t nv = attrib.vertices.size() / 3, nuv = attrib.texcoords.size() / 2;
  for (std::size_t i = 0; i < attrib.vertices.size(); ++i)
    if (!std::isfinite(attrib.vertices[i]))
      throw InputError(path, 0, "v", "vertex " + std::to_string(i / 3 + 1) + " has a non-finite coordinate");
  for (std::size_t i = 0; i < attrib.texcoords.size(); ++i)
    if (!(std::fabs(attrib.texcoords[i]) <= 1e6))
      throw InputError(path, 0, "vt", "texture coordinate " + std::to_string(i / 2 + 1) + " is not finite or beyond +-1e6");

  // One mesh (Embree geometry) per material, each with only the vertices and
  // texture coordinates its triangles use.
  const int n_groups = static_cast<int>(mats.size()) + 1;
  struct Group {
    std::vector<double> positions;
    std::vector<float> uvs;
    std::vector<std::uint32_t> tris;
    std::vector<std::int32_t> uv_tris;
    bool has_uv = false;
  };
  std::vector<Group> groups(n_groups);
  std::vector<std::int32_t> vmap(nv, -1), tmap(nuv, -1);
  std::vector<int> last_group_v(nv, -1), last_group_t(nuv, -1);
  std::size_t face_no = 0;
  for (const auto& shape : shapes) {
    const auto& mesh = shape.mesh;
    std::size_t offset = 0;
    for (std::size_t f = 0; f < mesh.num_face_vertices.size(); ++f, ++face_no) {
      const int fv = mesh.num_face_vertices[f];
      if (fv != 3) {  // triangulation leaves only triangles; lines/points are skipped
        offset += fv;
        continue;
      }
      const int mid = f < mesh.material_ids.size() ? mesh.material_ids[f] : -1;
      const int gi = (mid >= 0 && mid < static_cast<int>(mats.size())) ? mid : n_groups - 1;
      Group& g = groups[gi];
      for (int k = 0; k < 3; ++k) {
        const tinyobj::index_t idx = mesh.indices[offset + k];
        if (idx.vertex_index < 0 || static_cast<std::size_t>(idx.vertex_index) >= nv)
          throw InputError(path, 0, "f", "face " + std::to_string(face_no + 1) + " of shape '" + shape.name +
                                             "' refers to a vertex that does not exist");
        if (idx.texcoord_index >= static_cast<int>(nuv))
          throw InputError(path, 0, "f", "face " + std::to_string(face_no + 1) + " of shape '" + shape.name +
                                             "' refers to a texture coordinate that does not exist");
        const std::size_t v = static_cast<std::size_t>(idx.vertex_index);
        if (last_group_v[v] != gi) {  // first use of this vertex in this group
          last_group_v[v] = gi;
          vmap[v] = static_cast<std::int32_t>(g.positions.size() / 3);
          const Eigen::Vector3d p = convert_axes(attrib.vertices[3 * v], attrib.vertices[3 * v + 1],
                                                 attrib.vertices[3 * v + 2], options.axes);
          g.positions.insert(g.positions.end(), {p.x(), p.y(), p.z()});
        }
        g.tris.push_back(static_cast<std::uint32_t>(vmap[v]));
        std::int32_t t = -1;
        if (idx.texcoord_index >= 0) {
          const std::size_t ti = static_cast<std::size_t>(idx.texcoord_index);
          if (last_group_t[ti] != gi) {
            last_group_t[ti] = gi;
            tmap[ti] = static_cast<std::int32_t>(g.uvs.size() / 2);
            g.uvs.push_back(static_cast<float>(attrib.texcoords[2 * ti]));
            g.uvs.push_back(static_cast<float>(attrib.texcoords[2 * ti + 1]));
          }
          t = tmap[ti];
          g.has_uv = true;
        }
        g.uv_tris.push_back(t);
      }
      offset += 3;
    }
  }
  bool any_triangle = false;
  for (const Group& g : groups) any_triangle = any_triangle || !g.tris.empty();
  if (!any_triangle) throw InputError(path, 0, "f", "no faces: the scene has no triangles to render");
  for (int gi = 0; gi < n_groups; ++gi) {
    Group& g = groups[gi];
    if (g.tris.empty()) continue;
    const int material = gi < static_cast<int>(mats.size()) ? texture_of_file[gi] : default_material;
    if (!g.has_uv) g.uv_tris.clear();
    b.add_mesh(std::move(g.positions), std::move(g.uvs), std::move(g.tris), std::move(g.uv_tris), material);
  }
  Scene scene = std::move(b).build(options.filter);
  scene.warnings_ = std::move(scan.warnings);
  return scene;
}

}  // namespace beeview::render
