#include "beeview/session/gltf_view.h"

#include <cmath>
#include <filesystem>

#include "beeview/core/input_error.h"
#include "beeview/eyemodel/eye_file.h"

namespace beeview::session {

namespace {
constexpr double kRadToDeg = 57.295779513082320876798;
}  // namespace

void load_gltf_scene(const ViewOptions& o, const render::SceneOptions& so, LoadedScene& out) {
  render::GltfScene g = render::load_gltf(out.path, so);
  out.scene = std::make_unique<render::Scene>(std::move(g.scene));
  out.gltf_cameras = std::move(g.cameras);
  out.gltf = true;
  for (std::string& n : g.notes) out.notes.push_back(std::move(n));
  if (g.declared_filter && !o.texture_filter) out.scene->set_filter(*g.declared_filter);
  if (g.background_shader.empty()) return;
  if (g.background_shader != "simple_sky") {
    out.notes.push_back("background-shader '" + g.background_shader + "' of " + out.path +
                        " is not one beeview has (simple_sky): rays that miss see the background colour");
    return;
  }
  if (out.skydome) {
    out.notes.push_back("the skydome replaces " + out.path + "'s background-shader simple_sky");
  } else if (o.no_skydome) {
    out.notes.push_back("--no-skydome: rays that miss see the background colour, not the file's simple_sky");
  } else {
    out.skydome = std::make_unique<render::Skydome>(render::simple_sky_skydome());
    out.effects.skydome = true;
  }
}

const char* to_string(GltfView::Kind kind) {
  return kind == GltfView::Kind::Bee ? "bee" : kind == GltfView::Kind::Panoramic ? "panoramic" : "pinhole";
}

GltfView make_gltf_view(const ViewOptions& o, const LoadedScene& scene, int width_px, int height_px,
                        const MessageSink& messages) {
  const std::string& name = *o.gltf_camera;
  const render::GltfCamera* cam = nullptr;
  std::string names;
  for (const render::GltfCamera& c : scene.gltf_cameras) {
    if (c.name == name && !cam) cam = &c;
    names += (names.empty() ? "" : ", ") + c.name;
  }
  if (!cam)
    throw OptionError("--gltf-camera", "'" + name + "' is not in " + scene.path + "; the file's cameras: " +
                                           (names.empty() ? "none" : names));
  const std::string where = "cameras[" + std::to_string(cam->camera) + "]";
  GltfView v;
  v.pose.set_position(cam->position_m);
  v.pose.set_rotation(cam->rotation);
  // CompoundRay's order: panoramic before compound-eye (libEyeRenderer3/MulticamScene.cpp).
  if (cam->panoramic) {
    v.kind = GltfView::Kind::Panoramic;
    if (width_px > 0) v.panoramic.width = width_px;
    if (height_px > 0) throw OptionError("--height", "a panorama's height follows from --width (camera '" + name + "')");
    return v;
  }
  if (cam->compound_eye) {
    v.kind = GltfView::Kind::Bee;
    if (cam->eye_path.empty())
      throw InputError(scene.path, 0, where + ".extras.compound-structure",
                       "camera '" + name + "' is a compound eye without a .eye file");
    std::error_code ec;
    if (!std::filesystem::is_regular_file(cam->eye_path, ec))
      throw InputError(scene.path, 0, where + ".extras.compound-structure",
                       "no such .eye file '" + cam->compound_structure + "' (looked for " + cam->eye_path + ")");
    if (!(cam->scale_factor > 0))
      throw InputError(scene.path, 0, "nodes[" + std::to_string(cam->node) + "]",
                       "camera '" + name + "': a compound eye follows rotations, translations and uniform scales of "
                       "its node, not shear, mirroring or non-uniform scale");
    const auto records = render::compoundray_eye_records(eye::load_eye_file(cam->eye_path), cam->scale_factor);
    // glTF lengths are metres: 1 m per (scaled) file unit.
    v.eye.emplace(make_eye(o, messages, render::CompoundEye::from_eye_file(records, 1.0, cam->eye_path), cam->eye_path));
    const std::string& p = cam->compound_projection;
    v.notes.push_back("compound-projection '" + (p.empty() ? std::string("none") : p) +
                      "': beeview draws the eye in its own panels layout (docs/gltf.md)");
    return v;
  }
  if (!cam->perspective)
    throw OptionError("--gltf-camera", "'" + name + "' is an orthographic camera: beeview has none");
  if (!(cam->yfov_rad > 0 && cam->yfov_rad < 3.14159265358979))
    throw InputError(scene.path, 0, where + ".perspective.yfov", "must be in (0, pi) radians");
  v.kind = GltfView::Kind::Pinhole;
  v.pinhole.vfov_deg = cam->yfov_rad * kRadToDeg;
  v.pinhole.hfov_deg = 0;
  if (width_px > 0) v.pinhole.width = width_px;
  if (cam->aspect_ratio) {
    if (height_px > 0)
      throw OptionError("--height", "camera '" + name + "' has an aspect ratio: the height is --width / " +
                                        format_number(*cam->aspect_ratio));
    v.pinhole.height = std::max(1, static_cast<int>(std::lround(v.pinhole.width / *cam->aspect_ratio)));
  } else if (height_px > 0) {
    v.pinhole.height = height_px;
  }
  v.pinhole.validate();
  return v;
}

}  // namespace beeview::session
