#include "beeview/render/renderer.h"

#include "beeview/core/angles.h"

#include "beeview/core/input_error.h"
#include "cone_offsets.h"
#include "scene_kernels.h"
#include "sky_packet.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif
#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <xmmintrin.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

namespace beeview::render {

// The kernels, for any CPU ...
namespace generic {
namespace {
#define BEEVIEW_KERNELS_NAME "generic"
#define BEEVIEW_KERNELS_AVX512 0
#include "render_kernels.inc"
#undef BEEVIEW_KERNELS_AVX512
#undef BEEVIEW_KERNELS_NAME
}  // namespace
}  // namespace generic

// ... and for AVX-512 CPUs (x86-64-v4): the 16-lane loops become single
// instructions. Templates instantiated here from std, Eigen or TBB keep the
// target of their definitions (compiled for any CPU), so only this file's own
// functions carry AVX-512 code. GCC takes the target for a region of the file;
// clang takes it as an attribute on every function declared in the region
// (lambdas included), which has the same effect.
#if defined(__x86_64__) && defined(__GNUC__)
#define BEEVIEW_HAVE_AVX512_KERNELS 1
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f,avx512vl,avx512bw,avx512dq,avx512cd,avx2,fma,bmi,bmi2,lzcnt,popcnt,f16c,movbe"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("arch=x86-64-v4")
// GCC 12's AVX-512 headers trip -Wuninitialized on _mm512_undefined_* (a known
// false positive); -Wpsabi notes that lambdas return __m512 (internal, inlined).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wpsabi"
#endif
namespace avx512 {
namespace {
#define BEEVIEW_KERNELS_NAME "avx512"
#define BEEVIEW_KERNELS_AVX512 1
#include "avx512_packet.inc"
#include "render_kernels.inc"
#undef BEEVIEW_KERNELS_AVX512
#undef BEEVIEW_KERNELS_NAME
}  // namespace
}  // namespace avx512
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC diagnostic pop
#pragma GCC pop_options
#endif
#endif

namespace {
// True when this CPU runs the AVX-512 kernels (the check runs once).
bool use_avx512() {
#if defined(BEEVIEW_HAVE_AVX512_KERNELS)
  static const bool yes = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                          __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") &&
                          __builtin_cpu_supports("avx512cd");
  return yes;
#else
  return false;
#endif
}

// Calls f(K{}) with the kernel set K (generic::Kernels or avx512::Kernels)
// of this CPU.
template <class F>
void with_kernels(Renderer::Kernels which, F&& f) {
#if defined(BEEVIEW_HAVE_AVX512_KERNELS)
  if (which == Renderer::Kernels::Auto && use_avx512()) return f(avx512::Kernels{});
#endif
  (void)which;
  f(generic::Kernels{});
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
  with_kernels(kernels_, [&](auto k) {
    using K = decltype(k);
    const typename K::Camera job{scene_, *this, sky, pose, camera.width, camera.height,
                                 [&](int x, int y) { return camera.direction(x, y); }, img};
    K::dispatch(sky != nullptr, false, effects_.sun.has_value(), effects_.haze.has_value(), job);
  });
  return img;
}

Image Renderer::render(const PanoramicCamera& camera, const Pose& pose) const {
  camera.validate();
  Image img(camera.width, camera.height());
  const Skydome* sky = effects_.skydome ? skydome_ : nullptr;
  with_kernels(kernels_, [&](auto k) {
    using K = decltype(k);
    const typename K::Camera job{scene_, *this, sky, pose, camera.width, camera.height(),
                                 [&](int x, int y) { return camera.direction(x, y); }, img};
    K::dispatch(sky != nullptr, false, effects_.sun.has_value(), effects_.haze.has_value(), job);
  });
  return img;
}

std::vector<Rgb> Renderer::render(const CompoundEye& eye, const Sampler& sampler, const Pose& pose,
                                  EyeStats* stats) const {
  std::vector<Rgb> out(eye.size());
  EyeStats local;
  const Skydome* sky = effects_.skydome ? skydome_ : nullptr;
  with_kernels(kernels_, [&](auto k) {
    using K = decltype(k);
    const typename K::Eye job{scene_, *this, sky, eye, sampler, integration_, pose, out, local, nullptr};
    K::dispatch(sky != nullptr, scene_.filter() == TextureFilter::Filtered, effects_.sun.has_value(),
                effects_.haze.has_value(), job);
  });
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
  with_kernels(kernels_, [&](auto k) {
    using K = decltype(k);
    const typename K::Eye job{scene_, *this, sky, eye, sampler, integration_, pose, out, local, &rays};
    K::dispatch(sky != nullptr, scene_.filter() == TextureFilter::Filtered, effects_.sun.has_value(),
                effects_.haze.has_value(), job);
  });
  return rays;
}

std::size_t Renderer::trace_only(const Rays& rays) const {
  std::size_t hits = 0;
  with_kernels(kernels_, [&](auto k) { hits = decltype(k)::trace_only(scene_, rays); });
  return hits;
}

}  // namespace beeview::render
