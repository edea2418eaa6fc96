// How far a bee view is from a reference view of the same eye: the error
// measures of `beeview bench accuracy` (docs/accuracy/).
//
// Per ommatidium the error is the root mean square of its three colour
// channels' differences, in 0-255 units; over a view (both eyes) the RMSE of
// those, their 99th percentile (nearest rank) and their maximum.
#pragma once

#include <vector>

#include "beeview/render/texture.h"

namespace beeview::render {

struct ViewError {
  double rmse_255 = 0;  // root mean square of the per-ommatidium errors
  double p99_255 = 0;   // 99th percentile (nearest rank) of the per-ommatidium errors
  double max_255 = 0;   // largest per-ommatidium error
};

// Per-ommatidium errors of `view` against `reference` (same length, same
// ommatidium order), 0-255 units. Throws std::invalid_argument on a length
// mismatch or an empty view; a NaN colour gives a NaN error (never hidden).
std::vector<double> ommatidium_errors_255(const std::vector<Rgb>& view, const std::vector<Rgb>& reference);

// The three summary measures of ommatidium_errors_255.
ViewError view_error(const std::vector<Rgb>& view, const std::vector<Rgb>& reference);

}  // namespace beeview::render
