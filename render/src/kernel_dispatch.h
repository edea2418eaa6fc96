// Kernels<Isa> (kernels.h): the run-time effect set resolved into the
// specialised kernel, the one place where it becomes one. Included by the
// translation unit of each instruction set, which instantiates
// Kernels<Isa> (render_kernels_generic.cpp, render_kernels_avx512.cpp).
#pragma once

#include <stdexcept>
#include <string>

#include "camera_kernel.h"
#include "eye_kernel.h"
#include "kernel_deps.h"
#include "packet_kernel.h"

namespace beeview::render::kernels {

// Calls f(EffectSet<...>{}) for the effect set whose bits (sky 1, filtered
// 2, sun 4, haze 8, receptors 16) are `key`; K is the first key tried.
// Receptors with the filtered lookup are not compiled (Renderer refuses
// them): each kernel set costs compile time, and the combination has no user yet.
template <int K, class F>
void with_effect_set(int key, F& f) {
  constexpr bool kCompiled = !((K & 2) && (K & 16));
  if constexpr (kCompiled) {
    if (key == K) return f(EffectSet<(K & 1) != 0, (K & 2) != 0, (K & 4) != 0, (K & 8) != 0, (K & 16) != 0>{});
  }
  if constexpr (K + 1 < 32)
    with_effect_set<K + 1>(key, f);
  else
    throw std::logic_error("render kernels: no kernel compiled for effect set " + std::to_string(key));
}

inline int effect_key(const EffectFlags& fx) {
  return (fx.sky ? 1 : 0) | (fx.filtered ? 2 : 0) | (fx.sun ? 4 : 0) | (fx.haze ? 8 : 0) | (fx.receptors ? 16 : 0);
}

template <class Isa>
void Kernels<Isa>::render(const EyeJob& job, EffectFlags fx) {
  auto run = [&](auto set) { EyeKernel<Isa, decltype(set)>(job).run(); };
  with_effect_set<0>(effect_key(fx), run);
}

template <class Isa>
void Kernels<Isa>::render(const CameraJob& job, EffectFlags fx) {
  auto run = [&](auto set) {
    if constexpr (!decltype(set)::kFiltered && !decltype(set)::kReceptors) CameraKernel<Isa, decltype(set)>(job).run();
  };
  with_effect_set<0>((fx.sky ? 1 : 0) | (fx.sun ? 4 : 0) | (fx.haze ? 8 : 0), run);
}

template <class Isa>
std::size_t Kernels<Isa>::trace_only(const Scene& scene, const Renderer::Rays& rays) {
  return trace_rays<Isa>(scene, rays);
}

}  // namespace beeview::render::kernels
