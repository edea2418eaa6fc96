// A season: many flights rendered as one job (docs/seasons.md). The manifest (JSON)
// lists the flights; the work items (flight, frame) are split into N shards
// balanced by estimated cost, deterministically, so any machine computes the
// same assignment from the manifest alone.
//
// Manifest (paths relative to the manifest's folder):
//   {"scene": "terrain.obj",                        (optional, OBJ, PLY or glTF; default: the demo terrain)
//    "dem": "dem.tif", "ortho": "ortho.tif",        (optional, instead of "scene": a field site
//                                                    from rasters, docs/field-sites.md)
//    "flights": [
//      {"name": "bee12",                            (optional; default: the track file's stem)
//       "track": "tracks/bee12.csv",                (or "demo": the built-in demo flight)
//       "format": "radar",                          (radar, lla, utm, scene; default radar)
//       "fps": 1,                                   (frames per second of track time, (0, 1000])
//       "height_above_ground_m": 2,                 ([0, 10000]; default 2)
//       "quality": "balanced",                      (fast, balanced, accurate; default balanced)
//       "out": "frames/bee12"},                     (output folder; default: the name)
//      ...],
//    "frame_cost": {"fast": 0.023, ...}}            (optional; relative cost of a frame per quality,
//                                                    e.g. seconds measured by `season plan`)
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace beeview::session {

inline constexpr double kMaxHeightAboveGround_m = 10000;

struct SeasonFlight {
  std::string name;
  std::string track;  // resolved path, or "demo"
  std::string format = "radar";
  double fps = 1;
  double height_above_ground_m = 2;
  std::string quality = "balanced";
  std::string out;  // resolved path
  int line = 0;     // line of the flight in the manifest (1-based; 0: unknown), for messages
};

struct Season {
  std::string scene;  // resolved path; empty: the demo terrain (or the DEM)
  std::string dem, ortho;  // resolved paths of a field site's rasters; empty: none
  std::vector<SeasonFlight> flights;
  // Relative cost of one frame per quality (fast, balanced, accurate), which
  // the shards balance: quality_cost(), or the manifest's "frame_cost".
  std::map<std::string, double> frame_cost;
};

// Parses a manifest; relative paths are resolved against base_dir. Throws
// InputError(label, line, field, ...) naming e.g. "flights[2].fps"; names and
// output folders must be unique.
Season parse_season(const std::string& text, const std::string& label, const std::string& base_dir);
Season load_season(const std::string& path);

// Estimated relative cost of one frame at a quality preset, in samples per
// ommatidium: its samples (fast 49, balanced 462, accurate 1024) plus the
// work every frame does whatever the quality (poses, image assembly, PNG
// encoding), worth kFrameOverheadSamples. That constant is the intercept of
// frame time against samples measured with `season plan --calibrate` on the
// demo season (the measurements are in docs/seasons.md). A manifest's
// "frame_cost" replaces the estimate.
inline constexpr double kFrameOverheadSamples = 160;
double quality_cost(const std::string& quality);

// One unit of work: frame `frame` of flight `flight`.
struct WorkItem {
  std::size_t flight, frame;
  double cost;
};

// The items of shard `shard` of `shards` (0 <= shard < shards): the items,
// in flight then frame order, whose cumulative cost midpoint falls in the
// shard's equal share [shard, shard + 1) x total / shards. Contiguous, so a
// shard renders few flights; each shard's cost differs from the mean by at
// most the largest item's cost. Deterministic. Throws InputError for bad
// shard numbers.
std::vector<WorkItem> shard_items(const std::vector<std::size_t>& frames_per_flight,
                                  const std::vector<double>& cost_per_frame, int shard, int shards);

// A Slurm job array that renders a season: one array task per shard.
struct SlurmJob {
  std::string manifest;   // absolute path of the manifest
  std::string beeview;    // absolute path of the beeview executable the tasks run
  int shards = 1;         // N: array indices 0..N-1; passed to every task explicitly
  int cpus_per_task = 2;  // [1, 4096]; also the task's render threads
  std::string partition;  // empty: the cluster's default partition
  std::string time;       // Slurm time limit ("30", "2:00:00", "1-12:00:00"); empty: the partition's default
  std::string job_name;   // [A-Za-z0-9_.+-]+
  std::string log_dir;    // absolute; one log per task, %x-%A_%a.out
  int max_running = 0;    // > 0: at most this many tasks at once (--array=...%K)
  long demo_triangles = 0;          // > 0: passed as --demo-triangles (manifests without a scene)
  std::vector<std::string> setup;   // shell lines run before the render (e.g. "module load embree")
};

// The sbatch script of `job` (bash; #SBATCH --array=0-(N-1), --requeue). Every
// path is quoted for the shell. Throws InputError naming the field
// ("shards", "time", ...) for values Slurm or the shell would reject.
std::string slurm_script(const SlurmJob& job);

}  // namespace beeview::session
