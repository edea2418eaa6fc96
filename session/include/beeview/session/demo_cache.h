// beeview session: the demo terrain, generated once per size and cached.
#pragma once

#include <string>

#include "beeview/session/messages.h"

namespace beeview::session {

// The cache folder of the demo scene with `triangles` triangles:
// $BEEVIEW_CACHE_DIR, else $XDG_CACHE_HOME/beeview, else ~/.cache/beeview,
// else the system's temporary folder; then demo-scene-vN-<triangles>.
std::string demo_scene_dir(long triangles);

// The demo scene's OBJ path, generated into demo_scene_dir on first use
// (seconds for the default size; `messages` hears when it starts and ends).
// Safe against other threads and processes building it at the same time.
std::string ensure_demo_scene(long triangles, const MessageSink& messages = {});

}  // namespace beeview::session
