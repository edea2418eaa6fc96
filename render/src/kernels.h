// The render kernels as Renderer calls them (docs/renderer.md, "The kernels'
// source"): the jobs (a bee view, a camera image, rays traced only) and the
// instruction sets the kernels are compiled for. The kernels are class
// templates on an instruction-set tag (packet_kernel.h, eye_kernel.h,
// camera_kernel.h, kernel_dispatch.h), explicitly instantiated once per tag:
// render_kernels_generic.cpp for any CPU, render_kernels_avx512.cpp for
// x86-64-v4 CPUs. Renderer picks one at run time (renderer.cpp).
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "beeview/render/renderer.h"

// The AVX-512 kernels are built on x86-64 with GCC or clang.
#if defined(__x86_64__) && defined(__GNUC__)
#define BEEVIEW_HAVE_AVX512_KERNELS 1
#else
#define BEEVIEW_HAVE_AVX512_KERNELS 0
#endif

// Kernel steps with a name of their own and one caller: forced inline, so
// that the names cost nothing in the packet loops.
#if defined(__GNUC__)
#define BEEVIEW_KERNEL_INLINE inline __attribute__((always_inline))
#else
#define BEEVIEW_KERNEL_INLINE inline
#endif

namespace beeview::render::kernels {

// Instruction-set tags. Every kernel template takes one, also the helpers
// that would not otherwise depend on it: the two compilations of the same
// source are then distinct functions, and a generic caller can never link
// to a copy compiled for AVX-512.
struct GenericIsa {
  static constexpr const char* kName = "generic";
  static constexpr bool kAvx512 = false;
};
struct Avx512Isa {
  static constexpr const char* kName = "avx512";
  static constexpr bool kAvx512 = true;  // with the fused packet steps of packet_kernel_avx512.h
};

// The run-time effect set of a render, which the kernels resolve once into
// a specialised kernel (EffectSet in packet_kernel.h).
struct EffectFlags {
  bool sky = false;       // misses see the skydome
  bool filtered = false;  // ray-cone filtered texture lookups (bee views only)
  bool sun = false;       // Lambert shading with shadow rays
  bool haze = false;      // distance haze
  bool receptors = false; // receptor signals through ReceptorMaps (bee views, not filtered)
};

// Everything one bee-view render needs.
struct EyeJob {
  const Scene& scene;
  const Renderer& renderer;
  const Skydome* skydome;  // null when not declared
  const CompoundEye& eye;
  const Sampler& sampler;
  const Renderer::Integration& integration;
  const Pose& pose;
  std::vector<Rgb>& out;
  Renderer::EyeStats& stats;
  Renderer::Rays* record;  // non-null: record the traced rays (sequential)
};

// Everything one camera image needs: one ray per pixel.
struct CameraJob {
  const Scene& scene;
  const Renderer& renderer;
  const Skydome* skydome;
  const Pose& pose;
  int width, height;
  std::function<Eigen::Vector3d(int, int)> direction;  // camera frame
  Image& img;
};

// The kernels of one instruction set.
template <class Isa>
struct Kernels {
  static constexpr const char* kName = Isa::kName;
  static void render(const EyeJob& job, EffectFlags effects);
  static void render(const CameraJob& job, EffectFlags effects);  // (effects.filtered: ignored)
  // The benchmark's limit: rays traced only, 16 at a time, no shading; returns the hit count.
  static std::size_t trace_only(const Scene& scene, const Renderer::Rays& rays);
};

extern template struct Kernels<GenericIsa>;
#if BEEVIEW_HAVE_AVX512_KERNELS
extern template struct Kernels<Avx512Isa>;
#endif

}  // namespace beeview::render::kernels
