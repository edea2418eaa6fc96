// The scratch image and the scene check of fuzz_util.h (linked only into
// harnesses that read images or scenes).
#include <map>

#include "beeview/render/image.h"
#include "beeview/render/scene.h"
#include "fuzz_util.h"

namespace beeview::fuzz {

const std::string& scratch_image(const std::string& name) {
  static std::map<std::string, std::string> written;
  auto it = written.find(name);
  if (it != written.end()) return it->second;
  render::Image img(8, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x)
      for (int c = 0; c < 3; ++c) img.at(x, y, c) = static_cast<float>((x + 2 * y + c) % 5) / 4.0f;
  const std::string path = scratch_dir() + "/" + name;
  render::write_image(img, path);
  return written.emplace(name, path).first->second;
}

void require_scene(const render::Scene& scene) {
  if (scene.triangle_count() == 0) std::abort();
  for (int k = 0; k < 3; ++k) {
    require_finite(scene.bounds_min()[k], "scene bounds");
    require_finite(scene.bounds_max()[k], "scene bounds");
    if (scene.bounds_min()[k] > scene.bounds_max()[k]) std::abort();
  }
}

}  // namespace beeview::fuzz
