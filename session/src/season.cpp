#include "beeview/session/season.h"

#include <cmath>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>

#include "beeview/core/input_error.h"
#include "beeview/render/quality.h"
#include "beeview/core/json_reader.h"
#include "beeview/geo/track.h"

namespace beeview::session {
namespace {
namespace fs = std::filesystem;

std::string resolve(const std::string& path, const std::string& base_dir) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(base_dir) / path).lexically_normal().string();
}

// A string member that must not be empty, or `fallback` when absent.
std::string nonempty_string_or(const JsonObject& obj, const char* key, const std::string& fallback) {
  if (!obj.has(key)) return fallback;
  const std::string v = obj.string(key);
  if (v.empty()) obj.fail(key, "must be a non-empty string");
  return v;
}

void require_one_of(const JsonObject& obj, const char* key, const std::string& value,
                    const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& n : names) {
    if (value == n) return;
    list += (list.empty() ? "" : ", ") + n;
  }
  obj.fail(key, "must be one of " + list + ", not '" + value + "'");
}

}  // namespace

Season parse_season(const std::string& text, const std::string& label, const std::string& base_dir) {
  const JsonReader doc(text, label);
  const JsonObject root = doc.root({"scene", "dem", "ortho", "flights", "frame_cost"}, "a season manifest");
  Season season;
  const std::vector<std::string> qualities = render::quality_names();
  for (const std::string& q : qualities) season.frame_cost[q] = quality_cost(q);
  season.scene = resolve(nonempty_string_or(root, "scene", ""), base_dir);
  season.dem = resolve(nonempty_string_or(root, "dem", ""), base_dir);
  season.ortho = resolve(nonempty_string_or(root, "ortho", ""), base_dir);
  if (!season.scene.empty() && !season.dem.empty()) root.fail("dem", "is the scene: give either \"scene\" or \"dem\"");
  if (!season.ortho.empty() && season.dem.empty()) root.fail("ortho", "drapes an orthophoto on a DEM: it needs \"dem\"");
  if (!root.has("flights")) root.fail("flights", "must be a non-empty list of flights");
  const JsonArray flights = root.array("flights", "non-empty list of flights");
  if (flights.empty()) root.fail("flights", "must be a non-empty list of flights");
  std::set<std::string> names, outs;
  for (std::size_t i = 0; i < flights.size(); ++i) {
    const JsonObject f = flights.object(i, {"name", "track", "format", "fps", "height_above_ground_m", "quality", "out"});
    SeasonFlight fl;
    fl.line = f.line();
    if (!f.has("track")) f.fail("track", "missing (a track CSV, or \"demo\")");
    const std::string track = nonempty_string_or(f, "track", "");
    fl.track = track == "demo" ? track : resolve(track, base_dir);
    fl.name = nonempty_string_or(f, "name", track == "demo" ? "demo" : fs::path(track).stem().string());
    if (fl.name.find('/') != std::string::npos || fl.name == "." || fl.name == "..")
      f.fail("name", "must not contain '/' or be '.' or '..'");
    fl.format = nonempty_string_or(f, "format", fl.format);
    require_one_of(f, "format", fl.format, geo::track_format_names());
    fl.fps = f.number_or("fps", fl.fps);
    if (!(fl.fps > 0) || fl.fps > 1000) f.fail("fps", "must be in (0, 1000] frames per second");
    fl.height_above_ground_m = f.number_or("height_above_ground_m", fl.height_above_ground_m);
    if (fl.height_above_ground_m < 0 || fl.height_above_ground_m > kMaxHeightAboveGround_m)
      f.fail("height_above_ground_m", "must be in [0, 10000] m");
    fl.quality = nonempty_string_or(f, "quality", fl.quality);
    require_one_of(f, "quality", fl.quality, qualities);
    fl.out = resolve(nonempty_string_or(f, "out", fl.name), base_dir);
    if (!names.insert(fl.name).second) f.fail("name", "'" + fl.name + "' is used twice");
    // One folder however it is spelled ("o", "o/", "./o", through a symbolic link).
    std::error_code ec;
    fs::path same = fs::weakly_canonical(fs::absolute(fl.out), ec);
    if (ec) same = fs::absolute(fl.out).lexically_normal();
    if (!same.has_filename()) same = same.parent_path();
    if (!outs.insert(same.string()).second) f.fail("out", "folder '" + fl.out + "' is used by another flight");
    season.flights.push_back(std::move(fl));
  }
  // Measured costs replace the defaults as a set: every quality the flights use, in one unit.
  if (root.has("frame_cost")) {
    const JsonObject fc = root.object("frame_cost", qualities);
    for (const auto& fl : season.flights)
      if (!fc.has(fl.quality.c_str())) fc.fail(fl.quality.c_str(), "missing (flights use this quality)");
    for (auto& [q, c] : season.frame_cost) {
      c = fc.number_or(q.c_str(), c);
      if (!(c > 0) || c > 1e12) fc.fail(q.c_str(), "must be in (0, 1e12]");
    }
  }
  return season;
}

Season load_season(const std::string& path) {
  const std::string base = fs::path(path).parent_path().string();
  return parse_season(read_text_file(path), path, base.empty() ? "." : base);
}

double quality_cost(const std::string& quality) {
  return render::quality_preset(quality).requested_samples + kFrameOverheadSamples;
}

std::vector<WorkItem> shard_items(const std::vector<std::size_t>& frames_per_flight,
                                  const std::vector<double>& cost_per_frame, int shard, int shards) {
  if (shards < 1 || shard < 0 || shard >= shards)
    throw InputError("", 0, "shard", "must be i/N with 0 <= i < N");
  if (frames_per_flight.size() != cost_per_frame.size())
    throw InputError("", 0, "cost_per_frame", "one cost per flight expected");
  double total = 0;
  for (std::size_t f = 0; f < frames_per_flight.size(); ++f) {
    if (!std::isfinite(cost_per_frame[f]) || !(cost_per_frame[f] > 0))
      throw InputError("", 0, "cost_per_frame", "must be finite and > 0");
    total += cost_per_frame[f] * static_cast<double>(frames_per_flight[f]);
  }
  const double lo = total * shard / shards, hi = total * (shard + 1) / shards;
  std::vector<WorkItem> out;
  double before = 0;  // cost of all items before the current one
  for (std::size_t f = 0; f < frames_per_flight.size(); ++f) {
    const double c = cost_per_frame[f];
    // Items of this flight whose midpoint before + (k + 0.5) c lies in [lo, hi).
    const double n = static_cast<double>(frames_per_flight[f]);
    const double k0 = std::max(0.0, std::ceil((lo - before) / c - 0.5));
    const double k1 = std::min(n, std::ceil((hi - before) / c - 0.5));
    // The last shard takes everything up to the end (rounding of hi).
    const double end = shard == shards - 1 ? n : k1;
    for (double k = k0; k < end; ++k) out.push_back({f, static_cast<std::size_t>(k), c});
    before += c * n;
  }
  return out;
}

namespace {

// 'text' for bash: single quotes, each ' as '\''.
std::string shell_quote(const std::string& text) {
  std::string q = "'";
  for (const char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

void require_absolute(const std::string& path, const char* field) {
  if (!fs::path(path).is_absolute()) throw InputError("", 0, field, "must be an absolute path, not '" + path + "'");
  if (path.find_first_of("\n\r") != std::string::npos) throw InputError("", 0, field, "must not contain a line break");
}

}  // namespace

std::string slurm_script(const SlurmJob& job) {
  require_absolute(job.manifest, "manifest");
  require_absolute(job.beeview, "beeview");
  require_absolute(job.log_dir, "log_dir");
  // sbatch parses #SBATCH lines itself: # starts a comment, quotes and \ escape, % is a file-name pattern.
  if (job.log_dir.find_first_of(" \t%#\"'\\") != std::string::npos)
    throw InputError("", 0, "log_dir", "must not contain spaces or any of % # \" ' \\, not '" + job.log_dir + "'");
  if (job.shards < 1 || job.shards > 1'000'000) throw InputError("", 0, "shards", "must be in [1, 1000000]");
  if (job.cpus_per_task < 1 || job.cpus_per_task > 4096)
    throw InputError("", 0, "cpus_per_task", "must be in [1, 4096]");
  if (job.max_running < 0) throw InputError("", 0, "max_running", "must be >= 0");
  if (job.demo_triangles < 0) throw InputError("", 0, "demo_triangles", "must be >= 0");
  static const std::regex name_re("[A-Za-z0-9_.+-]+"), partition_re("[A-Za-z0-9_.-]+(,[A-Za-z0-9_.-]+)*"),
      time_re("[0-9]+(:[0-9]{1,2}){0,2}|[0-9]+-[0-9]{1,2}(:[0-9]{1,2}){0,2}|UNLIMITED|INFINITE");
  if (!std::regex_match(job.job_name, name_re))
    throw InputError("", 0, "job_name", "must be letters, digits and _ . + -, not '" + job.job_name + "'");
  if (!job.partition.empty() && !std::regex_match(job.partition, partition_re))
    throw InputError("", 0, "partition", "must be a partition name (or a comma-separated list), not '" + job.partition + "'");
  if (!job.time.empty() && !std::regex_match(job.time, time_re))
    throw InputError("", 0, "time",
                     "must be a Slurm time limit (minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS), not '" +
                         job.time + "'");
  for (const auto& line : job.setup)
    if (line.find_first_of("\n\r") != std::string::npos) throw InputError("", 0, "setup", "one line per entry");

  const std::string n = std::to_string(job.shards);
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# A Slurm job array written by `beeview season slurm` (docs/seasons.md): array task i renders\n"
    << "# shard i/" << n << " of the season " << job.manifest << ".\n"
    << "# Submit: sbatch THIS_FILE. Re-run one shard: sbatch --array=i THIS_FILE (the shard count is\n"
    << "# fixed here, not read from SLURM_ARRAY_TASK_COUNT). A task that is killed, preempted or\n"
    << "# requeued starts again and renders only the frames that are still missing.\n"
    << "#SBATCH --job-name=" << job.job_name << "\n"
    << "#SBATCH --array=0-" << job.shards - 1 << (job.max_running > 0 ? "%" + std::to_string(job.max_running) : "")
    << "\n"
    << "#SBATCH --requeue\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << job.cpus_per_task << "\n";
  if (!job.partition.empty()) s << "#SBATCH --partition=" << job.partition << "\n";
  if (!job.time.empty()) s << "#SBATCH --time=" << job.time << "\n";
  // #SBATCH lines are not shell: no quoting; sbatch takes the rest of the line.
  s << "#SBATCH --output=" << job.log_dir << "/%x-%A_%a.out\n"
    << "set -euo pipefail\n";
  for (const auto& line : job.setup) s << line << "\n";
  s << "SHARDS=" << n << "\n"
    << ": \"${SLURM_ARRAY_TASK_ID:?run this script with sbatch (it is a job array)}\"\n"
    << "exec " << shell_quote(job.beeview) << " season render " << shell_quote(job.manifest)
    << " --shard \"${SLURM_ARRAY_TASK_ID}/${SHARDS}\" --threads \"${SLURM_CPUS_PER_TASK:-" << job.cpus_per_task << "}\"";
  if (job.demo_triangles > 0) s << " --demo-triangles " << job.demo_triangles;
  s << "\n";
  return s.str();
}

}  // namespace beeview::session
