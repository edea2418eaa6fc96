// beeview bench accuracy: what each level of accuracy costs in time. For a few
// viewpoints, every sampling method and a sweep of sample counts against a
// converged reference: error (RMSE, 99th percentile, max per ommatidium,
// 0-255) and median view time, beside the reference's own error (two
// independent references compared). Measuring (measure_row), the reference
// (render_reference) and each output format (csv_of, json_of, markdown_of)
// are separate functions; the command's callback only connects them.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "beeview/core/atomic_file.h"
#include "beeview/render/accuracy.h"
#include "beeview/render/renderer.h"
#include "cli_common.h"
#include "view_options_cli.h"
#include "beeview/session/pose.h"
#include "beeview/session/fingerprint.h"
#include "subprocess.h"
#include "beeview/session/view_setup.h"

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

// The reference views, and an estimate of their own error: a second reference
// with an independent pattern (the Vogel spiral rotated per ommatidium) and the
// same count; each differs from the truth by about their RMS difference / sqrt 2.
// An error below that is not resolved by this reference.
struct Reference {
  int samples = 0;
  std::vector<std::vector<render::Rgb>> colours;  // per viewpoint
  double own_rmse_255 = 0;
};

struct Sweep {
  int runs = 5;
  int refine_factor = 12;
  double depth_ratio = 2.5;
};

// printf into a std::string of any length.
std::string strf(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string strf(const char* format, ...) {
  va_list args, again;
  va_start(args, format);
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string out(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(out.data(), out.size() + 1, format, again);
  va_end(again);
  return out;
}

std::vector<render::Rgb> pooled(const std::vector<std::vector<render::Rgb>>& per_view) {
  std::vector<render::Rgb> all;
  for (const auto& v : per_view) all.insert(all.end(), v.begin(), v.end());
  return all;
}

Reference render_reference(render::Renderer& renderer, render::Scene& scene, const render::CompoundEye& eye,
                           const std::vector<Viewpoint>& views, int samples) {
  Reference ref;
  ref.samples = samples;
  const render::Sampler sampler(render::SamplerKind::Vogel, samples);
  scene.set_filter(render::TextureFilter::Bilinear);  // the reference: point samples, bilinear
  renderer.set_integration({});
  for (const Viewpoint& v : views) ref.colours.push_back(renderer.render(eye, sampler, v.pose));
  render::Renderer::Integration rotated;
  rotated.rotate = true;
  renderer.set_integration(rotated);
  std::vector<std::vector<render::Rgb>> second;
  for (const Viewpoint& v : views) second.push_back(renderer.render(eye, sampler, v.pose));
  ref.own_rmse_255 = render::view_error(pooled(second), pooled(ref.colours)).rmse_255 / std::sqrt(2.0);
  return ref;
}

// One method at one requested count over every viewpoint: errors against the
// reference and the median view time of `runs` renders per viewpoint.
Row measure_row(const std::string& method, int requested, const Sweep& sweep, render::Renderer& renderer,
                render::Scene& scene, const render::CompoundEye& eye, const std::vector<Viewpoint>& views,
                const Reference& ref) {
  const bool own = method == "vogel-rotated" || method == "filtered" || method == "adaptive";
  const render::Sampler sampler(own ? render::SamplerKind::Vogel : render::parse_sampler_kind(method), requested);
  render::Renderer::Integration integration;
  integration.rotate = own;
  integration.depth_ratio = sweep.depth_ratio;
  if (method == "adaptive") integration.refine.emplace(render::SamplerKind::Vogel, sweep.refine_factor * requested);
  renderer.set_integration(integration);
  scene.set_filter(method == "filtered" || method == "adaptive" ? render::TextureFilter::Filtered
                                                                 : render::TextureFilter::Bilinear);
  Row row;
  row.method = method;
  row.requested = requested;
  row.samples = sampler.sample_count();
  std::vector<double> times;
  std::vector<std::vector<render::Rgb>> views_colours;
  std::size_t traced = 0;
  for (std::size_t v = 0; v < views.size(); ++v) {
    render::Renderer::EyeStats stats;
    std::vector<render::Rgb> colours = renderer.render(eye, sampler, views[v].pose, &stats);  // also the warm-up
    traced += stats.rays;
    for (int r = 0; r < sweep.runs; ++r) {
      const double t0 = now_s();
      colours = renderer.render(eye, sampler, views[v].pose);
      times.push_back(now_s() - t0);
    }
    row.per_view.push_back(render::view_error(colours, ref.colours[v]));
    views_colours.push_back(std::move(colours));
  }
  row.rays_per_view = traced / views.size();  // mean over the viewpoints (adaptive: varies)
  row.pooled = render::view_error(pooled(views_colours), pooled(ref.colours));
  row.view_s_median = median(times);
  return row;
}

bool resolved(const Row& r, const Reference& ref) { return r.pooled.rmse_255 >= ref.own_rmse_255; }

// accuracy.csv: one line per method, count and viewpoint, and the pooled one ("all").
std::string csv_of(const std::vector<Row>& rows, const std::vector<Viewpoint>& views) {
  std::string csv = "method,requested_samples,samples,rays_per_view,viewpoint,rmse_255,p99_255,max_255,view_s_median\n";
  for (const Row& r : rows)
    for (std::size_t v = 0; v <= views.size(); ++v) {
      const render::ViewError& e = v < views.size() ? r.per_view[v] : r.pooled;
      const std::string vp = v < views.size() ? views[v].name : "all";
      csv += strf("%s,%d,%d,%zu,\"%s\",%.6f,%.6f,%.6f,%.6f\n", r.method.c_str(), r.requested, r.samples,
                  r.rays_per_view, vp.c_str(), e.rmse_255, e.p99_255, e.max_255, r.view_s_median);
    }
  return csv;
}

// What accuracy.json and accuracy.md say about the run besides the rows.
struct RunInfo {
  std::string scene_name, setup;
  std::size_t ommatidia = 0;
  int runs = 0, refine_factor = 0;
  double depth_ratio = 0;
};

nlohmann::json json_of(const std::vector<Row>& rows, const std::vector<Viewpoint>& views, const Reference& ref,
                       const RunInfo& info) {
  nlohmann::json jrows = nlohmann::json::array();
  for (const Row& r : rows)
    jrows.push_back({{"method", r.method},
                     {"requested_samples", r.requested},
                     {"samples", r.samples},
                     {"rays_per_view", r.rays_per_view},
                     {"rmse_255", r.pooled.rmse_255},
                     {"p99_255", r.pooled.p99_255},
                     {"max_255", r.pooled.max_255},
                     {"view_s_median", r.view_s_median},
                     {"resolved_by_reference", resolved(r, ref)}});
  nlohmann::json vnames = nlohmann::json::array();
  for (const Viewpoint& v : views) vnames.push_back(v.name);
  return {{"scene", info.scene_name},
          {"setup", info.setup},
          {"ommatidia", info.ommatidia},
          {"viewpoints", vnames},
          {"reference", {{"method", "vogel"}, {"samples", ref.samples}, {"own_rmse_255", ref.own_rmse_255}}},
          {"runs", info.runs},
          {"rows", jrows}};
}

// The rays each method needs for the thesis disk's error at 462 samples
// (log-log interpolation between the measured counts); empty without that row.
std::string thesis_rays_markdown(const std::vector<Row>& rows, const std::vector<std::string>& methods) {
  const Row* thesis = nullptr;
  for (const Row& r : rows)
    if (r.method == "disk" && r.requested == 462) thesis = &r;
  if (!thesis) return {};
  const double target = thesis->pooled.rmse_255;
  std::string md = strf(
      "\n## Rays for the thesis' error\n\nThe thesis-style disk with 462 requested samples (%d traced) "
      "reaches RMSE %.3f with %zu rays per view. Rays each method needs for that error "
      "(log-log interpolation between measured counts):\n\n| method | rays per view | of the disk's |\n"
      "|---|---:|---:|\n",
      thesis->samples, target, thesis->rays_per_view);
  for (const std::string& m : methods) {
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
    md += need > 0 ? strf("| %s | %.3g | %.2f |\n", m.c_str(), need, need / thesis->rays_per_view)
                   : strf("| %s | not reached in the sweep | - |\n", m.c_str());
  }
  return md;
}

std::string markdown_of(const std::vector<Row>& rows, const std::vector<Viewpoint>& views, const Reference& ref,
                        const RunInfo& info, const std::vector<std::string>& methods) {
  std::ostringstream md;
  md << "# Accuracy vs time\n\nScene: " << info.scene_name << ", " << info.ommatidia << " ommatidia, " << views.size()
     << " viewpoints; reference: Vogel spiral with " << ref.samples
     << " samples. Error per ommatidium: RMS over the three channels, 0-255; pooled over the viewpoints. "
        "Time: median of "
     << info.runs << " renders per viewpoint.\n\nSetup (the given view): " << info.setup << ".\n\n";
  md << strf("The reference's own error: RMSE %.3f, estimated from a second reference with an independent pattern "
             "(the Vogel spiral rotated per ommatidium, the same count): their RMS difference / sqrt 2. An error "
             "below it (marked *) is not resolved by this reference: the true error is at most about that.\n\n",
             ref.own_rmse_255);
  md << "Methods: `disk`, `square`, `vogel`: the pattern as is, bilinear lookups; `vogel-rotated`: the Vogel "
        "spiral rotated per ommatidium; `filtered`: rotated Vogel with ray-cone filtered (mip-mapped trilinear) "
        "lookups; `adaptive`: `filtered` probes (the sample count), refined with "
     << info.refine_factor
     << "x as many rays where the probes disagree (among themselves or with a neighbour's; depth ratio "
     << info.depth_ratio << "). See docs/renderer.md.\n\n";
  md << "| method | samples | rays per view | RMSE | p99 | max | view time (s) |\n|---|---:|---:|---:|---:|---:|---:|\n";
  for (const Row& r : rows)
    md << strf("| %s | %d | %zu | %.3f%s | %.3f | %.3f | %.4f |\n", r.method.c_str(), r.samples, r.rays_per_view,
               r.pooled.rmse_255, resolved(r, ref) ? "" : "*", r.pooled.p99_255, r.pooled.max_255, r.view_s_median);
  md << thesis_rays_markdown(rows, methods);
  return md.str();
}

}  // namespace

void add_bench_accuracy(CLI::App& bench) {
  struct Opts {
    session::ViewOptions view;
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
      ->check(int_in(100, session::kMaxSamples))
      ->capture_default_str();
  CLI::Option* counts =
      cmd->add_option("--counts", o->counts,
                      "sample counts to sweep (each at most --reference-samples; the default drops those above it)")
          ->delimiter(',')
          ->check(int_in(1, session::kMaxSamples))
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
    const session::LoadedScene scene = session::load_scene(o->view, stderr_messages());
    const render::CompoundEye eye = session::make_eye(o->view, stderr_messages());
    render::Renderer renderer(*scene.scene);
    session::configure_renderer(renderer, scene);

    // Viewpoints: the one the options give; on a scene without an explicit
    // position also a low one looking down at the ground close below and one
    // turned by 120 degrees (other trees on the horizon).
    std::vector<Viewpoint> views;
    std::vector<std::string> notes;
    const render::Pose base = session::make_pose(o->view, *scene.scene, scene.georef.get(), &notes);
    notes.insert(notes.begin(), scene.notes.begin(), scene.notes.end());
    for (const std::string& n : notes) std::fprintf(stderr, "beeview: note: %s\n", n.c_str());
    if (!o->distances_m.empty()) {
      if (o->view.look_at.empty() || o->view.position.empty())
        throw CLI::ValidationError("--distances", "needs --position and --look-at (the line the viewpoints lie on)");
      const Eigen::Vector3d target = session::vec3(o->view.look_at, "--look-at"), from = session::vec3(o->view.position, "--position");
      const double len = (from - target).norm();
      if (!(len > 0)) throw CLI::ValidationError("--look-at", "must differ from --position");
      for (double d : o->distances_m) {
        if (!(d > 0) || !std::isfinite(d)) throw CLI::ValidationError("--distances", "each distance must be > 0 m");
        session::ViewOptions at = o->view;
        const Eigen::Vector3d p = target + (from - target) * (d / len);
        at.position = {p.x(), p.y(), p.z()};
        char name[64];
        std::snprintf(name, sizeof name, "%g m", d);
        views.push_back({name, session::make_pose(at, *scene.scene, scene.georef.get())});
      }
    } else {
      views.push_back({"given view", base});
    }
    if (o->distances_m.empty() && o->view.position.empty() && o->view.at_lla.empty() && o->view.at_radar.empty() &&
        !o->view.at_utm) {
      session::ViewOptions low = o->view;
      low.height_above_ground_m = 0.5;
      low.pitch_deg = o->view.pitch_deg - 40;
      views.push_back({"0.5 m above ground, 40 deg down", session::make_pose(low, *scene.scene, scene.georef.get())});
      render::Pose turned = base;
      turned.yaw(120);
      views.push_back({"given view turned by 120 deg", turned});
    }

    std::fprintf(stderr, "beeview bench accuracy: %zu viewpoints, %zu ommatidia; references (Vogel, %d samples)...\n",
                 views.size(), eye.size(), o->reference_samples);
    const Reference ref = render_reference(renderer, *scene.scene, eye, views, o->reference_samples);
    std::fprintf(stderr, "  the reference's own error: RMSE %.3f (0-255)\n", ref.own_rmse_255);

    const Sweep sweep{o->runs, o->refine_factor, o->depth_ratio};
    std::vector<Row> rows;
    for (const std::string& m : o->methods)
      for (int n : o->counts) {
        rows.push_back(measure_row(m, n, sweep, renderer, *scene.scene, eye, views, ref));
        const Row& row = rows.back();
        std::fprintf(stderr, "  %-13s %5d samples, %9zu rays: RMSE %7.3f%s, p99 %7.3f, max %7.3f (0-255); view %.4f s\n",
                     m.c_str(), row.samples, row.rays_per_view, row.pooled.rmse_255,
                     resolved(row, ref) ? "" : " (below the reference's own error)", row.pooled.p99_255,
                     row.pooled.max_255, row.view_s_median);
      }

    RunInfo info;
    // The scene as the user named it (no machine paths in committed reports).
    info.scene_name = o->view.scene.value_or("demo world (built in)");
    info.setup = session::describe_setup(o->view, scene, base, eye, false, true);
    info.ommatidia = eye.size();
    info.runs = o->runs;
    info.refine_factor = o->refine_factor;
    info.depth_ratio = o->depth_ratio;
    const nlohmann::json j = json_of(rows, views, ref, info);
    std::string md = markdown_of(rows, views, ref, info, o->methods);
    const std::filesystem::path dir(out_dir);
    std::filesystem::create_directories(dir);  // only now: a refused run leaves nothing behind
    // The plot is drawn from the JSON in a temporary folder first: all outputs or none.
    TemporaryDirectory tmp;
    write_file_atomic(tmp.path() + "/accuracy.json", j.dump(2) + "\n");
    run_python_script(kPlotAccuracyScript, tmp.path(), {tmp.path() + "/accuracy.json", tmp.path() + "/accuracy.png"});
    md += "\n![Error vs time and vs rays](accuracy.png)\n";
    write_files_atomic({{(dir / "accuracy.csv").string(), csv_of(rows, views), ""},
                        {(dir / "accuracy.json").string(), j.dump(2) + "\n", ""},
                        {(dir / "accuracy.md").string(), md, ""},
                        {(dir / "accuracy.png").string(), "", tmp.path() + "/accuracy.png"}});
    std::fprintf(stderr, "beeview: wrote %s/accuracy.csv, accuracy.json, accuracy.md, accuracy.png\n", out_dir.c_str());
  });
}

}  // namespace beeview::app
