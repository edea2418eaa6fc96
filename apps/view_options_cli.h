// The command line's bindings of the view options (session/view_options.h):
// what `beeview render`, `bench`, `flight` and `season` accept.
#pragma once

#include <CLI/CLI.hpp>

#include "beeview/session/view_options.h"

namespace beeview::app {

// Which of the view options a command offers. Commands whose poses come from
// elsewhere (a flight's track) leave the pose group out, so that passing
// --position or --heading there is an error rather than silently ignored.
struct ViewOptionSet {
  bool pose = true;  // --position, --at-lla/-utm/-radar, --heading, --direction, --up, --look-at,
                     // --height-above-ground, --eye-offset
  bool sampling = true;         // --quality, --samples, --sampler
  bool texture_filter = true;   // --texture-filter
  bool effects = true;          // --effects, --no-effects, --sun, --sun-ambient, --no-shadows, --haze
  bool acceptance_rule = true;  // --acceptance-rule
  bool eye_layout = true;       // --eye-layout (commands that paint the bee image)
  bool gltf_camera = false;     // --gltf-camera (commands that render one view: render)
  bool receptors = false;       // --spectra, --illuminant, --adapt-to (commands with --channels receptors: render)
  bool sun_time = false;        // --time (one view at one moment: render, bench)
};
// Registers the view options of `set` on cmd, bound to o's fields.
void add_view_options(CLI::App* cmd, session::ViewOptions& o, ViewOptionSet set = {});

}  // namespace beeview::app
