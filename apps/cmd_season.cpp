// beeview season: a season of flights as one job (docs/seasons.md): plan it, render
// one shard of it (resumable, atomic), verify that every frame is there.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>

#include <tbb/global_control.h>

#include "beeview/core/atomic_file.h"
#include "beeview/core/input_error.h"
#include "cli_common.h"
#include "beeview/session/season_job.h"

namespace beeview::app {
namespace {

std::string hms(double s) {
  char buf[64];
  const long t = static_cast<long>(s + 0.5);
  if (s < 59.95) {
    std::snprintf(buf, sizeof buf, "%.1f s", s);
    return buf;
  }
  if (t >= 86400)
    std::snprintf(buf, sizeof buf, "%ld d %02ld:%02ld:%02ld", t / 86400, t / 3600 % 24, t / 60 % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  return buf;
}

}  // namespace

void add_season(CLI::App& app) {
  CLI::App* season = app.add_subcommand("season", "A season of flights as one job: plan, render a shard, verify");
  season->require_subcommand(1);
  struct Opts {
    std::string manifest, shard = "0/1";
    long demo_triangles = render::kDefaultDemoTriangles;
    bool demo_triangles_given = false;
    std::optional<long> demo() const { return demo_triangles_given ? std::optional(demo_triangles) : std::nullopt; }
    int calibrate = 3;
    int nodes = 100;
    int threads = 0;
    // season slurm
    int shards = 0, cpus_per_task = 2, max_running = 0;
    std::string partition, time, output, log_dir, job_name, beeview;
    std::vector<std::string> setup;
  };
  auto o = std::make_shared<Opts>();
  auto common = [o](CLI::App* c) {
    c->add_option("manifest", o->manifest, "season manifest (JSON; see docs/seasons.md)")->required()->check(CLI::ExistingFile);
    c->add_option("--demo-triangles", o->demo_triangles, "triangles of the demo terrain (manifests without a scene)")
        ->check(int_in(render::kMinDemoTriangles, render::kMaxDemoTriangles))
        ->each([o](const std::string&) { o->demo_triangles_given = true; })
        ->capture_default_str();
  };

  CLI::App* plan = season->add_subcommand("plan", "Frames per flight and in total, and the estimated wall time");
  common(plan);
  plan->add_option("--calibrate", o->calibrate, "frames rendered per quality to measure the cost per frame (0: none)")
      ->check(int_in(0, 1000))
      ->capture_default_str();
  plan->add_option("--nodes", o->nodes, "also estimate for this many machines like this one")
      ->check(int_in(1, 1000000))
      ->capture_default_str();
  plan->add_option("--shards", o->shards, "also list the shards of an N-task job (items, flights, cost, estimate)")
      ->check(int_in(1, 1'000'000));
  plan->callback([o]() {
    const session::SeasonJob job(o->manifest, o->demo(), stderr_messages());
    const session::Season& season = job.season();
    std::map<std::string, double> seconds_per_frame;
    if (o->calibrate > 0) seconds_per_frame = job.calibrate(o->calibrate);
    std::printf("%-24s %8s %8s %9s %12s\n", "flight", "fps", "frames", "quality", "estimate");
    double total_s = 0;
    for (std::size_t f = 0; f < season.flights.size(); ++f) {
      const auto& fl = season.flights[f];
      const auto it = seconds_per_frame.find(fl.quality);
      const double s = it == seconds_per_frame.end() ? 0 : it->second * job.frames_per_flight()[f];
      std::printf("%-24s %8.4g %8zu %9s %12s\n", fl.name.c_str(), fl.fps, job.frames_per_flight()[f],
                  fl.quality.c_str(), it == seconds_per_frame.end() ? "-" : hms(s).c_str());
      total_s += s;
    }
    std::printf("%-24s %8s %8zu\n", "total", "", job.total_frames());
    for (const auto& [q, s] : seconds_per_frame)
      std::printf("measured: %s %.4f s per frame (%d frames, this machine)\n", q.c_str(), s, o->calibrate);
    if (!seconds_per_frame.empty()) {
      std::printf("estimated wall time: %s on this machine; %s on %d such machines (plus one scene load, %.1f s, per "
                  "shard)\n",
                  hms(total_s).c_str(), hms(total_s / o->nodes).c_str(), o->nodes, job.scene().load_s);
      std::string fc;
      for (const auto& [q, s] : seconds_per_frame) fc += (fc.empty() ? "" : ", ") + ("\"" + q + "\": ") + std::to_string(s);
      std::printf("to balance shards by these measured costs, add to the manifest: \"frame_cost\": {%s}\n", fc.c_str());
    }
    if (o->shards > 0) {
      std::printf("%-8s %8s %8s %12s %12s\n", "shard", "frames", "flights", "cost", "estimate");
      for (int i = 0; i < o->shards; ++i) {
        const std::vector<session::WorkItem> items = job.shard(i, o->shards);
        std::set<std::size_t> flights;
        double cost = 0, s = 0;
        for (const auto& w : items) {
          flights.insert(w.flight);
          cost += w.cost;
          const auto it = seconds_per_frame.find(season.flights[w.flight].quality);
          if (it != seconds_per_frame.end()) s += it->second;
        }
        std::printf("%-8s %8zu %8zu %12.6g %12s\n", (std::to_string(i) + "/" + std::to_string(o->shards)).c_str(),
                    items.size(), flights.size(), cost, seconds_per_frame.empty() ? "-" : hms(s).c_str());
      }
    }
  });

  CLI::App* render_cmd = season->add_subcommand("render", "Render one shard of the season (resumable, atomic frames)");
  common(render_cmd);
  render_cmd->add_option("--shard", o->shard, "i/N: this shard of N, balanced by estimated cost")->capture_default_str();
  render_cmd->add_option("--threads", o->threads, "render threads (0: every core this process may use)")
      ->check(int_in(0, 4096))
      ->capture_default_str();
  render_cmd->callback([o]() {
    int si = 0, sn = 1;
    parse_shard_option(o->shard, si, sn);
    std::unique_ptr<tbb::global_control> threads;
    if (o->threads > 0)
      threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, o->threads);
    const session::SeasonJob job(o->manifest, o->demo(), stderr_messages());
    const auto r = job.render_shard(si, sn, [&](std::size_t done, std::size_t total) {
      if (done % 10 == 0 || done == total)
        std::cerr << "beeview: shard " << o->shard << ": " << done << "/" << total << " frames\n";
    });
    std::printf("shard %s: %zu frames of %zu flights (%zu rendered, %zu already complete), cost %.6g, %.2f s\n",
                o->shard.c_str(), r.items, r.flights, r.rendered, r.kept, r.cost, r.seconds);
  });

  CLI::App* slurm = season->add_subcommand("slurm", "Write a Slurm job-array script: one array task per shard");
  common(slurm);
  slurm->add_option("--shards", o->shards, "number of shards = array tasks (0..N-1)")
      ->required()
      ->check(int_in(1, 1'000'000));
  slurm->add_option("--partition", o->partition, "Slurm partition (default: the cluster's default)");
  slurm->add_option("--cpus-per-task", o->cpus_per_task, "CPUs per array task; also its render threads")
      ->check(int_in(1, 4096))
      ->capture_default_str();
  slurm->add_option("--time", o->time, "time limit per task (minutes, HH:MM:SS, D-HH:MM:SS; default: the partition's)");
  slurm->add_option("--max-running", o->max_running, "at most this many tasks at once (--array=...%K; 0: no limit)")
      ->check(int_in(0, 1'000'000))
      ->capture_default_str();
  slurm->add_option("--setup", o->setup, "a shell line run before the render, e.g. 'module load embree' (repeatable)");
  slurm->add_option("--log-dir", o->log_dir, "folder of the tasks' logs (default: logs/ next to the script)");
  slurm->add_option("--job-name", o->job_name, "Slurm job name (default: beeview-<manifest name>)");
  slurm->add_option("--beeview", o->beeview, "beeview executable the tasks run (default: this one)");
  slurm->add_option("-o,--output", o->output, "the script to write (e.g. job.sbatch)")->check(output_file())->required();
  slurm->callback([o]() {
    namespace fs = std::filesystem;
    const session::SeasonJob l(o->manifest, o->demo(), stderr_messages());  // a bad manifest fails here, not on the cluster
    session::SlurmJob job;
    job.manifest = fs::absolute(o->manifest).lexically_normal().string();
    job.beeview = o->beeview.empty() ? fs::read_symlink("/proc/self/exe").string()
                                     : fs::absolute(o->beeview).lexically_normal().string();
    job.shards = o->shards;
    job.cpus_per_task = o->cpus_per_task;
    job.partition = o->partition;
    job.time = o->time;
    job.max_running = o->max_running;
    job.setup = o->setup;
    if (o->job_name.empty()) {  // beeview-<manifest stem>, or of its folder for a manifest called season.json
      const fs::path m = fs::absolute(o->manifest).lexically_normal();
      job.job_name = "beeview-" + (m.stem() == "season" && m.has_parent_path() ? m.parent_path().filename() : m.stem()).string();
      for (char& c : job.job_name)  // "my season.json" -> beeview-my_season
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '.' && c != '+' && c != '-') c = '_';
    } else {
      job.job_name = o->job_name;
    }
    const fs::path script = fs::absolute(o->output).lexically_normal();
    job.log_dir = (o->log_dir.empty() ? script.parent_path() / "logs" : fs::absolute(o->log_dir)).lexically_normal().string();
    if (o->demo_triangles_given) job.demo_triangles = o->demo_triangles;
    std::string text;
    try {
      text = session::slurm_script(job);
    } catch (const InputError& e) {  // name the option the value came from
      std::string option = e.field();
      std::replace(option.begin(), option.end(), '_', '-');
      throw CLI::ValidationError("--" + option, e.reason());
    }
    fs::create_directories(job.log_dir);  // Slurm does not create it: a task with no log folder fails silently
    write_file_atomic(script.string(), text);
    fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::add);
    const std::size_t total = l.total_frames();
    std::printf("wrote %s: a job array of %d tasks (shards of %zu frames in %zu flights), logs in %s\n"
                "submit it with: sbatch %s\n",
                script.c_str(), o->shards, total, l.frames_per_flight().size(), job.log_dir.c_str(), script.c_str());
    if (static_cast<std::size_t>(o->shards) > total)
      std::printf("note: %d shards for %zu frames: %zu tasks will have nothing to render\n", o->shards, total,
                  o->shards - total);
    if (o->shards > 1001)
      std::printf("note: %d array tasks exceed Slurm's default MaxArraySize (1001); check `scontrol show config | "
                  "grep MaxArraySize` or use fewer shards\n",
                  o->shards);
  });

  CLI::App* verify = season->add_subcommand("verify", "Report every missing or invalid frame; exit 1 if any");
  common(verify);
  verify->callback([o]() {
    const session::SeasonJob job(o->manifest, o->demo(), stderr_messages());
    const auto problems = job.verify();
    for (const auto& p : problems) std::printf("%s: %s\n", p.path.c_str(), p.what.c_str());
    if (!problems.empty())
      throw std::runtime_error("season verify: " + std::to_string(problems.size()) +
                               " missing or invalid frames or sidecars (of " + std::to_string(job.total_frames()) +
                               " frames in " + std::to_string(job.season().flights.size()) + " flights)");
    std::printf("season verify: all %zu frames of %zu flights present and complete\n", job.total_frames(),
                job.season().flights.size());
  });
}

}  // namespace beeview::app
