// libFuzzer harness: the OBJ/MTL scene loader (render::Scene::load_obj, the
// wrapper around tinyobjloader). The input is an OBJ file, optionally followed
// by a line "%%MTL%%" and the MTL file it may load as "scene.mtl"; textures
// may be named "tex.png" (it exists).
#include "beeview/render/scene.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace beeview;
  fuzz::scratch_image("tex.png");
  const std::string text = fuzz::as_text(data, size);
  const std::string separator = "%%MTL%%\n";
  const std::size_t cut = text.find(separator);
  const std::string obj = cut == std::string::npos ? text : text.substr(0, cut);
  const std::string mtl = cut == std::string::npos ? "" : text.substr(cut + separator.size());
  fuzz::write_scratch("scene.mtl", mtl);
  const std::string path = fuzz::write_scratch("scene.obj", obj);
  try {
    render::SceneOptions options;
    options.axes = static_cast<render::AxisConvention>(size % 3);
    fuzz::require_scene(render::Scene::load_obj(path, options));
  } catch (const InputError& e) {
    // Errors name the OBJ, an MTL or a texture it refers to.
    if (e.reason().empty() || e.file().empty()) {
      std::fprintf(stderr, "fuzz: error without a proper location: '%s'\n", e.what());
      std::abort();
    }
  }
  return 0;
}
