#include "beeview/render/renderer.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "beeview/core/input_error.h"
#include "kernels.h"

namespace beeview::render {

namespace {
using kernels::Avx512Isa;
using kernels::EffectFlags;
using kernels::GenericIsa;

// True when this CPU runs the AVX-512 kernels (the check runs once).
bool use_avx512() {
#if BEEVIEW_HAVE_AVX512_KERNELS
  static const bool yes = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                          __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") &&
                          __builtin_cpu_supports("avx512cd");
  return yes;
#else
  return false;
#endif
}

// Calls f(K{}) with the kernels K (kernels::Kernels<GenericIsa> or
// kernels::Kernels<Avx512Isa>) of this CPU.
template <class F>
void with_kernels(Renderer::Kernels which, F&& f) {
#if BEEVIEW_HAVE_AVX512_KERNELS
  if (which == Renderer::Kernels::Auto && use_avx512()) return f(kernels::Kernels<Avx512Isa>{});
#endif
  (void)which;
  f(kernels::Kernels<GenericIsa>{});
}
// Receptor signals are computed for bee views only.
void refuse_receptors(const Effects& fx) {
  if (fx.receptors)
    throw InputError("", 0, "effects.receptors",
                     "receptor signals are computed for bee views (--camera bee) only, not for pinhole or panoramic images");
}

// The bee view's effect flags; checks the receptor maps against the scene.
EffectFlags eye_effect_flags(const Scene& scene, const Skydome* sky, const Effects& fx) {
  const bool filtered = scene.filter() == TextureFilter::Filtered;
  if (fx.receptors) {
    if (filtered)
      throw InputError("", 0, "effects.receptors",
                       "receptor signals are not computed with the filtered texture lookup yet: use --texture-filter "
                       "bilinear or nearest");
    if (fx.receptors->materials.size() != scene.materials().size())
      throw std::invalid_argument("Renderer: the receptor maps have " + std::to_string(fx.receptors->materials.size()) +
                                  " materials, the scene " + std::to_string(scene.materials().size()));
  }
  return EffectFlags{sky != nullptr, filtered, fx.sun.has_value(), fx.haze.has_value(), fx.receptors.has_value()};
}

}  // namespace

std::string Renderer::kernel_name() const {
  std::string name;
  with_kernels(kernels_, [&](auto k) { name = decltype(k)::kName; });
  return name;
}

void Renderer::set_effects(const Effects& effects) {
  validate(effects);
  effects_ = effects;
}

void Renderer::set_integration(Integration integration) {
  if (!(integration.depth_ratio > 1) || !std::isfinite(integration.depth_ratio))
    throw InputError("", 0, "integration.depth_ratio", "must be a finite number > 1");
  integration_ = std::move(integration);
}

Image Renderer::render(const PinholeCamera& camera, const Pose& pose) const {
  camera.validate();
  Image img(camera.width, camera.height);
  const Skydome* sky = effects_.skydome ? skydome_ : nullptr;
  const kernels::CameraJob job{scene_, *this, sky, pose, camera.width, camera.height,
                               [&](int x, int y) { return camera.direction(x, y); }, img};
  refuse_receptors(effects_);
  const EffectFlags fx{sky != nullptr, false, effects_.sun.has_value(), effects_.haze.has_value()};
  with_kernels(kernels_, [&](auto k) { decltype(k)::render(job, fx); });
  return img;
}

Image Renderer::render(const PanoramicCamera& camera, const Pose& pose) const {
  camera.validate();
  Image img(camera.width, camera.height());
  const Skydome* sky = effects_.skydome ? skydome_ : nullptr;
  const kernels::CameraJob job{scene_, *this, sky, pose, camera.width, camera.height(),
                               [&](int x, int y) { return camera.direction(x, y); }, img};
  refuse_receptors(effects_);
  const EffectFlags fx{sky != nullptr, false, effects_.sun.has_value(), effects_.haze.has_value()};
  with_kernels(kernels_, [&](auto k) { decltype(k)::render(job, fx); });
  return img;
}

std::vector<Rgb> Renderer::render(const CompoundEye& eye, const Sampler& sampler, const Pose& pose,
                                  EyeStats* stats) const {
  std::vector<Rgb> out(eye.size());
  EyeStats local;
  const Skydome* sky = effects_.skydome ? skydome_ : nullptr;
  const kernels::EyeJob job{scene_, *this, sky, eye, sampler, integration_, pose, out, local, nullptr};
  const EffectFlags fx = eye_effect_flags(scene_, sky, effects_);
  with_kernels(kernels_, [&](auto k) { decltype(k)::render(job, fx); });
  if (stats) *stats = local;
  return out;
}

Renderer::Rays Renderer::bee_rays(const CompoundEye& eye, const Sampler& sampler, const Pose& pose) const {
  // The rays exactly as render() traces them (probes and refinements included),
  // recorded by running the same kernel once, sequentially.
  Rays rays;
  std::vector<Rgb> out(eye.size());
  EyeStats local;
  const Skydome* sky = effects_.skydome ? skydome_ : nullptr;
  const kernels::EyeJob job{scene_, *this, sky, eye, sampler, integration_, pose, out, local, &rays};
  const EffectFlags fx = eye_effect_flags(scene_, sky, effects_);
  with_kernels(kernels_, [&](auto k) { decltype(k)::render(job, fx); });
  return rays;
}

std::size_t Renderer::trace_only(const Rays& rays) const {
  std::size_t hits = 0;
  with_kernels(kernels_, [&](auto k) { hits = decltype(k)::trace_only(scene_, rays); });
  return hits;
}

}  // namespace beeview::render
