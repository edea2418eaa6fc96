// A season loaded for work: the manifest, its scene and eye, every flight's
// frame count and estimated cost per frame, and the three jobs on it (render
// a shard, verify, calibrate). Behind `beeview season` and the Python
// package's beeview.season, so both shard and render identically.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "beeview/render/compound_eye.h"
#include "beeview/render/sampler.h"
#include "beeview/session/flight_job.h"
#include "beeview/session/season.h"
#include "beeview/session/messages.h"
#include "beeview/session/view_setup.h"

namespace beeview::session {

// A fresh folder under the system's temporary folder (beeview-<what>.tmp-...),
// created now and removed with everything in it when this goes out of scope.
class ScratchFolder {
 public:
  explicit ScratchFolder(const std::string& what);
  ~ScratchFolder();
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

class SeasonJob {
 public:
  // Loads the manifest, every track (before the scene), the scene and the
  // eye. demo_triangles (--demo-triangles, empty: not given): the demo
  // terrain's size; only for a manifest that names no scene. Throws
  // InputError naming the file and field (and the flight), and OptionError
  // for --demo-triangles with a manifest's own scene. `messages` hears about
  // the demo scene's generation.
  explicit SeasonJob(const std::string& manifest, std::optional<long> demo_triangles = std::nullopt,
                     const MessageSink& messages = {});
  ~SeasonJob();
  SeasonJob(const SeasonJob&) = delete;
  SeasonJob& operator=(const SeasonJob&) = delete;

  const Season& season() const { return season_; }
  const LoadedScene& scene() const { return scene_; }
  const render::CompoundEye& eye() const { return *eye_; }
  const std::vector<std::size_t>& frames_per_flight() const { return frames_; }
  const std::vector<double>& cost_per_frame() const { return costs_; }  // season_.frame_cost of each flight's quality
  std::size_t total_frames() const;
  double total_cost() const;
  // Frame size of every flight (the flight default of 4 px per ommatidium), pixels.
  int frame_width() const;
  int frame_height() const;

  // The work items of shard i of n (shard_items: deterministic, cost-balanced).
  std::vector<WorkItem> shard(int i, int n) const;

  struct ShardReport {
    std::size_t items = 0, flights = 0, rendered = 0, kept = 0;  // kept: already complete on disk
    double cost = 0;       // estimated cost of the shard's items
    double seconds = 0;    // wall time of the loop (not the scene load)
  };
  // Renders the shard's frames that are not complete on disk, atomically;
  // calls progress(done, total) after each item. Throws what FlightJob throws.
  ShardReport render_shard(int i, int n, const std::function<void(std::size_t, std::size_t)>& progress = {}) const;

  struct Problem {
    std::string path;  // a frame or a flight.json
    std::string what;  // "missing", "not a readable image", "640x480, expected 452x524"
    std::string flight;
  };
  // Every missing or invalid frame and sidecar, in flight then frame order.
  std::vector<Problem> verify() const;

  // Seconds per frame of each quality the season uses, measured by rendering
  // the first `frames` (>= 1) frames of its first flight into a ScratchFolder.
  std::map<std::string, double> calibrate(int frames) const;

  // Sends every flight's output to root/<flight name> instead (benchmarks).
  void set_output_root(const std::string& root);

 private:
  Season season_;
  ViewOptions view_;
  LoadedScene scene_;
  std::unique_ptr<render::CompoundEye> eye_;
  std::vector<FlightSpec> specs_;
  std::vector<render::Sampler> samplers_;
  std::vector<std::size_t> frames_;
  std::vector<double> costs_;
};

}  // namespace beeview::session
