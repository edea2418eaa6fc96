// libFuzzer harness: the PLY scene loader (render::Scene::load_ply: our walk
// through the file's structure, then Assimp's PLY importer). The input is the
// PLY file, ASCII or binary; a texture may be named "tex.png" (it exists).
#include "beeview/render/scene.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace beeview;
  fuzz::scratch_image("tex.png");
  const std::string path = fuzz::write_scratch("scene.ply", fuzz::as_text(data, size));
  try {
    render::SceneOptions options;
    options.axes = static_cast<render::AxisConvention>(size % 3);
    fuzz::require_scene(render::Scene::load_ply(path, options));
  } catch (const InputError& e) {
    fuzz::require_labelled(e, path);  // every error names the PLY (texture errors too)
  }
  return 0;
}
