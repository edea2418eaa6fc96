// beeview flight: a bee-view movie along a tracked flight. Frames are written
// one by one, atomically, so an interrupted run resumes where it stopped;
// --shard i/n renders every n-th frame so that n processes share the work.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "beeview/atomic_file.h"
#include "beeview/geo/track.h"
#include "beeview/input_error.h"
#include "beeview/render/renderer.h"
#include "subprocess.h"
#include "view_setup.h"

namespace beeview::app {

extern const char* const kDemoTrackCsv;

namespace {
namespace fs = std::filesystem;

std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string frame_name(std::size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%06zu.png", k);
  return buf;
}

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
    ViewOptions view;
    std::string track, format = "radar", out = "flight", movie, tiff, shard = "0/1";
    double fps = 10;
    int ommatidium_px = 4;
    bool no_movie = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "flight",
      "Render a bee-view movie along a track. Without arguments: the demo flight over the demo world, into flight/.");
  add_view_options(cmd, o->view);
  cmd->add_option("--track", o->track, "track CSV with a header (default: the built-in demo flight)")->check(CLI::ExistingFile);
  cmd->add_option("--track-format", o->format, "columns: radar = time_s,x_m,y_m[,h_m]; lla = time_s,lat,lon[,h]; "
                                               "utm = time_s,zone,easting_m,northing_m[,h]; scene = time_s,x_m,y_m,z_m")
      ->check(CLI::IsMember({"radar", "lla", "utm", "scene"}))
      ->capture_default_str();
  cmd->add_option("--fps", o->fps, "frames per second of track time")->capture_default_str();
  cmd->add_option("--ommatidium-px", o->ommatidium_px, "pixels per ommatidium")->capture_default_str();
  cmd->add_option("--out", o->out, "output folder (frames/, flight.json, flight.mp4)")->capture_default_str();
  cmd->add_option("--movie", o->movie, "MP4 file (default: <out>/flight.mp4; needs the ffmpeg program)");
  cmd->add_flag("--no-movie", o->no_movie, "do not encode an MP4");
  cmd->add_option("--tiff", o->tiff, "also write all frames as one multi-page TIFF");
  cmd->add_option("--shard", o->shard, "render only frames k with k % n == i (i/n)")->capture_default_str();
  cmd->callback([o]() {
    int shard_i = 0, shard_n = 1, used = 0;
    if (std::sscanf(o->shard.c_str(), "%d/%d%n", &shard_i, &shard_n, &used) != 2 ||
        used != static_cast<int>(o->shard.size()) || shard_n < 1 || shard_i < 0 || shard_i >= shard_n)
      throw CLI::ValidationError("--shard", "must be i/n with 0 <= i < n");
    // Tracks without heights fly --height-above-ground metres above the ground (default 2 m).
    const double flight_height_m = o->view.height_above_ground_m >= 0 ? o->view.height_above_ground_m : 2.0;
    if (o->ommatidium_px < 1 || o->ommatidium_px > 64) throw CLI::ValidationError("--ommatidium-px", "must be in [1, 64]");

    // The track first: bad input is reported before the (slow) scene load.
    std::string track_text = kDemoTrackCsv, track_label = "<built-in demo flight>";
    if (!o->track.empty()) {
      track_text = read_text_file(o->track);
      track_label = o->track;
    }
    const geo::TrackFormat format = geo::parse_track_format(o->format);
    const render::Sampler sampler = make_sampler(o->view);
    const render::CompoundEye eye = make_eye(o->view);
    const LoadedScene scene = load_scene(o->view);
    const geo::GeoReference* georef = scene.georef.get();
    const auto fixes = geo::parse_track_csv(track_text, track_label, format, georef);
    const Eigen::Vector3d up = georef ? georef->up() : Eigen::Vector3d(0, 1, 0);
    const Eigen::Vector3d north = georef ? georef->direction_from_heading(0) : Eigen::Vector3d(0, 0, -1);
    const geo::FlightPath path(fixes, up, north);
    const std::vector<double> times = path.frame_times(o->fps);

    // Poses of all frames (every shard computes the same list).
    std::vector<geo::PathPoint> points;
    std::vector<render::Pose> poses;
    double last_ground = scene.scene->bounds_min().dot(up);
    for (geo::PathPoint p : path.poses(times)) {
      Eigen::Vector3d pos = p.scene_m;
      if (!p.has_height) {
        const Eigen::Vector3d above = pos - pos.dot(up) * up + (highest_along(*scene.scene, up) + 10) * up;
        const auto d = scene.scene->distance(above, -up);
        if (d) last_ground = above.dot(up) - *d;
        pos = pos - pos.dot(up) * up + (last_ground + flight_height_m) * up;
      }
      p.scene_m = pos;
      render::Pose pose;
      pose.set_position(pos);
      const double a = p.heading_deg * 3.14159265358979323846 / 180;
      const Eigen::Vector3d east = north.cross(up);
      pose.set_direction(std::cos(a) * north + std::sin(a) * east, up);
      points.push_back(p);
      poses.push_back(pose);
    }

    const fs::path out_dir(o->out), frames_dir = out_dir / "frames";
    fs::create_directories(frames_dir);
    // Before the frames on disk are counted for resuming (atomic writes sweep
    // each folder too, but only at their first write).
    remove_stale_temporaries(frames_dir.string());
    remove_stale_temporaries(out_dir.string());

    // The sidecar: every setting, the track's checksum, every frame's pose.
    nlohmann::json frames = nlohmann::json::array();
    for (std::size_t k = 0; k < points.size(); ++k) {
      const auto& p = points[k];
      nlohmann::json f = {{"index", k},
                          {"file", "frames/" + frame_name(k)},
                          {"time_s", p.time_s},
                          {"scene_m", {p.scene_m.x(), p.scene_m.y(), p.scene_m.z()}},
                          {"heading_deg", p.heading_deg}};
      if (georef) {
        const auto lla = georef->lla_from_scene(p.scene_m);
        f["lat_deg"] = lla.lat_deg, f["lon_deg"] = lla.lon_deg, f["height_m"] = lla.height_m;
      }
      frames.push_back(f);
    }
    char checksum[32];
    std::snprintf(checksum, sizeof checksum, "%016llx", static_cast<unsigned long long>(fnv1a64(track_text)));
    // The eye's identity: every ommatidium's direction, acceptance and ray
    // origin (a different eye of the same size must not resume these frames).
    std::string eye_bytes;
    for (int side = 0; side < 2; ++side) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "offset %.17g %.17g %.17g\n", eye.offset_m(side).x(), eye.offset_m(side).y(),
                    eye.offset_m(side).z());
      eye_bytes += buf;
      for (const auto& om : eye.ommatidia(side)) {
        std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g %.17g %.17g\n", om.azimuth_deg, om.elevation_deg,
                      om.acceptance_deg, om.origin_m.x(), om.origin_m.y(), om.origin_m.z());
        eye_bytes += buf;
      }
    }
    char eye_checksum[32];
    std::snprintf(eye_checksum, sizeof eye_checksum, "%016llx",
                  static_cast<unsigned long long>(fnv1a64(eye_bytes)));
    const nlohmann::json sidecar = {
        {"beeview", "0.1.0"},
        {"track", track_label},
        {"track_format", o->format},
        {"track_fnv1a64", checksum},
        {"scene", scene.path},
        {"fps", o->fps},
        {"frame_count", points.size()},
        {"height_above_ground_m", flight_height_m},
        {"samples", sampler.sample_count()},
        {"sampler", render::to_string(sampler.kind())},
        {"ommatidia", eye.size()},
        {"eye_fnv1a64", eye_checksum},
        {"eye_file", o->view.eye_file},
        {"eye_csv", o->view.eye_csv},
        {"ommatidium_px", o->ommatidium_px},
        {"skydome", scene.skydome != nullptr},
        {"frames", frames}};
    // Frames already in the folder must come from this very flight (same
    // settings, track and poses): otherwise resuming would mix two movies.
    const std::string sidecar_path = (out_dir / "flight.json").string();
    if (fs::exists(sidecar_path)) {
      std::ifstream in(sidecar_path);
      nlohmann::json old;
      try {
        in >> old;
      } catch (const std::exception&) {
        old = nullptr;
      }
      if (old != sidecar)
        throw InputError(sidecar_path, 0, "",
                         "the output folder holds frames of a different flight or settings; use another --out or delete it");
    }
    write_file_atomic(sidecar_path, sidecar.dump(1) + "\n");

    render::Renderer renderer(*scene.scene);
    configure_renderer(renderer, scene);
    const int w = eye.image_width(o->ommatidium_px), h = eye.image_height(o->ommatidium_px);
    std::vector<std::size_t> mine;
    for (std::size_t k = static_cast<std::size_t>(shard_i); k < points.size(); k += static_cast<std::size_t>(shard_n))
      mine.push_back(k);
    std::cerr << "beeview: " << points.size() << " frames (" << times.size() / o->fps << " s at " << o->fps
              << " fps); this run: " << mine.size() << " (shard " << o->shard << ")\n";
    Progress progress(mine.size());
    std::size_t done = 0, rendered = 0;
    for (std::size_t k : mine) {
      const std::string file = (frames_dir / frame_name(k)).string();
      if (render::image_size(file) != std::make_pair(w, h)) {  // missing (or not a complete frame)
        render::write_image(eye.paint(renderer.render(eye, sampler, poses[k]), o->ommatidium_px), file);
        ++rendered;
      }
      progress.update(++done, rendered);
    }

    // Movie and TIFF once every frame exists (with shards: the last one to finish).
    std::vector<std::string> all;
    for (std::size_t k = 0; k < points.size(); ++k) all.push_back((frames_dir / frame_name(k)).string());
    const bool complete = std::all_of(all.begin(), all.end(), [&](const std::string& f) {
      return render::image_size(f) == std::make_pair(w, h);
    });
    if (!complete) {
      std::cerr << "beeview: frames written; the movie is made when every shard has finished\n";
      return;
    }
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
