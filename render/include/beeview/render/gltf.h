// glTF 2.0 scenes (.gltf, .glb) read with tinygltf, with the cameras and the
// scene extras of CompoundRay (Millward et al. 2022), whose users describe
// scenes and compound-eye cameras in glTF. What is read, how a compound eye is
// placed and what is not supported: docs/gltf.md.
//
// Frames: glTF is y-up, metres, right-handed, as beeview's scene frame, so the
// file's frame IS the scene frame (no conversion). A glTF camera looks along
// its node's local -Z with +Y up, as beeview's camera frame (camera.h).
// Colours: glTF base-colour textures are sRGB-encoded; beeview keeps the stored
// values as they are (texture.h), as it does for OBJ textures.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "beeview/eyemodel/eye_file.h"
#include "beeview/render/scene.h"
#include "beeview/render/skydome.h"

namespace beeview::render {

// A camera of the file, placed by its node's world transform (the product of
// the node transforms from the scene's root down to the camera's node).
struct GltfCamera {
  std::string name;  // the camera's name ("" if it has none)
  int camera = -1;   // index in the file's cameras[]
  int node = -1;     // index of the node that places it in nodes[]
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();          // world
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();         // camera -> world (columns right, up, backward)
  // The node's world transform is rotation x scale_factor (+ translation)
  // when it has no shear and a uniform scale; 0 otherwise (then `rotation`
  // is the nearest rotation).
  double scale_factor = 1;
  bool perspective = true;        // type "perspective"; false: "orthographic"
  double yfov_rad = 0;            // perspective: vertical field of view, (0, pi)
  std::optional<double> aspect_ratio;  // perspective: width / height, > 0, if the file gives one
  // CompoundRay's camera extras ("true" as a string or a boolean).
  bool compound_eye = false;        // "compound-eye"
  bool panoramic = false;           // "panoramic"
  std::string compound_structure;   // "compound-structure": the .eye file as the glTF names it
  std::string compound_projection;  // "compound-projection" (CompoundRay's image layout)
  std::string eye_path;             // compound_structure resolved against the glTF's folder ("" if none)
};

struct GltfScene {
  Scene scene;
  std::vector<GltfCamera> cameras;  // in node order
  std::string background_shader;    // the scene's extras "background-shader" ("" if none)
  // Nearest when every base-colour texture's sampler asks for nearest
  // magnification, Bilinear when all ask for linear or nothing; empty if
  // there are no textures or they disagree (then a note says so).
  std::optional<TextureFilter> declared_filter;
  std::vector<std::string> notes;  // what the user should know (for the app to print)
};

// Reads a .gltf (JSON, with external or data-URI buffers and images) or .glb
// (binary, with its BIN chunk) file: the default scene (else the first, else
// every root node), node hierarchies with TRS or matrix transforms, every
// mesh primitive of mode TRIANGLES (strips and fans are made triangles;
// points and lines are skipped with a warning), indexed or not; base-colour
// textures with their samplers, baseColorFactor, COLOR_0 vertex colours; the
// cameras and CompoundRay's extras. options.axes must be YUpRightHanded (glTF
// has one frame); options.filter is the texture lookup. Throws InputError
// naming the file and the field as a JSON path ("meshes[2].primitives[0]") for
// bad or unsupported content: a required extension beeview does not support
// (KHR_draco_mesh_compression, EXT_meshopt_compression, ...), sparse accessors,
// missing buffers or images (naming the URI), accessors or indices out of range.
GltfScene load_gltf(const std::string& path, const SceneOptions& options = {});

// True for a file name ending in .gltf or .glb (any case).
bool is_gltf_path(const std::string& path);

// The records of a compound-eye camera's .eye file in beeview's camera frame,
// placed as CompoundRay places them (docs/gltf.md): CompoundRay takes a
// record's x, y, z along the camera node's transformed +X, +Y and -Z (its
// viewing direction), in the node's units; beeview's .eye frame has -z
// forward. So z changes sign, and positions and focal offsets are multiplied
// by the node's uniform scale_factor (> 0). Lengths stay in the glTF's
// metres: load them with a scale of 1 metre per unit.
std::vector<eye::EyeFileOmmatidium> compoundray_eye_records(const std::vector<eye::EyeFileOmmatidium>& records,
                                                            double scale_factor);

// CompoundRay's "simple_sky" background for a world direction (any length
// > 0; y up): lower = (143, 179, 203)/255 x 0.8 and upper = (1, 31, 117)/255
// mixed linearly with mix = clamp(2 asin(dir.y / |dir|) / pi, 0, 1).
Rgb simple_sky_colour(const Eigen::Vector3d& direction);
// A sky-only skydome (Skydome::sky_only) that gives simple_sky_colour within
// 1/255 on every miss (the scene's up is +y).
Skydome simple_sky_skydome();

}  // namespace beeview::render
