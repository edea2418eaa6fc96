// libFuzzer harness: skydome JSON (render::load_skydome). Inputs may name the
// images "pano.png" and "sky.png", which exist in the scratch directory.
#include <cmath>

#include "beeview/render/skydome.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace beeview;
  fuzz::scratch_image("pano.png");
  fuzz::scratch_image("sky.png");
  const std::string path = fuzz::write_scratch("scene.skydome.json", fuzz::as_text(data, size));
  try {
    const render::Skydome dome = render::load_skydome(path, {0, 1, 0}, {0, 0, -1});
    // Every direction from a few origins (inside, outside, above) sees a colour in [0, 1].
    const Eigen::Vector3d origins[] = {{0, 0, 0}, {3, 1.5, -2}, {0, 1e4, 0}, {-1e5, 0, 2e5}};
    for (const Eigen::Vector3d& o : origins)
      for (int k = 0; k < 26; ++k) {
        const Eigen::Vector3d d(std::cos(k * 0.7) * std::sin(k * 0.45 + 0.1), std::cos(k * 0.45 + 0.1),
                                std::sin(k * 0.7) * std::sin(k * 0.45 + 0.1));
        const render::Rgb c = dome.colour(o, d);
        for (float v : {c.r, c.g, c.b}) {
          fuzz::require_finite(v, "skydome colour");
          if (v < 0 || v > 1) std::abort();
        }
      }
  } catch (const InputError& e) {
    fuzz::require_labelled(e, path);
  }
  return 0;
}
