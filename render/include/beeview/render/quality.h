// The quality presets: named sampling patterns and sample counts for the
// acceptance function (sampler.h), one table for the command line, Python and
// the season planner. Their errors were measured by `beeview bench accuracy`
// on the demo world (docs/accuracy/accuracy.md).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "beeview/render/sampler.h"

namespace beeview::render {

struct QualityPreset {
  const char* name;            // "fast", "balanced", "accurate"
  SamplerKind sampler;
  int requested_samples;       // as requested (disk: n² traced, n = round(sqrt))
  double demo_rmse_255;        // the error docs/accuracy measured, RMSE on 0-255
  const char* note;            // "" or what the preset stands for
};

// Every preset, from the cheapest; "balanced" is the default.
const std::array<QualityPreset, 3>& quality_presets();
constexpr const char* kDefaultQuality = "balanced";

// The presets' names, cheapest first ("fast", "balanced", "accurate").
std::vector<std::string> quality_names();

// The preset of this name; throws InputError("", 0, field, ...) naming the
// valid ones if there is none.
const QualityPreset& quality_preset(const std::string& name, const std::string& field = "quality");

// "fast = disk 49 rays (RMSE ~1.1/255), balanced = ...": the presets in words,
// for help texts.
std::string describe_quality_presets();

}  // namespace beeview::render
