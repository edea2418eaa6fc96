// beeview flight: a bee-view movie along a tracked flight. Frames are written
// one by one, atomically, so an interrupted run resumes where it stopped;
// --shard i/n renders every n-th frame so that n processes share the work.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "beeview/core/atomic_file.h"
#include "beeview/geo/track.h"
#include "beeview/core/input_error.h"
#include "beeview/render/renderer.h"
#include "cli_common.h"
#include "view_options_cli.h"
#include "beeview/session/flight_job.h"
#include "subprocess.h"
#include "beeview/session/view_setup.h"

namespace beeview::app {

namespace {
namespace fs = std::filesystem;

class Progress {
 public:
  Progress(std::size_t total) : total_(total), tty_(::isatty(2)), t0_(std::chrono::steady_clock::now()) {}
  void update(std::size_t done, std::size_t rendered) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const double fps = rendered > 0 ? rendered / s : 0;
    const double eta = fps > 0 ? (total_ - done) / fps : 0;
    const int width = 30, filled = total_ ? static_cast<int>(width * done / total_) : width;
    if (!tty_ && done != total_ && done % std::max<std::size_t>(1, total_ / 10) != 0) return;
    std::fprintf(stderr, "%s  [%s%s] %zu/%zu frames, %.1f frames/s, ETA %d:%02d%s", tty_ ? "\r" : "",
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done, total_, fps,
                 static_cast<int>(eta) / 60, static_cast<int>(eta) % 60, tty_ && done != total_ ? "" : "\n");
  }

 private:
  std::size_t total_;
  bool tty_;
  std::chrono::steady_clock::time_point t0_;
};
}  // namespace

void add_flight(CLI::App& app) {
  struct Opts {
    session::ViewOptions view;
    std::string track, format = "radar", out = "flight", movie, tiff, shard = "0/1";
    double fps = 0, height_m = 0;  // FlightSpec's defaults
    CLI::Option* height_opt = nullptr;
    CLI::Option* format_opt = nullptr;
    int ommatidium_px = 0;
    bool no_movie = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "flight",
      "Render a bee-view movie along a track. Without arguments: the demo flight over the demo world, into flight/.");
  // Poses come from the track: no --position, --heading, --direction etc.
  // here; --yaw/--pitch/--roll turn the head relative to the flight direction.
  ViewOptionSet set;
  set.pose = false;
  add_view_options(cmd, o->view, set);
  const session::FlightSpec defaults;
  o->height_m = defaults.height_above_ground_m;
  o->fps = defaults.fps;
  o->ommatidium_px = defaults.ommatidium_px;
  CLI::Option* track = cmd->add_option("--track", o->track, "track CSV with a header (default: the built-in demo flight)")
                           ->check(CLI::ExistingFile);
  o->format_opt = cmd->add_option("--track-format", o->format, "columns: radar = time_s,x_m,y_m[,h_m]; lla = time_s,lat,lon[,h]; "
                                               "utm = time_s,zone,easting_m,northing_m[,h]; scene = time_s,x_m,y_m,z_m")
      ->check(CLI::IsMember(geo::track_format_names()))
      ->needs(track)
      ->capture_default_str();
  o->height_opt = cmd->add_option("--height-above-ground", o->height_m,
                  "fly this many metres above the ground where the track has no height")
      ->check(number_in(0, 10000))
      ->capture_default_str();
  cmd->add_option("--fps", o->fps, "frames per second of track time")->check(number_in(0, 1000, true))->capture_default_str();
  cmd->add_option("--ommatidium-px", o->ommatidium_px, "pixels per ommatidium")->check(int_in(1, 64))->capture_default_str();
  cmd->add_option("--out", o->out, "output folder (frames/, flight.json, flight.mp4)")
      ->check(output_folder())
      ->capture_default_str();
  CLI::Option* movie = cmd->add_option("--movie", o->movie, "MP4 file (default: <out>/flight.mp4; needs the ffmpeg program)");
  cmd->add_flag("--no-movie", o->no_movie, "do not encode an MP4")->excludes(movie);
  cmd->add_option("--tiff", o->tiff, "also write all frames as one multi-page TIFF");
  cmd->add_option("--shard", o->shard, "render only frames k with k % n == i (i/n)")->capture_default_str();
  cmd->callback([o]() {
    int shard_i = 0, shard_n = 1;
    parse_shard_option(o->shard, shard_i, shard_n);
    // --movie and --tiff may name files in --out, which is created below.
    for (const auto& [path, name] : {std::pair{&o->movie, "--movie"}, std::pair{&o->tiff, "--tiff"}}) {
      const std::filesystem::path parent = std::filesystem::path(*path).parent_path();
      if (!path->empty() && !parent.empty() && !std::filesystem::is_directory(parent) &&
          std::filesystem::path(o->out).lexically_normal() != parent.lexically_normal())
        throw CLI::ValidationError(name, "folder '" + parent.string() + "' does not exist (for '" + *path + "')");
    }

    // The track first: bad input is reported before the (slow) scene load.
    session::FlightSpec spec;
    spec.track_text = session::kDemoTrackCsv;
    spec.track_label = session::kDemoTrackLabel;
    if (!o->track.empty()) {
      spec.track_text = read_text_file(o->track);
      spec.track_label = o->track;
    }
    spec.format = o->format;
    spec.fps = o->fps;
    spec.height_above_ground_m = o->height_m;
    spec.ommatidium_px = o->ommatidium_px;
    spec.out = o->out;
    const std::unique_ptr<geo::GeoReference> georef = session::load_georeference(o->view);
    session::check_view_options(o->view, georef.get());
    if (!georef && spec.format != "scene")
      throw CLI::ValidationError("--scene", "a " + spec.format + " track (--track-format " + spec.format +
                                                (o->format_opt->count() ? "" : ", the default") +
                                                ") needs a georeferenced scene, and " + session::georeference_sidecar(o->view) +
                                                " does not exist; for a track in scene coordinates give --track-format scene");
    session::count_flight_frames(spec, georef.get());  // parses the track: errors name its file and line
    if (o->height_opt->count() > 0) {
      bool any_without = false;
      for (const auto& fix : geo::parse_track_csv(spec.track_text, spec.track_label, geo::parse_track_format(spec.format),
                                                  georef.get()))
        any_without = any_without || !fix.has_height;
      if (!any_without)
        throw CLI::ValidationError("--height-above-ground", "every fix of " + spec.track_label +
                                                                " has its own height; the option applies to fixes without one");
    }
    const render::Sampler sampler = session::make_sampler(o->view);
    const render::CompoundEye eye = session::make_eye(o->view, stderr_messages());
    const session::LoadedScene scene = session::load_scene(o->view, stderr_messages());
    for (const std::string& w : scene.scene->warnings()) std::cerr << "beeview: warning: " << w << "\n";
    for (const std::string& n : scene.notes) std::cerr << "beeview: note: " << n << "\n";
    const session::FlightJob job(spec, scene, eye, sampler, o->view);
    for (const std::string& n : job.notes()) std::cerr << "beeview: warning: " << n << "\n";

    render::Renderer renderer(*scene.scene);
    session::configure_renderer(renderer, scene);
    std::vector<std::size_t> mine;
    for (std::size_t k = static_cast<std::size_t>(shard_i); k < job.frame_count(); k += static_cast<std::size_t>(shard_n))
      mine.push_back(k);
    std::cerr << "beeview: " << job.frame_count() << " frames (" << job.duration_s() << " s at " << o->fps
              << " fps); this run: " << mine.size() << " (shard " << o->shard << ")\n";
    Progress progress(mine.size());
    std::size_t done = 0, rendered = 0;
    for (std::size_t k : mine) {
      if (!job.frame_done(k)) {  // missing (or not a complete frame)
        job.render_frame(renderer, k);
        ++rendered;
      }
      progress.update(++done, rendered);
    }
    std::cerr << "beeview: rendered " << rendered << " frames, kept " << (done - rendered) << " already complete\n";

    if (!job.complete()) {
      std::cerr << "beeview: frames written; the movie is made when every shard has finished\n";
      return;
    }
    const std::vector<std::string> all = job.frame_paths();
    const fs::path out_dir(o->out), frames_dir = out_dir / "frames";
    if (!o->no_movie) {
      const std::string movie = o->movie.empty() ? (out_dir / "flight.mp4").string() : o->movie;
      char rate[32];
      std::snprintf(rate, sizeof rate, "%.9g", o->fps);
      write_via_temporary(movie, [&](const std::string& tmp) {
        run_program({"ffmpeg", "-nostdin", "-y", "-loglevel", "error", "-framerate", rate, "-i",
                     (frames_dir / "frame_%06d.png").string(), "-frames:v", std::to_string(all.size()), "-c:v",
                     "libx264", "-pix_fmt", "yuv420p", "-vf",
                     "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-f", "mp4", tmp},
                    "ffmpeg (apt-get install ffmpeg) encoding " + movie);
      });
      std::cerr << "beeview: wrote " << movie << "\n";
    }
    if (!o->tiff.empty()) {
      render::write_multipage_tiff(all, o->tiff);
      std::cerr << "beeview: wrote " << o->tiff << " (" << all.size() << " pages)\n";
    }
  });
}

}  // namespace beeview::app
