// beeview bench effects: view time of the bee camera with each effect
// declared and not declared (interleaved runs, medians and spread), an A/A
// row for the noise, and the pure-Embree limit for the baseline's rays.
#include <algorithm>
#include <cstdio>
#include <functional>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tbb/info.h>
#include <filesystem>

#include "beeview/core/atomic_file.h"
#include "beeview/render/renderer.h"
#include "beeview/session/receptors.h"
#include "cli_common.h"
#include "view_options_cli.h"
#include "beeview/session/pose.h"
#include "beeview/session/fingerprint.h"
#include "beeview/session/view_setup.h"

namespace beeview::app {
namespace {

struct Spread {
  double median, min, max;
};
Spread spread(const std::vector<double>& v) {
  return {median(v), *std::min_element(v.begin(), v.end()), *std::max_element(v.begin(), v.end())};
}

// One row: the effect's on/off setups (applied to the renderer and the scene
// before each timed view), measured in alternation.
struct EffectRow {
  std::string name, on_means;
  std::vector<double> off_s, on_s, diff_s;  // diff: on - off of each interleaved pair
};

}  // namespace

void add_bench_effects(CLI::App& bench) {
  struct Opts {
    session::ViewOptions view;
    int runs = 7;
    std::string out;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = bench.add_subcommand(
      "effects",
      "View time with each effect declared and not declared (texture lookup, skydome, per-ommatidium acceptance, "
      "sun with and without shadow rays, haze), interleaved; the A/A spread; the Embree limit for the same rays");
  // The effects, the texture lookup and the acceptance rule are what this command switches itself.
  ViewOptionSet set;
  set.effects = set.texture_filter = set.acceptance_rule = set.eye_layout = false;
  add_view_options(cmd, o->view, set);
  cmd->add_option("--runs", o->runs, "timed on/off pairs per effect (median and spread)")->check(int_in(3, 1000))->capture_default_str();
  cmd->add_option("--out", o->out, "also write effects.md and effects.json into this folder")->check(output_folder());
  cmd->callback([o]() {
    if (o->runs < 3) throw CLI::ValidationError("--runs", "must be at least 3");
    session::LoadedScene scene = session::load_scene(o->view, stderr_messages());
    if (!scene.skydome)
      std::fprintf(stderr, "beeview bench effects: the scene has no skydome; its row measures nothing\n");
    const render::Sampler sampler = session::make_sampler(o->view);
    // The baseline eye has one constant acceptance angle (also for --eye-file:
    // the per-ommatidium acceptance row then switches the file's own angles on).
    session::ViewOptions constant_opts = o->view;
    constant_opts.acceptance_rule = "constant";
    const render::CompoundEye eye = session::make_eye(constant_opts, stderr_messages());
    session::ViewOptions local_opts = o->view;
    local_opts.acceptance_rule = "local";
    const render::CompoundEye local_eye = session::make_eye(local_opts, stderr_messages());
    std::vector<std::string> notes;
    const render::Pose pose = session::make_pose(o->view, *scene.scene, scene.georef.get(), &notes);
    notes.insert(notes.begin(), scene.notes.begin(), scene.notes.end());
    for (const std::string& n : notes) std::fprintf(stderr, "beeview: note: %s\n", n.c_str());
    render::Renderer renderer(*scene.scene);

    // The baseline: nothing declared (bilinear lookups, no skydome, the
    // constant acceptance angle, no sun, no haze), whatever the scene's effects
    // file or the options declare; each row switches one effect on.
    const render::Effects none{false, std::nullopt, std::nullopt, std::nullopt};
    const render::CompoundEye* current_eye = &eye;
    auto baseline = [&]() {
      scene.scene->set_filter(render::TextureFilter::Bilinear);
      renderer.set_skydome(scene.skydome.get());
      renderer.set_effects(none);
      current_eye = &eye;
    };
    render::SunLight sun;
    sun.direction = render::direction_from_heading_elevation(135, 35, session::scene_up(scene.georef.get()),
                                                             scene.georef ? scene.georef->direction_from_heading(0)
                                                                          : Eigen::Vector3d(0, 0, -1));
    // Receptor signals: the species' receptors under D65, the scene's spectra
    // file if any (else the RGB model everywhere), one pass; a species
    // without receptors leaves the row out (and says so).
    session::ViewOptions receptor_opts = o->view;
    receptor_opts.receptors = true;
    std::optional<session::ReceptorSetup> receptor_setup;
    if (session::load_species(o->view.eye).receptors.empty())
      std::fprintf(stderr, "beeview bench effects: note: the species declares no photoreceptors: no receptor row\n");
    else
      receptor_setup = session::make_receptor_setup(
          session::load_receptor_inputs(receptor_opts, session::spectra_sidecar(receptor_opts)), *scene.scene);
    struct Toggle {
      std::string name, on_means;
      std::function<void()> on;
    };
    std::vector<Toggle> toggles = {
        {"A/A (baseline vs baseline)", "nothing: both runs are the baseline", [] {}},
        {"texture lookup: nearest", "nearest instead of bilinear", [&] { scene.scene->set_filter(render::TextureFilter::Nearest); }},
        {"texture lookup: filtered", "ray-cone filtered, mip-mapped trilinear",
         [&] { scene.scene->set_filter(render::TextureFilter::Filtered); }},
        {"skydome", "panorama wall + sky gradient for the misses", [&] {
           render::Effects fx = none;
           fx.skydome = true;
           renderer.set_effects(fx);
         }},
        {"per-ommatidium acceptance", "local rule: every ommatidium its own angle (other cones: other rays)",
         [&] { current_eye = &local_eye; }},
        {"sun, Lambert only", "Lambert shading, no shadow rays", [&] {
           render::Effects fx = none;
           fx.sun = sun;
           fx.sun->shadows = false;
           renderer.set_effects(fx);
         }},
        {"sun with shadow rays", "Lambert shading + one shadow ray per lit hit", [&] {
           render::Effects fx = none;
           fx.sun = sun;
           renderer.set_effects(fx);
         }},
        {"haze", "exponential distance haze (2000 m)", [&] {
           render::Effects fx = none;
           fx.haze = render::Haze{};
           renderer.set_effects(fx);
         }},
    };
    if (receptor_setup)
      toggles.push_back({"receptor signals", "3 receptor signals (UV, blue, green) through per-material maps instead of RGB",
                         [&] {
                           render::Effects fx = none;
                           fx.receptors = receptor_setup->passes[0];
                           renderer.set_effects(fx);
                         }});

    baseline();
    const std::size_t rays = eye.size() * static_cast<std::size_t>(sampler.sample_count());
    std::fprintf(stderr, "beeview bench effects: %zu ommatidia x %d %s samples = %zu rays per view, %d pairs per effect\n",
                 eye.size(), sampler.sample_count(), render::to_string(sampler.kind()).c_str(), rays, o->runs);
    auto timed = [&]() {
      const double t0 = now_s();
      renderer.render(*current_eye, sampler, pose);
      return now_s() - t0;
    };
    // The limit: the baseline's rays, traced only.
    const render::Renderer::Rays baseline_rays = renderer.bee_rays(eye, sampler, pose);
    renderer.trace_only(baseline_rays);
    timed();  // warm-up
    std::vector<double> limit_s;
    std::vector<EffectRow> rows;
    for (const Toggle& t : toggles) {
      EffectRow row{t.name, t.on_means, {}, {}, {}};
      t.on();
      timed();  // warm-up of the declared path (mip-maps, caches)
      baseline();
      for (int r = 0; r < o->runs; ++r) {
        // Alternate the order so that drift does not favour one side.
        double off = 0, on = 0;
        if (r % 2 == 0) {
          baseline();
          off = timed();
          t.on();
          on = timed();
        } else {
          baseline();
          t.on();
          on = timed();
          baseline();
          off = timed();
        }
        row.off_s.push_back(off);
        row.on_s.push_back(on);
        row.diff_s.push_back(on - off);
        const double t0 = now_s();
        renderer.trace_only(baseline_rays);
        limit_s.push_back(now_s() - t0);
      }
      baseline();
      const Spread off = spread(row.off_s), on = spread(row.on_s), d = spread(row.diff_s);
      std::fprintf(stderr, "  %-28s off %.4f s, on %.4f s, on - off %+.4f s (pairs %+.4f .. %+.4f)\n", t.name.c_str(),
                   off.median, on.median, d.median, d.min, d.max);
      rows.push_back(std::move(row));
    }
    const Spread lim = spread(limit_s);
    std::vector<double> all_off;
    for (const auto& r : rows) all_off.insert(all_off.end(), r.off_s.begin(), r.off_s.end());
    const Spread base = spread(all_off);

    std::ostringstream md;
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "Scene: %s (%zu triangles); %zu ommatidia x %d %s samples = %zu rays per view; %d threads; %d "
                  "interleaved on/off pairs per effect.\n\n",
                  scene.demo ? "the demo world" : std::filesystem::path(scene.path).filename().string().c_str(),
                  scene.scene->triangle_count(), eye.size(), sampler.sample_count(),
                  render::to_string(sampler.kind()).c_str(), rays, tbb::info::default_concurrency(), o->runs);
    md << buf;
    // Which view and eye (the effects are the rows; the scene's own declarations are not used).
    const std::string setup = session::describe_setup(o->view, scene, pose, eye, false, false);
    md << "Setup: " << setup << ".\n\n";
    std::snprintf(buf, sizeof buf,
                  "Baseline (nothing declared): view %.4f s median (%.4f .. %.4f over all %zu baseline runs); pure "
                  "Embree on the same rays %.4f s (%.4f .. %.4f): ratio limit/view %.3f.\n\n",
                  base.median, base.min, base.max, all_off.size(), lim.median, lim.min, lim.max, lim.median / base.median);
    md << buf;
    md << "| effect | declared means | not declared (s): median (min .. max) | declared (s): median (min .. max) | "
          "cost of declaring: median of pairs (min .. max) |\n|---|---|---|---|---|\n";
    nlohmann::json jrows = nlohmann::json::array();
    for (const auto& r : rows) {
      const Spread off = spread(r.off_s), on = spread(r.on_s), d = spread(r.diff_s);
      std::snprintf(buf, sizeof buf, "| %s | %s | %.4f (%.4f .. %.4f) | %.4f (%.4f .. %.4f) | %+.4f (%+.4f .. %+.4f) = %+.0f %% |\n",
                    r.name.c_str(), r.on_means.c_str(), off.median, off.min, off.max, on.median, on.min, on.max,
                    d.median, d.min, d.max, 100 * d.median / off.median);
      md << buf;
      jrows.push_back({{"effect", r.name}, {"declared_means", r.on_means}, {"off_s", r.off_s}, {"on_s", r.on_s},
                       {"on_minus_off_s", r.diff_s}});
    }
    std::printf("%s", md.str().c_str());
    if (!o->out.empty()) {
      std::filesystem::create_directories(o->out);
      const nlohmann::json j = {{"setup", setup},
                                {"rays_per_view", rays},
                                {"ommatidia", eye.size()},
                                {"samples", sampler.sample_count()},
                                {"sampler", render::to_string(sampler.kind())},
                                {"limit_s", limit_s},
                                {"rows", jrows}};
      write_files_atomic({{o->out + "/effects.md", "# Effects on demand: measured cost\n\n" + md.str(), ""},
                          {o->out + "/effects.json", j.dump(2) + "\n", ""}});
      std::fprintf(stderr, "beeview: wrote %s/effects.md, effects.json\n", o->out.c_str());
    }
  });
}

}  // namespace beeview::app
