// The demo scene cache: `beeview render` and `beeview bench render` without
// --scene build the demo scene once and reuse it.
#pragma once

#include <string>

namespace beeview::app {

// Folder of the cached demo scene: $BEEVIEW_CACHE_DIR, else
// $XDG_CACHE_HOME/beeview, else ~/.cache/beeview, plus a versioned name.
std::string demo_scene_dir(long triangles);

// Returns the OBJ path of the cached demo scene, generating it first if it is
// not there (into a temporary folder renamed into place, so an interrupted
// build never leaves a half scene). Progress goes to stderr.
std::string ensure_demo_scene(long triangles);

}  // namespace beeview::app
