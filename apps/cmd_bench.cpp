// beeview bench render: view time of the bee camera against the Embree limit
// (the same rays, 16-wide coherent packets, no shading) in the same process.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <tbb/info.h>

#include "beeview/core/atomic_file.h"
#include "beeview/render/renderer.h"
#include "cli_common.h"
#include "view_options_cli.h"
#include "beeview/session/pose.h"
#include "beeview/session/fingerprint.h"
#include "beeview/session/view_setup.h"

namespace beeview::app {
namespace {


// Peak and current resident memory (MiB) from /proc/self/status.
std::pair<double, double> memory_mib() {
  std::ifstream in("/proc/self/status");
  std::string line;
  double hwm = 0, rss = 0;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) hwm = std::stod(line.substr(6)) / 1024;
    if (line.rfind("VmRSS:", 0) == 0) rss = std::stod(line.substr(6)) / 1024;
  }
  return {hwm, rss};
}

struct Stats {
  double median, min, max;
};
Stats stats(const std::vector<double>& v) {
  return {median(v), *std::min_element(v.begin(), v.end()), *std::max_element(v.begin(), v.end())};
}

}  // namespace

void add_bench(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks");
  bench->require_subcommand(1);
  add_bench_accuracy(*bench);
  add_bench_effects(*bench);
  add_bench_season(*bench);
  struct Opts {
    session::ViewOptions view;
    int views = 5;
    std::string json;
    std::string kernels = "auto";
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = bench->add_subcommand(
      "render", "Bee-view time vs. the pure-Embree limit on the same rays; scene load time and memory.");
  ViewOptionSet set;
  set.eye_layout = false;  // no image is painted
  add_view_options(cmd, o->view, set);
  cmd->add_option("--views", o->views, "number of views (headings spread over 360 degrees)")->check(int_in(1, 10000))->capture_default_str();
  cmd->add_option("--json", o->json, "also write the results as JSON")->check(output_file());
  cmd->add_option("--kernels", o->kernels, "auto: the AVX-512 kernels where the CPU has them; generic: the portable ones")
      ->check(CLI::IsMember({"auto", "generic"}))
      ->capture_default_str();
  cmd->callback([o]() {
    if (o->views < 1) throw CLI::ValidationError("--views", "must be at least 1");
    // Options and the eye first: errors come before the (slow) scene load.
    const render::Sampler sampler = session::make_sampler(o->view);
    const render::CompoundEye eye = session::make_eye(o->view, stderr_messages());
    const auto mem0 = memory_mib();
    const session::LoadedScene scene = session::load_scene(o->view, stderr_messages());
    const auto mem_loaded = memory_mib();
    std::vector<std::string> notes;
    render::Pose pose = session::make_pose(o->view, *scene.scene, scene.georef.get(), &notes);
    notes.insert(notes.begin(), scene.notes.begin(), scene.notes.end());
    for (const std::string& n : notes) std::fprintf(stderr, "beeview: note: %s\n", n.c_str());
    const std::string setup = session::describe_setup(o->view, scene, pose, eye);  // the first view's
    render::Renderer renderer(*scene.scene);
    session::configure_renderer(renderer, scene);
    renderer.set_kernels(o->kernels == "generic" ? render::Renderer::Kernels::Generic : render::Renderer::Kernels::Auto);
    const std::size_t rays_per_view = eye.size() * static_cast<std::size_t>(sampler.sample_count());
    std::fprintf(stderr,
                 "beeview bench: %s, %zu triangles, loaded in %.2f s; %zu ommatidia x %d samples = %zu rays/view; %d "
                 "threads; %s kernels\n",
                 scene.path.c_str(), scene.scene->triangle_count(), scene.load_s, eye.size(), sampler.sample_count(),
                 rays_per_view, tbb::info::default_concurrency(), renderer.kernel_name().c_str());

    renderer.render(eye, sampler, pose);  // warm-up (threads, caches)
    std::vector<double> view_s, limit_s, ratio;
    std::size_t hits = 0;
    for (int v = 0; v < o->views; ++v) {
      const render::Renderer::Rays rays = renderer.bee_rays(eye, sampler, pose);
      renderer.trace_only(rays);  // warm this view's BVH path
      const double t0 = now_s();
      const auto colours = renderer.render(eye, sampler, pose);
      const double t1 = now_s();
      hits = renderer.trace_only(rays);
      const double t2 = now_s();
      view_s.push_back(t1 - t0);
      limit_s.push_back(t2 - t1);
      ratio.push_back((t2 - t1) / (t1 - t0));
      std::fprintf(stderr, "  view %d: %.4f s (%.1f Mrays/s), limit %.4f s (%.1f Mrays/s), ratio %.3f, %.1f%% rays hit\n", v,
                   t1 - t0, rays_per_view / (t1 - t0) / 1e6, t2 - t1, rays_per_view / (t2 - t1) / 1e6, (t2 - t1) / (t1 - t0),
                   100.0 * hits / rays_per_view);
      pose.yaw(360.0 / o->views);
    }
    const auto mem_end = memory_mib();
    const Stats vs = stats(view_s), ls = stats(limit_s), rs = stats(ratio);
    std::printf("setup                %s\n", setup.c_str());
    std::printf("rays per view        %zu (%zu ommatidia x %d %s samples)\n", rays_per_view, eye.size(),
                sampler.sample_count(), render::to_string(sampler.kind()).c_str());
    std::printf("rays hitting scene   %zu of %zu in the last view\n", hits, rays_per_view);
    std::printf("view time            median %.4f s (min %.4f, max %.4f) over %d views\n", vs.median, vs.min, vs.max, o->views);
    std::printf("renderer throughput  %.1f Mrays/s (%s kernels)\n", rays_per_view / vs.median / 1e6,
                renderer.kernel_name().c_str());
    std::printf("limit (Embree only)  median %.4f s (min %.4f, max %.4f), %.1f Mrays/s\n", ls.median, ls.min, ls.max,
                rays_per_view / ls.median / 1e6);
    std::printf("ratio limit/view     median %.3f (min %.3f, max %.3f)\n", rs.median, rs.min, rs.max);
    std::printf("scene load           %.2f s (%zu triangles, %.1f MiB textures)\n", scene.load_s,
                scene.scene->triangle_count(), scene.scene->texture_bytes() / 1048576.0);
    std::printf("memory               peak %.0f MiB (before load %.0f, after load %.0f)\n", mem_end.first, mem0.second,
                mem_loaded.second);
    if (!o->json.empty()) {
      nlohmann::json j = {
          {"scene", scene.path},
          {"setup", setup},
          {"triangles", scene.scene->triangle_count()},
          {"scene_load_s", scene.load_s},
          {"ommatidia", eye.size()},
          {"samples_per_ommatidium", sampler.sample_count()},
          {"sampler", render::to_string(sampler.kind())},
          {"rays_per_view", rays_per_view},
          {"threads", tbb::info::default_concurrency()},
          {"kernels", renderer.kernel_name()},
          {"view_s", view_s},
          {"limit_s", limit_s},
          {"view_s_median", vs.median},
          {"limit_s_median", ls.median},
          {"mrays_per_s", rays_per_view / vs.median / 1e6},
          {"limit_mrays_per_s", rays_per_view / ls.median / 1e6},
          {"ratio_median", rs.median},
          {"peak_memory_mib", mem_end.first},
          {"memory_after_load_mib", mem_loaded.second},
      };
      write_file_atomic(o->json, j.dump(2) + "\n");
    }
  });
}

}  // namespace beeview::app
