// load_gltf: glTF 2.0 through tinygltf (the parser CompoundRay uses), turned
// into a Scene with SceneBuilder. tinygltf parses the JSON / GLB container,
// decodes data URIs and reads external buffers; hand-written here is only what
// it leaves to its user: the node hierarchy's world transforms, reading
// accessors (with the bounds checks tinygltf does not make), the materials,
// and CompoundRay's camera and scene extras (docs/gltf.md).
#include "beeview/core/angles.h"
#include "beeview/render/gltf.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <tuple>
#include <type_traits>

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "beeview/core/input_error.h"

namespace beeview::render {

namespace {

// One accessor component as a double: normalised integers map to [0, 1]
// (unsigned) or [-1, 1] (signed, the most negative value clamped), as the
// glTF 2.0 specification's accessor section says; others as they are.
template <class T>
double component(const unsigned char* p, bool normalized) {
  T x;
  std::memcpy(&x, p, sizeof x);
  if constexpr (std::is_integral_v<T>) {
    if (normalized) {
      const double v = x / static_cast<double>(std::numeric_limits<T>::max());
      return std::is_signed_v<T> ? std::max(v, -1.0) : v;
    }
  }
  return static_cast<double>(x);
}

using beeview::kPi;
// Larger buffers and images are refused (they would not fit the machine anyway).
constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{4} << 30;
// An accessor without a bufferView is all zeros; more elements than this is refused.
constexpr std::size_t kMaxZeroAccessor = std::size_t{1} << 24;
constexpr std::size_t kMaxWarnings = 20;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The image files' bytes, kept by the image callback and decoded only for
// the images a base-colour texture uses (after the cameras are known).
struct ImageStore {
  std::map<int, std::vector<std::uint8_t>> bytes;
};
bool keep_image_bytes(tinygltf::Image*, const int index, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void* user) {
  auto* store = static_cast<ImageStore*>(user);
  if (size > 0) store->bytes[index].assign(bytes, bytes + size);
  return true;
}

// File access for tinygltf: regular files only (a FIFO or /dev/zero would
// never end), of a bounded size; relative paths (tinygltf also tries the
// current folder) are refused, so that what is read never depends on where
// the program runs: the glTF's folder is given to tinygltf as an absolute path.
bool file_exists(const std::string& path, void*) {
  std::error_code ec;
  return std::filesystem::path(path).is_absolute() && std::filesystem::is_regular_file(path, ec);
}
std::string expand_path(const std::string& path, void*) { return path; }
bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    if (err) *err = "not a regular file";
    return false;
  }
  const std::uintmax_t n = std::filesystem::file_size(path, ec);
  if (ec || n > kMaxFileBytes) {
    if (err) *err = ec ? ec.message() : "larger than 4 GiB";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  out->resize(static_cast<std::size_t>(n));
  if (n > 0) in.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(n));
  if (!in) {
    if (err) *err = "read error";
    return false;
  }
  return true;
}
bool write_whole_file(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "not written";
  return false;
}

bool is_data_uri(const std::string& uri) { return uri.rfind("data:", 0) == 0; }

// The JSON of a .gltf or .glb file (for the error path only: tinygltf's
// messages about a missing buffer do not say which one).
nlohmann::json json_of(const std::vector<unsigned char>& file, bool binary) {
  std::string text;
  if (binary) {
    if (file.size() < 20) return nlohmann::json();
    std::uint32_t length = 0;
    std::memcpy(&length, file.data() + 12, 4);
    if (length > file.size() - 20) return nlohmann::json();
    text.assign(reinterpret_cast<const char*>(file.data()) + 20, length);
  } else {
    text.assign(file.begin(), file.end());
  }
  return nlohmann::json::parse(text, nullptr, false);
}

class Loader {
 public:
  Loader(const std::string& path, const SceneOptions& options) : path_(path), options_(options) {}

  GltfScene run() {
    if (options_.axes != AxisConvention::YUpRightHanded)
      throw InputError(path_, 0, "--axes", "glTF files are y-up and right-handed: give no other axis convention");
    parse();
    check_extensions();
    GltfScene out{build(), {}, {}, {}, {}};
    out.cameras = std::move(cameras_);
    out.background_shader = background_;
    out.declared_filter = declared_filter();
    out.notes = std::move(notes_);
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& field, const std::string& reason) const {
    throw InputError(path_, 0, field, reason);
  }
  void warn(const std::string& field, const std::string& text) {
    if (++warning_count_ <= kMaxWarnings) builder_.add_warning(path_ + ": " + field + ": " + text);
  }

  void parse() {
    std::error_code ec;
    if (!std::filesystem::exists(path_, ec)) fail("", "no such file");
    if (!std::filesystem::is_regular_file(path_, ec)) fail("", "not a regular file");
    std::vector<unsigned char> file;
    std::string read_err;
    if (!read_whole_file(&file, &read_err, path_, nullptr)) fail("", "cannot read: " + read_err);
    binary_ = file.size() >= 4 && std::memcmp(file.data(), "glTF", 4) == 0;
    base_dir_ = std::filesystem::absolute(path_, ec).parent_path().string();
    tinygltf::TinyGLTF gltf;
    gltf.SetImageLoader(keep_image_bytes, &images_);
    gltf.SetFsCallbacks({file_exists, expand_path, read_whole_file, write_whole_file, nullptr});
    gltf.SetPreserveImageChannels(true);
    std::string err, warn_text;
    const unsigned int checks = tinygltf::REQUIRE_VERSION;
    const bool ok =
        binary_ ? gltf.LoadBinaryFromMemory(&model_, &err, &warn_text, file.data(),
                                            static_cast<unsigned int>(std::min<std::size_t>(file.size(), UINT32_MAX)),
                                            base_dir_, checks)
                : gltf.LoadASCIIFromString(&model_, &err, &warn_text, reinterpret_cast<const char*>(file.data()),
                                           static_cast<unsigned int>(std::min<std::size_t>(file.size(), UINT32_MAX)),
                                           base_dir_, checks);
    if (ok) return;
    // A missing buffer file: name the buffer and its URI.
    if (err.find("File not found") != std::string::npos || err.find("File read error") != std::string::npos) {
      const nlohmann::json doc = json_of(file, binary_);
      if (doc.is_object() && doc.contains("buffers") && doc["buffers"].is_array()) {
        const auto& buffers = doc["buffers"];
        for (std::size_t i = 0; i < buffers.size(); ++i) {
          if (!buffers[i].is_object() || !buffers[i].contains("uri") || !buffers[i]["uri"].is_string()) continue;
          const std::string uri = buffers[i]["uri"];
          if (uri.empty() || is_data_uri(uri)) continue;
          const std::string resolved = (std::filesystem::path(base_dir_) / uri).string();
          if (!file_exists(resolved, nullptr))
            fail("buffers[" + std::to_string(i) + "]",
                 "cannot read buffer '" + uri + "': no such file next to the glTF file");
        }
      }
    }
    std::string first = err.substr(0, err.find('\n'));
    if (first.empty()) first = "not a glTF 2.0 file";
    fail("", "cannot read glTF: " + first);
  }

  void check_extensions() {
    static const std::set<std::string> kSupported = {
        "KHR_materials_unlit",    // base colour only: what beeview shades anyway
        "KHR_mesh_quantization",  // integer positions and uvs: read like any accessor
    };
    for (std::size_t k = 0; k < model_.extensionsRequired.size(); ++k) {
      const std::string& name = model_.extensionsRequired[k];
      if (kSupported.count(name)) continue;
      std::string why = "extension '" + name + "' is required by the file but not supported";
      if (name == "KHR_draco_mesh_compression" || name == "EXT_meshopt_compression")
        why += " (compressed meshes: write the file without mesh compression)";
      fail("extensionsRequired[" + std::to_string(k) + "]", why);
    }
  }

  // ---- accessors ----------------------------------------------------------

  static int component_bytes(int type) {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_BYTE:
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
      case TINYGLTF_COMPONENT_TYPE_SHORT:
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
      default: return 0;
    }
  }
  static int components_of(int type) {
    switch (type) {
      case TINYGLTF_TYPE_SCALAR: return 1;
      case TINYGLTF_TYPE_VEC2: return 2;
      case TINYGLTF_TYPE_VEC3: return 3;
      case TINYGLTF_TYPE_VEC4: return 4;
      default: return 0;
    }
  }

  // The accessor's values, count x components, as doubles; normalized
  // integers are mapped to [0, 1] / [-1, 1] (glTF 2.0 §3.11). `field` names
  // the use ("meshes[0].primitives[1].attributes.POSITION") in errors.
  std::vector<double> read_accessor(int index, const std::string& field, std::initializer_list<int> types,
                                    int* components, bool integers_only = false) const {
    if (index < 0 || index >= static_cast<int>(model_.accessors.size()))
      fail(field, "accessor " + std::to_string(index) + " does not exist (the file has " +
                      std::to_string(model_.accessors.size()) + ")");
    const tinygltf::Accessor& a = model_.accessors[index];
    const std::string where = "accessors[" + std::to_string(index) + "]";
    if (a.sparse.isSparse) fail(where, "sparse accessors are not supported (used by " + field + ")");
    if (std::find(types.begin(), types.end(), a.type) == types.end())
      fail(where, "has the wrong type for " + field);
    const int n = components_of(a.type), cb = component_bytes(a.componentType);
    if (cb == 0) fail(where, "unsupported componentType " + std::to_string(a.componentType));
    if (integers_only && a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) fail(where, "indices must be integers");
    *components = n;
    const std::size_t count = a.count, elem = static_cast<std::size_t>(n) * cb;
    if (a.bufferView < 0) {
      if (count > kMaxZeroAccessor) fail(where, "too many elements without a bufferView");
      return std::vector<double>(count * n, 0.0);
    }
    if (a.bufferView >= static_cast<int>(model_.bufferViews.size()))
      fail(where, "bufferView " + std::to_string(a.bufferView) + " does not exist");
    const tinygltf::BufferView& bv = model_.bufferViews[a.bufferView];
    const std::string bv_where = "bufferViews[" + std::to_string(a.bufferView) + "]";
    if (bv.buffer < 0 || bv.buffer >= static_cast<int>(model_.buffers.size()))
      fail(bv_where, "buffer " + std::to_string(bv.buffer) + " does not exist");
    const std::vector<unsigned char>& data = model_.buffers[bv.buffer].data;
    if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset)
      fail(bv_where, "out of range: bytes " + std::to_string(bv.byteOffset) + " + " + std::to_string(bv.byteLength) +
                         " of buffers[" + std::to_string(bv.buffer) + "], which has " + std::to_string(data.size()));
    const std::size_t stride = bv.byteStride ? bv.byteStride : elem;
    if (stride < elem) fail(bv_where, "byteStride smaller than an element of " + where);
    if (count > 0) {
      const std::size_t limit = bv.byteLength;
      const bool fits = a.byteOffset <= limit && elem <= limit - a.byteOffset &&
                        (count - 1) <= (limit - a.byteOffset - elem) / stride;
      if (!fits)
        fail(where, "out of range: " + std::to_string(count) + " elements from byte " + std::to_string(a.byteOffset) +
                        " do not fit " + bv_where + " (" + std::to_string(limit) + " bytes)");
    }
    const unsigned char* base = data.data() + bv.byteOffset + a.byteOffset;
    std::vector<double> out(count * n);
    for (std::size_t i = 0; i < count; ++i)
      for (int c = 0; c < n; ++c) {
        const unsigned char* p = base + i * stride + static_cast<std::size_t>(c) * cb;
        double v;
        switch (a.componentType) {
          case TINYGLTF_COMPONENT_TYPE_BYTE: v = component<std::int8_t>(p, a.normalized); break;
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: v = component<std::uint8_t>(p, a.normalized); break;
          case TINYGLTF_COMPONENT_TYPE_SHORT: v = component<std::int16_t>(p, a.normalized); break;
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: v = component<std::uint16_t>(p, a.normalized); break;
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: v = component<std::uint32_t>(p, false); break;  // never normalised
          default: v = component<float>(p, false);
        }
        out[i * n + c] = v;
      }
    return out;
  }

  // ---- nodes ----------------------------------------------------------------

  Eigen::Matrix4d local_transform(int index) const {
    const tinygltf::Node& n = model_.nodes[index];
    const std::string where = "nodes[" + std::to_string(index) + "]";
    auto finite = [&](const std::vector<double>& v, std::size_t size, const char* key) {
      if (v.empty()) return false;
      if (v.size() != size) fail(where + "." + key, "must have " + std::to_string(size) + " numbers");
      for (double x : v)
        if (!std::isfinite(x)) fail(where + "." + key, "not finite");
      return true;
    };
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    if (finite(n.matrix, 16, "matrix")) {
      for (int k = 0; k < 16; ++k) m(k % 4, k / 4) = n.matrix[k];  // column-major
      return m;
    }
    Eigen::Affine3d t = Eigen::Affine3d::Identity();
    if (finite(n.translation, 3, "translation")) t.translate(Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]));
    if (finite(n.rotation, 4, "rotation")) {
      Eigen::Quaterniond q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);  // glTF: x, y, z, w
      if (!(q.norm() > 1e-12)) fail(where + ".rotation", "zero quaternion");
      t.rotate(q.normalized());
    }
    if (finite(n.scale, 3, "scale")) t.scale(Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]));
    return t.matrix();
  }

  void walk_nodes() {
    std::vector<int> roots;
    int s = model_.defaultScene;
    if (s >= static_cast<int>(model_.scenes.size())) fail("scene", "scene " + std::to_string(s) + " does not exist");
    if (s < 0 && !model_.scenes.empty()) s = 0;
    if (s >= 0) {
      const tinygltf::Scene& sc = model_.scenes[s];
      roots = sc.nodes;
      if (sc.extras.IsObject() && sc.extras.Has("background-shader")) {
        const tinygltf::Value& v = sc.extras.Get("background-shader");
        if (v.IsString()) background_ = v.Get<std::string>();
        else notes_.push_back("scenes[" + std::to_string(s) + "].extras.background-shader is not a string: ignored");
      }
    } else {
      std::vector<bool> child(model_.nodes.size(), false);
      for (const auto& n : model_.nodes)
        for (int c : n.children)
          if (c >= 0 && c < static_cast<int>(child.size())) child[c] = true;
      for (std::size_t i = 0; i < child.size(); ++i)
        if (!child[i]) roots.push_back(static_cast<int>(i));
    }
    // Depth first with an explicit stack; a node has one parent (glTF 2.0 §3.5.3), so reaching one twice is an error.
    std::vector<bool> seen(model_.nodes.size(), false);
    std::vector<std::pair<int, Eigen::Matrix4d>> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, Eigen::Matrix4d::Identity());
    while (!stack.empty()) {
      auto [index, parent] = stack.back();
      stack.pop_back();
      if (index < 0 || index >= static_cast<int>(model_.nodes.size()))
        fail("nodes", "node " + std::to_string(index) + " does not exist (the file has " +
                          std::to_string(model_.nodes.size()) + ")");
      if (seen[index])
        fail("nodes[" + std::to_string(index) + "]", "reached twice: a node has one parent and the hierarchy no cycles");
      seen[index] = true;
      const Eigen::Matrix4d world = parent * local_transform(index);
      const tinygltf::Node& n = model_.nodes[index];
      if (n.mesh >= 0) add_mesh(n.mesh, index, world);
      if (n.camera >= 0) add_camera(n.camera, index, world);
      for (auto it = n.children.rbegin(); it != n.children.rend(); ++it) stack.emplace_back(*it, world);
    }
  }

  // ---- cameras --------------------------------------------------------------

  static bool extra_true(const tinygltf::Value& extras, const char* key) {
    if (!extras.IsObject() || !extras.Has(key)) return false;
    const tinygltf::Value& v = extras.Get(key);
    if (v.IsBool()) return v.Get<bool>();
    return v.IsString() && lower(v.Get<std::string>()) == "true";
  }
  static std::string extra_string(const tinygltf::Value& extras, const char* key) {
    if (!extras.IsObject() || !extras.Has(key)) return "";
    const tinygltf::Value& v = extras.Get(key);
    return v.IsString() ? v.Get<std::string>() : "";
  }

  void add_camera(int index, int node, const Eigen::Matrix4d& world) {
    if (index >= static_cast<int>(model_.cameras.size()))
      fail("nodes[" + std::to_string(node) + "].camera", "camera " + std::to_string(index) + " does not exist");
    const tinygltf::Camera& c = model_.cameras[index];
    const std::string where = "cameras[" + std::to_string(index) + "]";
    GltfCamera out;
    out.name = c.name;
    out.camera = index;
    out.node = node;
    out.position_m = world.block<3, 1>(0, 3);
    const Eigen::Matrix3d l = world.topLeftCorner<3, 3>();
    // A rotation times a uniform scale (no shear, no mirror): the scale is exact; otherwise the nearest rotation.
    const double s = std::cbrt(l.determinant());
    if (s > 0 && ((l.transpose() * l) / (s * s) - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-9) {
      out.scale_factor = s;
      out.rotation = l / s;
    } else {
      out.scale_factor = 0;
      Eigen::JacobiSVD<Eigen::Matrix3d> svd(l, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::Matrix3d u = svd.matrixU();
      if ((u * svd.matrixV().transpose()).determinant() < 0) u.col(2) *= -1;
      out.rotation = u * svd.matrixV().transpose();
    }
    if (!out.position_m.allFinite() || !out.rotation.allFinite())
      fail("nodes[" + std::to_string(node) + "]", "the camera's world transform is not finite");
    out.perspective = c.type != "orthographic";
    if (out.perspective) {
      out.yfov_rad = c.perspective.yfov;
      if (c.perspective.aspectRatio > 0 && std::isfinite(c.perspective.aspectRatio))
        out.aspect_ratio = c.perspective.aspectRatio;
    }
    out.compound_eye = extra_true(c.extras, "compound-eye");
    out.panoramic = extra_true(c.extras, "panoramic");
    out.compound_structure = extra_string(c.extras, "compound-structure");
    out.compound_projection = extra_string(c.extras, "compound-projection");
    if (!out.compound_structure.empty()) {
      const std::filesystem::path p(out.compound_structure);
      out.eye_path = (p.is_absolute() ? p : std::filesystem::path(path_).parent_path() / p).string();
    }
    if (!out.perspective && !out.panoramic && !out.compound_eye)
      notes_.push_back(where + " '" + c.name + "' is orthographic: beeview has no orthographic camera");
    cameras_.push_back(std::move(out));
  }

  // ---- materials and textures -----------------------------------------------

  struct PrimitiveMaterial {
    int material = -1;          // beeview material
    bool textured = false;
    int tex_coord = 0;          // TEXCOORD_n of the base-colour texture
    Eigen::Vector3d factor{1, 1, 1};
  };

  TextureWrap wrap_of(int sampler, const std::string& where) {
    if (sampler < 0) {
      magnification_.push_back(-1);  // no sampler: repeat, the implementation's filter (glTF 2.0 §5.26)
      return TextureWrap::Repeat;
    }
    if (sampler >= static_cast<int>(model_.samplers.size())) fail(where, "sampler " + std::to_string(sampler) + " does not exist");
    const tinygltf::Sampler& s = model_.samplers[sampler];
    auto one = [&](int mode, const char* axis) {
      if (mode == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return TextureWrap::Clamp;
      if (mode == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT && warned_mirror_.insert(sampler).second)
        warn("samplers[" + std::to_string(sampler) + "]." + axis,
             "MIRRORED_REPEAT is not supported: the texture repeats instead");
      return TextureWrap::Repeat;
    };
    const TextureWrap ws = one(s.wrapS, "wrapS"), wt = one(s.wrapT, "wrapT");
    if (ws != wt && warned_mixed_.insert(sampler).second)
      warn("samplers[" + std::to_string(sampler) + "]",
           "wrapS and wrapT differ: beeview has one wrap mode per texture, wrapS's is used for both");
    magnification_.push_back(s.magFilter);
    return ws;
  }

  int texture_of(int image, const Eigen::Vector3d& factor, const std::string& where) {
    const auto key = std::make_tuple(image, factor.x(), factor.y(), factor.z());
    if (auto it = textures_.find(key); it != textures_.end()) return it->second;
    if (image < 0 || image >= static_cast<int>(model_.images.size()))
      fail(where, "image " + std::to_string(image) + " does not exist");
    const tinygltf::Image& img = model_.images[image];
    const std::string img_where = "images[" + std::to_string(image) + "]";
    auto bytes = images_.bytes.find(image);
    if (bytes == images_.bytes.end()) {
      if (!img.uri.empty() && !is_data_uri(img.uri)) fail(img_where, "cannot read image '" + img.uri + "': no such file next to the glTF file");
      fail(img_where, "image has no data");
    }
    Texture decoded = [&] {
      try {
        return Texture::decode(bytes->second.data(), bytes->second.size(), path_);
      } catch (const InputError& e) {
        fail(img_where, (img.uri.empty() || is_data_uri(img.uri) ? "" : "'" + img.uri + "': ") + e.reason());
      }
    }();
    // baseColorFactor multiplied into the texels (glTF 2.0 §3.9.2: base colour = factor x texture);
    // exact for nearest and bilinear lookups (they are linear in the texels) up to 8-bit rounding.
    if (factor != Eigen::Vector3d(1, 1, 1)) {
      const int w = decoded.width(), h = decoded.height();
      std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3);
      for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
          const Rgb t = decoded.texel(i, j);
          const float c[3] = {t.r, t.g, t.b};
          for (int k = 0; k < 3; ++k)
            rgb[(static_cast<std::size_t>(j) * w + i) * 3 + k] =
                static_cast<std::uint8_t>(std::lround(std::clamp(c[k] * factor[k], 0.0, 1.0) * 255));
        }
      decoded = Texture(w, h, std::move(rgb));
    }
    const int t = builder_.add_texture(std::move(decoded));
    textures_[key] = t;
    return t;
  }

  PrimitiveMaterial material_of(int index, const std::string& prim_where) {
    PrimitiveMaterial out;
    if (index >= static_cast<int>(model_.materials.size()))
      fail(prim_where + ".material", "material " + std::to_string(index) + " does not exist");
    if (auto it = materials_.find(index); it != materials_.end()) return it->second;
    Material m;
    m.diffuse = {1, 1, 1};  // glTF's default material: base colour 1
    if (index >= 0) {
      const tinygltf::Material& g = model_.materials[index];
      const std::string where = "materials[" + std::to_string(index) + "]";
      m.name = g.name;
      const auto& f = g.pbrMetallicRoughness.baseColorFactor;
      if (f.size() >= 3) {
        for (int k = 0; k < 3; ++k)
          if (!(f[k] >= 0 && f[k] <= 1)) fail(where + ".pbrMetallicRoughness.baseColorFactor", "must be in [0, 1]");
        out.factor = {f[0], f[1], f[2]};
      }
      m.diffuse = {static_cast<float>(out.factor.x()), static_cast<float>(out.factor.y()), static_cast<float>(out.factor.z())};
      const tinygltf::TextureInfo& ti = g.pbrMetallicRoughness.baseColorTexture;
      if (ti.index >= 0) {
        const std::string tw = where + ".pbrMetallicRoughness.baseColorTexture";
        if (ti.index >= static_cast<int>(model_.textures.size()))
          fail(tw, "texture " + std::to_string(ti.index) + " does not exist");
        const tinygltf::Texture& tex = model_.textures[ti.index];
        if (tex.source < 0) {
          warn("textures[" + std::to_string(ti.index) + "]", "no image source: the base colour is used");
        } else {
          m.wrap = wrap_of(tex.sampler, "textures[" + std::to_string(ti.index) + "]");
          m.texture = texture_of(tex.source, out.factor, "textures[" + std::to_string(ti.index) + "]");
          out.textured = true;
          out.tex_coord = std::max(0, ti.texCoord);
        }
      }
    }
    out.material = builder_.add_material(m);
    materials_[index] = out;
    return out;
  }

  // ---- meshes ---------------------------------------------------------------

  void add_mesh(int index, int node, const Eigen::Matrix4d& world) {
    if (index >= static_cast<int>(model_.meshes.size()))
      fail("nodes[" + std::to_string(node) + "].mesh", "mesh " + std::to_string(index) + " does not exist");
    const tinygltf::Mesh& mesh = model_.meshes[index];
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      const tinygltf::Primitive& prim = mesh.primitives[p];
      const std::string where = "meshes[" + std::to_string(index) + "].primitives[" + std::to_string(p) + "]";
      const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        warn(where, "mode " + std::to_string(mode) + " (points or lines) skipped: only triangles are rendered");
        continue;
      }
      const auto pos_it = prim.attributes.find("POSITION");
      if (pos_it == prim.attributes.end()) fail(where, "no POSITION attribute");
      int n = 0;
      const std::vector<double> pos =
          read_accessor(pos_it->second, where + ".attributes.POSITION", {TINYGLTF_TYPE_VEC3}, &n);
      const std::size_t nv = pos.size() / 3;
      std::vector<std::uint32_t> order;  // vertex indices in drawing order
      if (prim.indices >= 0) {
        const std::vector<double> idx =
            read_accessor(prim.indices, where + ".indices", {TINYGLTF_TYPE_SCALAR}, &n, /*integers_only=*/true);
        order.reserve(idx.size());
        for (std::size_t k = 0; k < idx.size(); ++k) {
          if (idx[k] < 0 || idx[k] >= static_cast<double>(nv))
            fail(where + ".indices", "index " + std::to_string(static_cast<long long>(idx[k])) + " (element " +
                                         std::to_string(k) + ") is out of range: the primitive has " +
                                         std::to_string(nv) + " vertices");
          order.push_back(static_cast<std::uint32_t>(idx[k]));
        }
      } else {
        if (nv > std::numeric_limits<std::uint32_t>::max()) fail(where, "too many vertices");
        order.resize(nv);
        for (std::size_t k = 0; k < nv; ++k) order[k] = static_cast<std::uint32_t>(k);
      }
      std::vector<std::uint32_t> tris;
      if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (order.size() % 3 != 0) warn(where, std::to_string(order.size() % 3) + " vertices after the last whole triangle ignored");
        tris.assign(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(order.size() / 3 * 3));
      } else {
        for (std::size_t k = 2; k < order.size(); ++k) {
          if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            tris.insert(tris.end(), {order[k - 2], order[k - 1], order[k]});
          } else {
            tris.insert(tris.end(), {order[0], order[k - 1], order[k]});
          }
        }
      }
      if (tris.empty()) continue;
      std::vector<double> world_pos(pos.size());
      for (std::size_t v = 0; v < nv; ++v) {
        const Eigen::Vector4d q = world * Eigen::Vector4d(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2], 1.0);
        if (!q.head<3>().allFinite() || q.head<3>().cwiseAbs().maxCoeff() > 1e15)
          fail(where + ".attributes.POSITION", "vertex " + std::to_string(v) + " is not finite (or beyond 1e15 m) in the world frame");
        for (int c = 0; c < 3; ++c) world_pos[3 * v + c] = q[c];
      }
      const PrimitiveMaterial mat = material_of(prim.material, where);
      std::vector<float> uvs;
      std::vector<std::int32_t> uv_tris;
      if (mat.textured) {
        const std::string key = "TEXCOORD_" + std::to_string(mat.tex_coord);
        const auto uv_it = prim.attributes.find(key);
        if (uv_it == prim.attributes.end()) {
          warn(where, "textured material without " + key + ": the texture is not seen");
        } else {
          const std::vector<double> uv = read_accessor(uv_it->second, where + ".attributes." + key, {TINYGLTF_TYPE_VEC2}, &n);
          if (uv.size() / 2 != nv) fail(where + ".attributes." + key, "has " + std::to_string(uv.size() / 2) + " elements for " + std::to_string(nv) + " vertices");
          uvs.resize(uv.size());
          for (std::size_t k = 0; k < uv.size(); ++k) {
            if (!(std::fabs(uv[k]) <= 1e6)) fail(where + ".attributes." + key, "not finite or beyond +-1e6");
            // glTF's v runs down from the image's top row (glTF 2.0 §3.7.2.1); beeview's up from the bottom (texture.h).
            uvs[k] = static_cast<float>(k % 2 ? 1.0 - uv[k] : uv[k]);
          }
          uv_tris.assign(tris.begin(), tris.end());
        }
      }
      std::vector<float> rgb;
      if (const auto col_it = prim.attributes.find("COLOR_0"); col_it != prim.attributes.end()) {
        if (mat.textured) {
          warn(where, "COLOR_0 with a base-colour texture: beeview shows the texture without the vertex colours");
        } else {
          const std::vector<double> col =
              read_accessor(col_it->second, where + ".attributes.COLOR_0", {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4}, &n);
          if (col.size() / n != nv) fail(where + ".attributes.COLOR_0", "has " + std::to_string(col.size() / n) + " elements for " + std::to_string(nv) + " vertices");
          rgb.resize(nv * 3);
          for (std::size_t v = 0; v < nv; ++v)
            for (int c = 0; c < 3; ++c) {
              const double x = col[v * n + c];
              if (!std::isfinite(x)) fail(where + ".attributes.COLOR_0", "not finite");
              rgb[3 * v + c] = static_cast<float>(std::clamp(x, 0.0, 1.0) * mat.factor[c]);  // base colour = factor x COLOR_0
            }
        }
      }
      builder_.add_mesh(std::move(world_pos), std::move(uvs), std::move(tris), std::move(uv_tris), mat.material,
                        std::move(rgb));
      triangles_ += 1;
    }
  }

  std::optional<TextureFilter> declared_filter() {
    if (magnification_.empty()) return std::nullopt;
    const bool all_nearest = std::all_of(magnification_.begin(), magnification_.end(),
                                         [](int f) { return f == TINYGLTF_TEXTURE_FILTER_NEAREST; });
    const bool any_nearest = std::any_of(magnification_.begin(), magnification_.end(),
                                         [](int f) { return f == TINYGLTF_TEXTURE_FILTER_NEAREST; });
    if (all_nearest) return TextureFilter::Nearest;
    if (!any_nearest) return TextureFilter::Bilinear;
    notes_.push_back("the samplers ask for nearest and linear magnification: beeview has one texture lookup per "
                     "scene, bilinear is used (--texture-filter sets it)");
    return std::nullopt;
  }

  Scene build() {
    walk_nodes();
    if (triangles_ == 0) fail("meshes", "the scene has no triangles");
    if (warning_count_ > kMaxWarnings)
      builder_.add_warning(path_ + ": and " + std::to_string(warning_count_ - kMaxWarnings) + " more warnings");
    try {
      return std::move(builder_).build(options_.filter);
    } catch (const std::invalid_argument& e) {
      fail("", e.what());  // checked above; a last guard
    }
  }

  std::string path_;
  SceneOptions options_;
  tinygltf::Model model_;
  ImageStore images_;
  bool binary_ = false;
  std::string base_dir_;
  SceneBuilder builder_;
  std::size_t warning_count_ = 0;
  std::size_t triangles_ = 0;  // primitives with triangles added
  std::vector<GltfCamera> cameras_;
  std::string background_;
  std::vector<std::string> notes_;
  std::map<int, PrimitiveMaterial> materials_;
  std::map<std::tuple<int, double, double, double>, int> textures_;
  std::set<int> warned_mirror_, warned_mixed_;
  std::vector<int> magnification_;
};

}  // namespace

GltfScene load_gltf(const std::string& path, const SceneOptions& options) { return Loader(path, options).run(); }

bool is_gltf_path(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  return ext == ".gltf" || ext == ".glb";
}

std::vector<eye::EyeFileOmmatidium> compoundray_eye_records(const std::vector<eye::EyeFileOmmatidium>& records,
                                                            double scale_factor) {
  std::vector<eye::EyeFileOmmatidium> out = records;
  for (auto& r : out) {
    r.position_mm = {scale_factor * r.position_mm[0], scale_factor * r.position_mm[1], -scale_factor * r.position_mm[2]};
    r.direction = {r.direction[0], r.direction[1], -r.direction[2]};
    r.focal_offset_mm *= scale_factor;
  }
  return out;
}

Rgb simple_sky_colour(const Eigen::Vector3d& direction) {
  const double y = direction.y() / direction.norm();
  const double mix = std::clamp(2 * std::asin(std::clamp(y, -1.0, 1.0)) / kPi, 0.0, 1.0);
  const double lower[3] = {143 / 255.0 * 0.8, 179 / 255.0 * 0.8, 203 / 255.0 * 0.8};
  const double upper[3] = {1 / 255.0, 31 / 255.0, 117 / 255.0};
  float c[3];
  for (int k = 0; k < 3; ++k) c[k] = static_cast<float>(lower[k] * (1 - mix) + upper[k] * mix);
  return {c[0], c[1], c[2]};
}

Skydome simple_sky_skydome() {
  // An equirectangular sky image (row 0 = zenith) of the formula at each row's
  // centre: the bilinear lookup is linear in elevation, as the formula is above
  // the horizon, so the only errors are the 8-bit texels (<= 0.5/255) and the
  // rows on either side of the horizon's kink (<= 0.45/(2 x 1024)).
  constexpr int kRows = 1024, kColumns = 2;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(kRows) * kColumns * 3);
  for (int j = 0; j < kRows; ++j) {
    const double elevation = (0.5 - (j + 0.5) / kRows) * kPi;
    const Rgb c = simple_sky_colour(Eigen::Vector3d(std::cos(elevation), std::sin(elevation), 0));
    for (int i = 0; i < kColumns; ++i) {
      std::uint8_t* p = &rgb[(static_cast<std::size_t>(j) * kColumns + i) * 3];
      p[0] = static_cast<std::uint8_t>(std::lround(c.r * 255));
      p[1] = static_cast<std::uint8_t>(std::lround(c.g * 255));
      p[2] = static_cast<std::uint8_t>(std::lround(c.b * 255));
    }
  }
  return Skydome::sky_only(Texture(kColumns, kRows, std::move(rgb)), simple_sky_colour(Eigen::Vector3d(1, 0, 0)),
                           Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ());
}

}  // namespace beeview::render
