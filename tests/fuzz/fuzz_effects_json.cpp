// libFuzzer harness: a scene's effects JSON (render::load_effects). The
// parser reads a file, so each input is written to a private scratch file.
#include "beeview/render/effects.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace beeview;
  const std::string path = fuzz::write_scratch("scene.effects.json", fuzz::as_text(data, size));
  try {
    const render::EffectsDeclaration d = render::load_effects(path, {0, 1, 0}, {0, 0, -1});
    render::validate(d.effects);  // what loads is valid
    if (d.effects.sun) {
      const Eigen::Vector3d& s = d.effects.sun->direction;
      for (int k = 0; k < 3; ++k) fuzz::require_finite(s[k], "sun direction");
      if (std::abs(s.norm() - 1) > 1e-9) std::abort();
    }
    if (d.effects.haze) fuzz::require_finite(d.effects.haze->distance_m, "haze distance");
    (void)render::describe(d.effects);
  } catch (const InputError& e) {
    fuzz::require_labelled(e, path);
  }
  return 0;
}
