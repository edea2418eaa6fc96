// libFuzzer harness: the glTF scene loader (render::load_gltf, the wrapper
// around tinygltf). The input is a .gltf file (JSON) if it starts with '{',
// else a .glb; it may name "tex.png" (it exists) and "data.bin" (written as
// the input's last 64 bytes). Cameras, their CompoundRay eye records and the
// scene must be finite; anything else is an InputError naming the file.
#include <cmath>

#include "beeview/eyemodel/eye_file.h"
#include "beeview/render/gltf.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace beeview;
  fuzz::scratch_image("tex.png");
  const std::string text = fuzz::as_text(data, size);
  fuzz::write_scratch("data.bin", text.substr(text.size() > 64 ? text.size() - 64 : 0));
  const bool json = !text.empty() && text[0] == '{';
  const std::string path = fuzz::write_scratch(json ? "scene.gltf" : "scene.glb", text);
  try {
    const render::GltfScene g = render::load_gltf(path);
    if (g.scene.triangle_count() == 0) std::abort();  // an empty scene is an error
    for (int k = 0; k < 3; ++k) {
      fuzz::require_finite(g.scene.bounds_min()[k], "scene bounds");
      fuzz::require_finite(g.scene.bounds_max()[k], "scene bounds");
    }
    for (const render::GltfCamera& c : g.cameras) {
      for (int k = 0; k < 3; ++k) fuzz::require_finite(c.position_m[k], "camera position");
      for (int k = 0; k < 9; ++k) fuzz::require_finite(c.rotation.data()[k], "camera rotation");
      fuzz::require_finite(c.scale_factor, "camera scale");
      if (c.scale_factor > 0) {
        const eye::EyeFileOmmatidium r{{0.001, 0.002, 0.003}, {0, 0, 1}, 0.05, 0.001, 1};
        for (const auto& p : render::compoundray_eye_records({r}, c.scale_factor))
          for (int k = 0; k < 3; ++k) fuzz::require_finite(p.position_mm[k], "eye record");
      }
    }
  } catch (const InputError& e) {
    fuzz::require_labelled(e, path);
  }
  return 0;
}
