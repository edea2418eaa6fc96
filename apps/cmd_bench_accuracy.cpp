// beeview bench accuracy: what each level of accuracy costs in time. For a few
// viewpoints, every sampling method and a sweep of sample counts against a
// converged reference: error (RMSE, 99th percentile, max per ommatidium,
// 0-255) and median view time.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "beeview/core/atomic_file.h"
#include "beeview/render/accuracy.h"
#include "beeview/render/renderer.h"
#include "cli_common.h"
#include "subprocess.h"
#include "view_setup.h"

namespace beeview::app {

extern const char* const kPlotAccuracyScript;

namespace {



struct Viewpoint {
  std::string name;
  render::Pose pose;
};

struct Row {
  std::string method;
  int requested = 0, samples = 0;
  std::size_t rays_per_view = 0;
  render::ViewError pooled;                 // over the ommatidia of every viewpoint
  std::vector<render::ViewError> per_view;  // per viewpoint
  double view_s_median = 0;                 // over runs x viewpoints
};

}  // namespace

void add_bench_accuracy(CLI::App& bench) {
  struct Opts {
    ViewOptions view;
    std::string out = "accuracy";
    int runs = 5;
    int reference_samples = 9900;
    std::vector<int> counts = {1, 4, 16, 56, 132, 240, 462, 1000, 2000};
    std::vector<std::string> methods = {"disk", "square", "vogel", "vogel-rotated", "filtered", "adaptive"};
    int refine_factor = 12;
    double depth_ratio = 2.5;
    std::vector<double> distances_m;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = bench.add_subcommand(
      "accuracy",
      "Error vs time of the acceptance-function integration: every method and sample count against a "
      "converged reference (Vogel, --reference-samples); writes accuracy.csv, .json, .md and a PNG plot into --out");
  // Sampling and texture lookups are what this command varies itself.
  ViewOptionSet set;
  set.sampling = set.texture_filter = set.eye_layout = false;
  add_view_options(cmd, o->view, set);
  cmd->add_option("--out", o->out, "output folder (created if missing)")->check(output_folder())->capture_default_str();
  cmd->add_option("--runs", o->runs, "timed renders per viewpoint and configuration (median)")->check(int_in(1, 1000))->capture_default_str();
  cmd->add_option("--reference-samples", o->reference_samples, "samples of the Vogel reference")
      ->check(int_in(100, kMaxSamples))
      ->capture_default_str();
  CLI::Option* counts =
      cmd->add_option("--counts", o->counts,
                      "sample counts to sweep (each at most --reference-samples; the default drops those above it)")
          ->delimiter(',')
          ->check(int_in(1, kMaxSamples))
          ->capture_default_str();
  cmd->add_option("--methods", o->methods,
                  "sampling methods: disk, square, vogel (the pattern as is, bilinear lookups); vogel-rotated "
                  "(Vogel rotated per ommatidium); filtered (rotated Vogel, ray-cone filtered lookups); adaptive "
                  "(filtered probes, refined with --refine-factor x as many rays where they disagree)")
      ->delimiter(',')
      ->check(CLI::IsMember({"disk", "square", "vogel", "vogel-rotated", "filtered", "adaptive"}))
      ->capture_default_str();
  cmd->add_option("--refine-factor", o->refine_factor, "adaptive: refinement rays per probe ray")
      ->check(int_in(2, 1000))
      ->capture_default_str();
  cmd->add_option("--depth-ratio", o->depth_ratio, "adaptive: probes disagree when hit distances differ by more")
      ->check(number_in(1, 1e6, true))
      ->capture_default_str();
  cmd->add_option("--distances", o->distances_m,
                  "viewpoints at these distances (m, > 0) from --look-at along the line from --position "
                  "(e.g. the test canvas at 2,1,0.5,0.25,0.1), instead of the default three")
      ->delimiter(',')
      ->check(number_in(0, 1e6, true));
  cmd->callback([o, counts]() {
    if (counts->count() == 0)  // the default sweep stops at the reference's own count
      o->counts.erase(std::remove_if(o->counts.begin(), o->counts.end(), [&](int c) { return c > o->reference_samples; }),
                      o->counts.end());
    if (o->runs < 1) throw CLI::ValidationError("--runs", "must be at least 1");
    if (o->reference_samples < 100) throw CLI::ValidationError("--reference-samples", "must be at least 100");
    if (o->counts.empty()) throw CLI::ValidationError("--counts", "needs at least one count");
    for (int c : o->counts)
      if (c < 1 || c > o->reference_samples)
        throw CLI::ValidationError("--counts", "each count must be in [1, --reference-samples]");
    const std::string out_dir = o->out;

    if (o->refine_factor < 2) throw CLI::ValidationError("--refine-factor", "must be at least 2");
    const LoadedScene scene = load_scene(o->view);
    const render::CompoundEye eye = make_eye(o->view);
    render::Renderer renderer(*scene.scene);
    configure_renderer(renderer, scene);

    // Viewpoints: the one the options give; on a scene without an explicit
    // position also a low one looking down at the ground close below and one
    // turned by 120 degrees (other trees on the horizon).
    std::vector<Viewpoint> views;
    std::vector<std::string> notes;
    const render::Pose base = make_pose(o->view, *scene.scene, scene.georef.get(), &notes);
    notes.insert(notes.begin(), scene.notes.begin(), scene.notes.end());
    for (const std::string& n : notes) std::fprintf(stderr, "beeview: note: %s\n", n.c_str());
    if (!o->distances_m.empty()) {
      if (o->view.look_at.empty() || o->view.position.empty())
        throw CLI::ValidationError("--distances", "needs --position and --look-at (the line the viewpoints lie on)");
      const Eigen::Vector3d target = vec3(o->view.look_at, "--look-at"), from = vec3(o->view.position, "--position");
      const double len = (from - target).norm();
      if (!(len > 0)) throw CLI::ValidationError("--look-at", "must differ from --position");
      for (double d : o->distances_m) {
        if (!(d > 0) || !std::isfinite(d)) throw CLI::ValidationError("--distances", "each distance must be > 0 m");
        ViewOptions at = o->view;
        const Eigen::Vector3d p = target + (from - target) * (d / len);
        at.position = {p.x(), p.y(), p.z()};
        char name[64];
        std::snprintf(name, sizeof name, "%g m", d);
        views.push_back({name, make_pose(at, *scene.scene, scene.georef.get())});
      }
    } else {
      views.push_back({"given view", base});
    }
    if (o->distances_m.empty() && o->view.position.empty() && o->view.at_lla.empty() && o->view.at_radar.empty() &&
        o->view.at_utm.empty()) {
      ViewOptions low = o->view;
      low.height_above_ground_m = 0.5;
      low.pitch_deg = o->view.pitch_deg - 40;
      views.push_back({"0.5 m above ground, 40 deg down", make_pose(low, *scene.scene, scene.georef.get())});
      render::Pose turned = base;
      turned.yaw(120);
      views.push_back({"given view turned by 120 deg", turned});
    }

    std::fprintf(stderr, "beeview bench accuracy: %zu viewpoints, %zu ommatidia; references (Vogel, %d samples)...\n",
                 views.size(), eye.size(), o->reference_samples);
    const render::Sampler ref_sampler(render::SamplerKind::Vogel, o->reference_samples);
    scene.scene->set_filter(render::TextureFilter::Bilinear);  // the reference: point samples, bilinear
    std::vector<std::vector<render::Rgb>> refs;
    for (const Viewpoint& v : views) refs.push_back(renderer.render(eye, ref_sampler, v.pose));

    std::vector<Row> rows;
    for (const std::string& m : o->methods) {
      for (int n : o->counts) {
        const bool own = m == "vogel-rotated" || m == "filtered" || m == "adaptive";
        const render::Sampler sampler(own ? render::SamplerKind::Vogel : render::parse_sampler_kind(m), n);
        render::Renderer::Integration integration;
        integration.rotate = own;
        integration.depth_ratio = o->depth_ratio;
        if (m == "adaptive") integration.refine.emplace(render::SamplerKind::Vogel, o->refine_factor * n);
        renderer.set_integration(integration);
        scene.scene->set_filter(m == "filtered" || m == "adaptive" ? render::TextureFilter::Filtered
                                                                   : render::TextureFilter::Bilinear);
        Row row;
        row.method = m;
        row.requested = n;
        row.samples = sampler.sample_count();
        std::vector<double> times;
        std::vector<render::Rgb> pooled_view, pooled_ref;
        std::size_t traced = 0;
        for (std::size_t v = 0; v < views.size(); ++v) {
          render::Renderer::EyeStats stats;
          std::vector<render::Rgb> colours = renderer.render(eye, sampler, views[v].pose, &stats);  // also the warm-up
          traced += stats.rays;
          for (int r = 0; r < o->runs; ++r) {
            const double t0 = now_s();
            colours = renderer.render(eye, sampler, views[v].pose);
            times.push_back(now_s() - t0);
          }
          row.per_view.push_back(render::view_error(colours, refs[v]));
          pooled_view.insert(pooled_view.end(), colours.begin(), colours.end());
          pooled_ref.insert(pooled_ref.end(), refs[v].begin(), refs[v].end());
        }
        row.rays_per_view = traced / views.size();  // mean over the viewpoints (adaptive: varies)
        row.pooled = render::view_error(pooled_view, pooled_ref);
        row.view_s_median = median(times);
        std::fprintf(stderr, "  %-13s %5d samples, %9zu rays: RMSE %7.3f, p99 %7.3f, max %7.3f (0-255); view %.4f s\n", m.c_str(),
                     row.samples, row.rays_per_view, row.pooled.rmse_255, row.pooled.p99_255, row.pooled.max_255, row.view_s_median);
        rows.push_back(std::move(row));
      }
    }

    // Outputs: CSV (one line per method, count and viewpoint + pooled), JSON, Markdown.
    std::ostringstream csv;
    csv << "method,requested_samples,samples,rays_per_view,viewpoint,rmse_255,p99_255,max_255,view_s_median\n";
    char buf[768];
    nlohmann::json jrows = nlohmann::json::array();
    for (const Row& r : rows) {
      for (std::size_t v = 0; v <= views.size(); ++v) {
        const render::ViewError& e = v < views.size() ? r.per_view[v] : r.pooled;
        const std::string vp = v < views.size() ? views[v].name : "all";
        std::snprintf(buf, sizeof buf, "%s,%d,%d,%zu,\"%s\",%.6f,%.6f,%.6f,%.6f\n", r.method.c_str(), r.requested,
                      r.samples, r.rays_per_view, vp.c_str(), e.rmse_255, e.p99_255, e.max_255, r.view_s_median);
        csv << buf;
      }
      jrows.push_back({{"method", r.method},
                       {"requested_samples", r.requested},
                       {"samples", r.samples},
                       {"rays_per_view", r.rays_per_view},
                       {"rmse_255", r.pooled.rmse_255},
                       {"p99_255", r.pooled.p99_255},
                       {"max_255", r.pooled.max_255},
                       {"view_s_median", r.view_s_median}});
    }
    nlohmann::json vnames = nlohmann::json::array();
    for (const Viewpoint& v : views) vnames.push_back(v.name);
    // The scene as the user named it (no machine paths in committed reports).
    const std::string scene_name = o->view.scene.empty() ? "demo world (built in)" : o->view.scene;
    const std::string setup = describe_setup(o->view, scene, base, eye, false, true);
    const nlohmann::json j = {{"scene", scene_name},
                              {"setup", setup},
                              {"ommatidia", eye.size()},
                              {"viewpoints", vnames},
                              {"reference", {{"method", "vogel"}, {"samples", o->reference_samples}}},
                              {"runs", o->runs},
                              {"rows", jrows}};
    std::ostringstream md;
    md << "# Accuracy vs time\n\nScene: " << scene_name << ", "
       << eye.size() << " ommatidia, " << views.size()
       << " viewpoints; reference: Vogel spiral with " << o->reference_samples
       << " samples. Error per ommatidium: RMS over the three channels, 0-255; pooled over the viewpoints. "
          "Time: median of "
       << o->runs << " renders per viewpoint.\n\nSetup (the given view): " << setup << ".\n\n";
    md << "Methods: `disk`, `square`, `vogel`: the pattern as is, bilinear lookups; `vogel-rotated`: the Vogel "
          "spiral rotated per ommatidium; `filtered`: rotated Vogel with ray-cone filtered (mip-mapped trilinear) "
          "lookups; `adaptive`: `filtered` probes (the sample count), refined with "
       << o->refine_factor
       << "x as many rays where the probes disagree (among themselves or with a neighbour's; depth ratio "
       << o->depth_ratio << "). See docs/renderer.md.\n\n";
    md << "| method | samples | rays per view | RMSE | p99 | max | view time (s) |\n|---|---:|---:|---:|---:|---:|---:|\n";
    for (const Row& r : rows) {
      std::snprintf(buf, sizeof buf, "| %s | %d | %zu | %.3f | %.3f | %.3f | %.4f |\n", r.method.c_str(), r.samples,
                    r.rays_per_view, r.pooled.rmse_255, r.pooled.p99_255, r.pooled.max_255, r.view_s_median);
      md << buf;
    }
    // Rays each method needs for the thesis disk's error at 462 samples
    // (log-log interpolation between the measured counts).
    const Row* thesis = nullptr;
    for (const Row& r : rows)
      if (r.method == "disk" && r.requested == 462) thesis = &r;
    if (thesis) {
      const double target = thesis->pooled.rmse_255;
      std::snprintf(buf, sizeof buf,
                    "\n## Rays for the thesis' error\n\nThe thesis-style disk with 462 requested samples (%d traced) "
                    "reaches RMSE %.3f with %zu rays per view. Rays each method needs for that error "
                    "(log-log interpolation between measured counts):\n\n| method | rays per view | of the disk's |\n"
                    "|---|---:|---:|\n",
                    thesis->samples, target, thesis->rays_per_view);
      md << buf;
      for (const std::string& m : o->methods) {
        std::vector<const Row*> rs;
        for (const Row& r : rows)
          if (r.method == m) rs.push_back(&r);
        std::sort(rs.begin(), rs.end(), [](const Row* a, const Row* b) { return a->rays_per_view < b->rays_per_view; });
        double need = -1;
        for (std::size_t k = 0; k + 1 < rs.size() && need < 0; ++k) {
          const double e0 = rs[k]->pooled.rmse_255, e1 = rs[k + 1]->pooled.rmse_255;
          if (e0 > target && e1 <= target && e0 > 0 && e1 > 0) {
            const double f = std::log(e0 / target) / std::log(e0 / e1);
            need = std::exp(std::log(static_cast<double>(rs[k]->rays_per_view)) +
                            f * std::log(static_cast<double>(rs[k + 1]->rays_per_view) / rs[k]->rays_per_view));
          }
        }
        if (!rs.empty() && rs.front()->pooled.rmse_255 <= target) need = static_cast<double>(rs.front()->rays_per_view);
        if (need > 0)
          std::snprintf(buf, sizeof buf, "| %s | %.3g | %.2f |\n", m.c_str(), need, need / thesis->rays_per_view);
        else
          std::snprintf(buf, sizeof buf, "| %s | not reached in the sweep | - |\n", m.c_str());
        md << buf;
      }
    }
    const std::filesystem::path dir(out_dir);
    std::filesystem::create_directories(dir);  // only now: a refused run leaves nothing behind
    // The plot is drawn from the JSON in a temporary folder first: all outputs or none.
    TemporaryDirectory tmp;
    write_file_atomic(tmp.path() + "/accuracy.json", j.dump(2) + "\n");
    run_python_script(kPlotAccuracyScript, tmp.path(), {tmp.path() + "/accuracy.json", tmp.path() + "/accuracy.png"});
    md << "\n![Error vs time and vs rays](accuracy.png)\n";
    write_files_atomic({{(dir / "accuracy.csv").string(), csv.str(), ""},
                        {(dir / "accuracy.json").string(), j.dump(2) + "\n", ""},
                        {(dir / "accuracy.md").string(), md.str(), ""},
                        {(dir / "accuracy.png").string(), "", tmp.path() + "/accuracy.png"}});
    std::fprintf(stderr, "beeview: wrote %s/accuracy.csv, accuracy.json, accuracy.md, accuracy.png\n", out_dir.c_str());
  });
}

}  // namespace beeview::app
