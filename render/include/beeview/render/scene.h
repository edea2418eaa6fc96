// A scene for ray casting: triangle meshes with materials (diffuse colour or
// diffuse texture), in an Embree 3 BVH built once.
//
// Frames: world coordinates are the scene file's (metres, double precision),
// right-handed with +y up (other conventions are converted on load, see
// SceneOptions). The BVH holds float coordinates relative to a local origin
// near the scene's centre, so scenes at UTM-magnitude coordinates lose no
// precision; callers always speak world coordinates.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "beeview/render/buffer.h"
#include "beeview/render/texture.h"

namespace beeview::render {
namespace detail {
struct SkyLevel;      // one texture level as plain data (sky_packet.h)
class SceneKernels;   // what the ray kernels read (render/src/scene_kernels.h)
}

// How the scene file's axes map to beeview's right-handed, y-up world.
enum class AxisConvention {
  YUpRightHanded,  // OBJ and PLY default: taken as is
  ZUpRightHanded,  // (x, y, z) -> (x, z, -y)  (e.g. GIS / Blender z-up exports)
  YUpLeftHanded,   // (x, y, z) -> (x, y, -z)
};

struct SceneOptions {
  AxisConvention axes = AxisConvention::YUpRightHanded;
  TextureFilter filter = TextureFilter::Bilinear;  // for every textured material
};

struct Material {
  std::string name;
  Rgb diffuse{0.8f, 0.8f, 0.8f};  // Kd; used where there is no texture
  int texture = -1;               // index into Scene textures, -1 = none
  TextureWrap wrap = TextureWrap::Repeat;
};

// Builds a Scene from meshes given in world coordinates (already in beeview's
// frame). Used by the OBJ and PLY loaders, the demo-scene generator and tests.
class SceneBuilder {
 public:
  int add_texture(Texture texture);
  int add_material(Material material);
  // Positions (x, y, z per vertex, world metres) and optional uv pairs; each
  // triangle has 3 position indices and 3 uv indices (-1 = no uv).
  // vertex_rgb (optional): r, g, b in [0, 1] per position vertex, interpolated
  // over each triangle with its barycentrics where the material has no
  // texture (a texture, where there is one, is seen instead).
  // Throws std::invalid_argument on out-of-range indices or non-finite values.
  void add_mesh(std::vector<double> positions, std::vector<float> uvs, std::vector<std::uint32_t> triangles,
                std::vector<std::int32_t> uv_triangles, int material, std::vector<float> vertex_rgb = {});
  // A height-field patch traced as one Embree grid primitive (no index
  // buffer: about a third of a triangle mesh's memory), for terrain models.
  // `posts` holds x, y, z floats per post relative to the origin (which must
  // be set first with set_origin), plus one padding float; the patch is
  // width x height posts (2..32767 each), post (c, r) at index
  // start + r * stride + c. Each cell is two triangles, (c, r), (c+1, r),
  // (c, r+1) and (c+1, r+1), (c, r+1), (c+1, r) (Embree's split of a quad),
  // which is also how a triangle mesh filling the rest of a terrain should cut
  // its cells. uvs: empty, or u, v per post of the patch (row-major). A grid
  // is textured through a planar mapping only (the uv an affine function of
  // the position, see SceneKernels::uv_plane): add_grid returns false and
  // adds nothing when the uvs depart from their best affine fit by more than
  // tol_texels texels (of the larger side of the material's texture) at any
  // post. Throws std::invalid_argument for out-of-range sizes or indices.
  bool add_grid(std::shared_ptr<const std::vector<float>> posts, std::uint32_t start, std::uint32_t stride, int width,
                int height, int material, const std::vector<float>& uvs, double tol_texels);
  // Optionally fixes the local origin (world metres); default: the centre of
  // the bounding box rounded to whole metres.
  void set_origin(const Eigen::Vector3d& origin_m) { origin_ = origin_m; }
  // A loader's warning, handed on as the built Scene's warnings().
  void add_warning(std::string warning) { warnings_.push_back(std::move(warning)); }
  class Scene build(TextureFilter filter) &&;

 private:
  friend class Scene;
  struct MeshData {
    std::vector<double> positions;
    std::vector<float> uvs;
    std::vector<std::uint32_t> triangles;
    std::vector<std::int32_t> uv_triangles;
    int material;
    std::vector<float> vertex_rgb;
  };
  struct GridData {
    std::shared_ptr<const std::vector<float>> posts;
    std::uint32_t start, stride;
    int width, height, material;
    std::optional<std::array<float, 12>> uv_plane;
  };
  std::vector<Texture> textures_;
  std::vector<Material> materials_;
  std::vector<MeshData> meshes_;
  std::vector<GridData> grids_;
  std::optional<Eigen::Vector3d> origin_;
  std::vector<std::string> warnings_;
};

class Scene {
 public:
  // Loads a Wavefront OBJ (+ MTL, textures relative to the files) with
  // tinyobjloader. Relative mtllib names are read from the OBJ's folder,
  // absolute ones as they are; each must be a regular file of at most 256 MiB.
  // Throws InputError naming the file (and line/field where known).
  static Scene load_obj(const std::string& path, const SceneOptions& options = {});
  // Loads a Stanford PLY mesh (ASCII or binary; Assimp) with faces (polygons
  // triangulated), optional per-vertex colours (uchar 0-255 or float 0-1) and
  // texture coordinates (per vertex: texture_u/texture_v or s/t; per face:
  // a texcoord list) with the texture a "comment TextureFile NAME" header
  // line names, relative to the PLY's folder (docs/renderer.md, PLY scenes).
  // Coordinates in metres. Throws InputError naming the file (and line/field
  // where known): a malformed or truncated file, a face index out of range,
  // non-finite values, a missing texture, no faces.
  static Scene load_ply(const std::string& path, const SceneOptions& options = {});

  Scene(Scene&&) noexcept;
  Scene& operator=(Scene&&) noexcept;
  ~Scene();

  // Local origin (world metres): BVH coordinates are world - origin.
  const Eigen::Vector3d& origin() const;
  // Axis-aligned bounds in world metres; empty scene: min > max.
  Eigen::Vector3d bounds_min() const;
  Eigen::Vector3d bounds_max() const;
  std::size_t triangle_count() const;
  std::size_t vertex_count() const;
  std::size_t texture_bytes() const;
  // The loader's warnings ("file:line: ...", e.g. a usemtl naming no material),
  // at most 20, then "file: and N more warnings"; for the app to print.
  const std::vector<std::string>& warnings() const;

  // What a hit sees: a texture at (u, v), or (texture == nullptr) a plain
  // diffuse colour. Embree's geomID, primID and barycentrics bu, bv.
  struct Surface {
    const Texture* texture;
    TextureWrap wrap;
    float u, v;
    Rgb diffuse;
  };
  Surface surface(unsigned geom_id, unsigned prim_id, float bu, float bv) const {
    const Mesh& m = meshes_[geom_id];
    const Material& mat = materials_[m.material];
    const float w = 1.0f - bu - bv;
    if (mat.texture < 0 || m.uv_triangles.empty()) {
      if (m.vertex_rgb.empty()) return {nullptr, mat.wrap, 0, 0, mat.diffuse};
      const std::uint32_t* t = &m.vertex_index[3 * static_cast<std::size_t>(prim_id)];
      const float* a = &m.vertex_rgb[3 * static_cast<std::size_t>(t[0])];
      const float* b = &m.vertex_rgb[3 * static_cast<std::size_t>(t[1])];
      const float* c = &m.vertex_rgb[3 * static_cast<std::size_t>(t[2])];
      return {nullptr, mat.wrap, 0, 0,
              {w * a[0] + bu * b[0] + bv * c[0], w * a[1] + bu * b[1] + bv * c[1], w * a[2] + bu * b[2] + bv * c[2]}};
    }
    const std::int32_t* t = &m.uv_triangles[3 * static_cast<std::size_t>(prim_id)];
    if (t[0] < 0 || t[1] < 0 || t[2] < 0) return {nullptr, mat.wrap, 0, 0, mat.diffuse};
    const float* a = &m.uvs[2 * static_cast<std::size_t>(t[0])];
    const float* b = &m.uvs[2 * static_cast<std::size_t>(t[1])];
    const float* c = &m.uvs[2 * static_cast<std::size_t>(t[2])];
    return {&textures_[mat.texture], mat.wrap, w * a[0] + bu * b[0] + bv * c[0], w * a[1] + bu * b[1] + bv * c[1],
            mat.diffuse};
  }
  TextureFilter filter() const { return filter_; }
  // Changes the texture lookup of every textured material; Filtered builds
  // the textures' mip-maps (once; +1/3 texture memory).
  void set_filter(TextureFilter filter);

  // Colour of a hit: the texture at the interpolated uv, else the vertex
  // colours interpolated, else the material's diffuse colour. (Kd does not tint textures: photogrammetry textures carry
  // their own colour.)
  Rgb shade(unsigned geom_id, unsigned prim_id, float bu, float bv) const {
    const Surface s = surface(geom_id, prim_id, bu, bv);
    return s.texture ? s.texture->sample(s.u, s.v, filter_, s.wrap) : s.diffuse;
  }

  // Distance (metres) from position_m (world) along direction to the first
  // hit; empty when nothing is hit or the input is not finite / zero.
  std::optional<double> distance(const Eigen::Vector3d& position_m, const Eigen::Vector3d& direction) const;

  const std::vector<Material>& materials() const { return materials_; }
  const std::vector<Texture>& textures() const { return textures_; }

  struct Impl;  // the Embree device and BVH (render/src/scene_impl.h)

 private:
  friend class SceneBuilder;
  friend class detail::SceneKernels;
  struct Mesh {
    std::vector<float> uvs;                  // u, v pairs
    std::vector<std::int32_t> uv_triangles;  // 3 per triangle; empty = no uvs
    int material;
    bool full_uv = false;  // every triangle has 3 valid uv indices
    // With full_uv: per triangle u0, v0, u1 - u0, v1 - v0, u2 - u0, v2 - v0, so
    // that the packet kernel interpolates with one independent load per value.
    Buffer<float> triangle_uv;
    // With full_uv and a texture: per triangle log2(texels per metre) of level 0.
    std::vector<float> log2_density;
    // Planar mapping (full_uv, textured, every corner's uv an affine function of
    // its position to 1/256 texel: orthophotos on a terrain); see uv_plane().
    std::optional<std::array<float, 12>> uv_plane;
    // Per-vertex colours (r, g, b) and the triangles' vertex indices (owned
    // by Impl); empty / null without vertex colours.
    std::vector<float> vertex_rgb;
    const std::uint32_t* vertex_index = nullptr;
  };
  Scene(std::unique_ptr<Impl> impl, std::vector<Mesh> meshes, std::vector<Material> materials,
        std::vector<Texture> textures, TextureFilter filter);
  std::unique_ptr<Impl> impl_;
  std::vector<Mesh> meshes_;
  std::vector<Material> materials_;
  std::vector<Texture> textures_;
  TextureFilter filter_;
  // Per texture, its mip levels for the vector kernel (set by set_filter(Filtered)).
  std::vector<std::vector<detail::SkyLevel>> mip_views_;
  std::vector<std::string> warnings_;  // see warnings()
};

}  // namespace beeview::render
