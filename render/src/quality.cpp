#include "beeview/render/quality.h"

#include <cstdio>

#include "beeview/core/input_error.h"

namespace beeview::render {

const std::array<QualityPreset, 3>& quality_presets() {
  static const std::array<QualityPreset, 3> presets{{
      {"fast", SamplerKind::Disk, 49, 1.1, ""},
      {"balanced", SamplerKind::Disk, 462, 0.22, "the thesis' 462"},
      {"accurate", SamplerKind::Disk, 1024, 0.12, ""},
  }};
  return presets;
}

std::vector<std::string> quality_names() {
  std::vector<std::string> names;
  for (const QualityPreset& p : quality_presets()) names.emplace_back(p.name);
  return names;
}

const QualityPreset& quality_preset(const std::string& name, const std::string& field) {
  std::string names;
  for (const QualityPreset& p : quality_presets()) {
    if (name == p.name) return p;
    names += std::string(names.empty() ? "" : ", ") + p.name;
  }
  throw InputError("", 0, field, "must be one of " + names + ", not '" + name + "'");
}

std::string describe_quality_presets() {
  std::string out;
  bool first = true;
  for (const QualityPreset& p : quality_presets()) {
    const int traced = Sampler(p.sampler, p.requested_samples).sample_count();
    char claim[64];
    std::snprintf(claim, sizeof claim, "%.2g/255", p.demo_rmse_255);
    out += std::string(first ? "" : ", ") + p.name + " = " + to_string(p.sampler) + " " + std::to_string(traced);
    out += first ? std::string(" rays (RMSE ~") + claim + ")"
                 : std::string(" (~") + claim + (*p.note ? std::string(", ") + p.note : std::string()) + ")";
    first = false;
  }
  return out;
}

}  // namespace beeview::render
