#include "image_plugin.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace beeview::render::detail {
namespace {

constexpr const char* kPluginFile = "libbeeview_oiio.so";

// Where to look, in the order of image_plugin.h.
std::vector<std::string> candidates() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("BEEVIEW_OIIO_PLUGIN"); env && *env) out.emplace_back(env);
  // The file that holds this code: the program (/proc/self/exe; dladdr gives
  // only its argv[0]), or the shared object it is in (the Python module).
  std::error_code ec;
  std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) self.clear();
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&candidates), &info) && info.dli_fname && info.dli_fname[0] == '/')
    self = info.dli_fname;
  if (!self.empty()) {
    self = std::filesystem::weakly_canonical(self, ec);
    if (!ec) {
      out.push_back((self.parent_path() / kPluginFile).string());
      out.push_back((self.parent_path().parent_path() / "lib" / "beeview" / kPluginFile).string());
    }
  }
#if defined(BEEVIEW_OIIO_PLUGIN_BUILD_PATH)
  out.emplace_back(BEEVIEW_OIIO_PLUGIN_BUILD_PATH);
#endif
  return out;
}

struct Loaded {
  const ImagePlugin* plugin = nullptr;
  std::string error;  // why not, with every place looked in
};

Loaded load() {
  Loaded result;
  std::string tried;
  for (const std::string& path : candidates()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      tried += "\n  " + path + ": not found";
      continue;
    }
    // RTLD_LOCAL: OpenImageIO's 261 libraries stay out of the global scope.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = dlerror();
      tried += "\n  " + path + ": " + (why ? why : "dlopen failed");
      continue;
    }
    auto entry = reinterpret_cast<ImagePluginEntry>(dlsym(handle, kImagePluginEntry));
    const ImagePlugin* p = entry ? entry() : nullptr;
    if (!p || p->abi != kImagePluginAbi) {
      tried += "\n  " + path + ": not a beeview image plugin of this build";
      dlclose(handle);
      continue;
    }
    result.plugin = p;  // stays loaded until the process ends
    return result;
  }
  result.error = std::string("OpenImageIO's plugin ") + kPluginFile + " could not be loaded; looked in:" + tried;
  return result;
}

}  // namespace

const ImagePlugin& image_plugin(const std::string& needed_for) {
  static const Loaded loaded = load();
  if (!loaded.plugin) throw std::runtime_error(needed_for + ": needs " + loaded.error);
  return *loaded.plugin;
}

}  // namespace beeview::render::detail
