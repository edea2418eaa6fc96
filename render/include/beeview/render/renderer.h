// Ray casting with Embree: pinhole and panoramic images, and the colours a
// compound eye sees (each ommatidium integrates its sampler's rays, weighted
// by the Gaussian acceptance function).
//
// Threads: TBB over pixels tiles / ommatidia; each ommatidium's rays go to
// Embree as coherent 16-wide packets (a 4x4 pixel tile for the cameras).
#pragma once

#include <string>
#include <vector>

#include "beeview/render/camera.h"
#include "beeview/render/compound_eye.h"
#include "beeview/render/effects.h"
#include "beeview/render/image.h"
#include "beeview/render/sampler.h"
#include "beeview/render/scene.h"
#include "beeview/render/skydome.h"

namespace beeview::render {

class Renderer {
 public:
  // The scene must outlive the renderer.
  explicit Renderer(const Scene& scene) : scene_(scene) {}

  // Colour of rays that hit nothing (linear RGB in [0, 1]).
  void set_background(const Rgb& c) { background_ = c; }
  const Rgb& background() const { return background_; }
  // With a skydome, rays that miss the scene see it instead of the background
  // colour (evaluated only for those rays). The skydome must outlive the renderer.
  void set_skydome(const Skydome* skydome) { skydome_ = skydome; }

  // The effects to simulate (effects.h); validated (throws InputError).
  // Resolved once per render into a specialised kernel.
  void set_effects(const Effects& effects);
  const Effects& effects() const { return effects_; }

  // How the bee view integrates each ommatidium's acceptance function
  // beyond its Sampler (default: the sampler's pattern as is).
  struct Integration {
    // Rotate the sampler's pattern about each ommatidium's axis by its own
    // angle (golden-ratio sequence over the ommatidium index: deterministic),
    // so neighbouring ommatidia do not share the pattern's structured aliasing.
    bool rotate = false;
    // Adaptive refinement: the sampler's rays are probes; an ommatidium whose
    // probes disagree (rays hit different meshes, hits and misses mix, hit
    // distances differ by more than depth_ratio, or misses see both the
    // skydome wall and the sky), or disagree with those of one of its 6
    // nearest neighbours (an edge near the rim of its cone), is integrated
    // again with `refine` instead (the probes are then discarded).
    std::optional<Sampler> refine;
    double depth_ratio = 2.5;  // > 1 (bench accuracy: 1.25 .. 1000 tried, 2.5 near the best per ray)
  };
  void set_integration(Integration integration);
  const Integration& integration() const { return integration_; }

  // The compiled kernels: Auto runs the AVX-512 copy on CPUs that have it
  // (x86-64-v4) and the generic one elsewhere; Generic always runs the
  // generic one (to compare the two; the colours agree to float rounding).
  enum class Kernels { Auto, Generic };
  void set_kernels(Kernels kernels) { kernels_ = kernels; }
  Kernels kernels() const { return kernels_; }
  // The kernel copy render() runs with the current setting: "avx512" or "generic".
  std::string kernel_name() const;

  // What render(eye, ...) traced (for the benchmarks).
  struct EyeStats {
    std::size_t rays = 0;       // primary rays, probes and refinements
    std::size_t shadow_rays = 0;
    std::size_t refined = 0;    // ommatidia integrated again with Integration::refine
  };

  Image render(const PinholeCamera& camera, const Pose& pose) const;
  Image render(const PanoramicCamera& camera, const Pose& pose) const;
  // One colour per ommatidium: left eye, then right eye (CompoundEye order).
  // Each ommatidium uses its own acceptance angle (EyeOmmatidium::acceptance_deg)
  // and its rays start at CompoundEye::ray_origin_m (one origin per
  // ommatidium for .eye eyes, one per eye otherwise); an ommatidium's rays
  // form coherent 16-wide packets with one origin.
  std::vector<Rgb> render(const CompoundEye& eye, const Sampler& sampler, const Pose& pose,
                          EyeStats* stats = nullptr) const;

  // Primary rays of a bee view exactly as render() traces them, probes and
  // refinements included (origin and unit direction in the BVH's local float
  // frame), for the benchmark's limit; shadow rays are not included.
  struct Rays {
    std::vector<float> ox, oy, oz, dx, dy, dz;
  };
  Rays bee_rays(const CompoundEye& eye, const Sampler& sampler, const Pose& pose) const;
  // Traces rays with 16-wide coherent packets and no shading; returns the hit count.
  std::size_t trace_only(const Rays& rays) const;

  // Distance from position along direction to the first hit (metres), or empty.
  std::optional<double> measure_distance(const Eigen::Vector3d& position_m, const Eigen::Vector3d& direction) const {
    return scene_.distance(position_m, direction);
  }

 private:
  const Scene& scene_;
  Rgb background_{0.5f, 0.5f, 0.5f};
  const Skydome* skydome_ = nullptr;
  Effects effects_;
  Integration integration_;
  Kernels kernels_ = Kernels::Auto;
};

}  // namespace beeview::render
