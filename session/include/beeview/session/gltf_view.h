// beeview session: glTF scenes (render/gltf.h) and their cameras, as
// `beeview render --gltf-camera NAME` and Python's gltf_camera= use them
// (docs/gltf.md): a perspective camera is a pinhole view with its yfov and
// aspect ratio, a CompoundRay compound-eye camera a bee view with its .eye
// eye placed by the camera's node, a "panoramic" camera a panoramic view.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "beeview/render/camera.h"
#include "beeview/render/compound_eye.h"
#include "beeview/render/gltf.h"
#include "beeview/session/messages.h"
#include "beeview/session/view_options.h"
#include "beeview/session/view_setup.h"

namespace beeview::session {

// Reads a glTF scene into `out` (scene, cameras, notes) and gives it the
// file's background shader: "simple_sky" becomes out.skydome unless a
// skydome is given or --no-skydome; other names are a note.
void load_gltf_scene(const ViewOptions& o, const render::SceneOptions& so, LoadedScene& out);

// What a glTF camera renders.
struct GltfView {
  enum class Kind { Pinhole, Panoramic, Bee };
  Kind kind = Kind::Pinhole;
  render::Pose pose;                // the camera node's world position and rotation
  render::PinholeCamera pinhole;    // Kind::Pinhole: vfov = yfov, height = width / aspect ratio
  render::PanoramicCamera panoramic;  // Kind::Panoramic: 360 x 180 degrees
  std::optional<render::CompoundEye> eye;  // Kind::Bee: the .eye eye, placed as CompoundRay places it
  std::vector<std::string> notes;   // a compound-projection beeview draws in its own layout, ...
};
const char* to_string(GltfView::Kind kind);

// The camera o.gltf_camera of the loaded glTF scene. width_px / height_px:
// the image size the user gave (0: not given; a pinhole's height then follows
// from the aspect ratio, which excludes height_px). Throws
// OptionError("--gltf-camera", ...) for a name not in the file (listing its
// cameras) or an orthographic camera, InputError(glTF file, 0,
// "cameras[i].extras.compound-structure", ...) for a .eye file that does not
// resolve, and InputError for a camera node whose transform a compound eye
// cannot follow (shear, mirror or non-uniform scale).
GltfView make_gltf_view(const ViewOptions& o, const LoadedScene& scene, int width_px, int height_px,
                        const MessageSink& messages = {});

}  // namespace beeview::session
