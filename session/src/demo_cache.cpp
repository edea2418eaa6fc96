#include "beeview/session/demo_cache.h"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <cstdio>
#include <mutex>

#include "beeview/core/atomic_file.h"
#include "beeview/render/demo_scene.h"

namespace beeview::session {
namespace fs = std::filesystem;

std::string demo_scene_dir(long triangles) {
  std::string base;
  if (const char* c = std::getenv("BEEVIEW_CACHE_DIR"); c && *c) {
    base = c;
  } else if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) {
    base = std::string(x) + "/beeview";
  } else if (const char* h = std::getenv("HOME"); h && *h) {
    base = std::string(h) + "/.cache/beeview";
  } else {
    base = (fs::temp_directory_path() / "beeview-cache").string();
  }
  return base + "/demo-scene-v3-" + std::to_string(triangles);
}

std::string ensure_demo_scene(long triangles, const MessageSink& messages) {
  const std::string dir = demo_scene_dir(triangles);
  const std::string obj = dir + "/scene.obj";
  if (fs::exists(obj)) return obj;
  // One build per process (Python threads may ask at once); processes race
  // by renaming their finished folders into place (the first one wins).
  static std::mutex building;
  std::lock_guard<std::mutex> lock(building);
  if (fs::exists(obj)) return obj;
  if (messages) messages("generating the demo scene (" + std::to_string(triangles) + " triangles) in " + dir + " ...");
  const auto t0 = std::chrono::steady_clock::now();
  // Built in "<dir>.tmp-<host>-<pid>.<n>" and renamed into place; a build killed
  // half-way leaves that folder, which the next build removes.
  fs::create_directories(fs::path(dir).parent_path());
  remove_stale_temporaries(fs::path(dir).parent_path().string());
  const std::string tmp = temporary_path_for(dir);
  fs::remove_all(tmp);
  render::DemoSceneOptions opt;
  opt.triangles = triangles;
  try {
    render::write_demo_scene(tmp, opt);
    std::error_code ec;
    fs::rename(tmp, dir, ec);
    if (ec && !fs::exists(obj)) throw fs::filesystem_error("cannot move the demo scene into place", tmp, dir, ec);
    if (ec) fs::remove_all(tmp);  // another process finished first
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (messages) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "demo scene ready (%g s)", s);  // as an ostream prints a double
    messages(buf);
  }
  return obj;
}

}  // namespace beeview::session
