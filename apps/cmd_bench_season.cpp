// beeview bench season: the measured work of each shard of a season (docs/seasons.md).
// Every shard is rendered `repeat` times into fresh scratch folders, one after
// another in one process (rotating the order, so drifts of a shared machine
// spread over the shards); the report gives each shard's median wall time and
// how far the largest lies above the mean.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <set>

#include <nlohmann/json.hpp>

#include "beeview/core/atomic_file.h"
#include "cli_common.h"
#include "beeview/session/season_job.h"

namespace beeview::app {

void add_bench_season(CLI::App& bench) {
  struct Opts {
    std::string manifest, json;
    int shards = 4, repeat = 3;
    long demo_triangles = render::kDefaultDemoTriangles;
    bool demo_triangles_given = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = bench.add_subcommand("season", "Measured work per shard of a season: is the cost-balanced split balanced?");
  cmd->add_option("manifest", o->manifest, "season manifest")->required()->check(CLI::ExistingFile);
  cmd->add_option("--shards", o->shards, "shards")->check(int_in(1, 10000))->capture_default_str();
  cmd->add_option("--repeat", o->repeat, "renders of every shard (median), >= 1")->check(int_in(1, 100))->capture_default_str();
  cmd->add_option("--demo-triangles", o->demo_triangles, "triangles of the demo terrain (manifests without a scene)")
      ->check(int_in(render::kMinDemoTriangles, render::kMaxDemoTriangles))
      ->each([o](const std::string&) { o->demo_triangles_given = true; })
      ->capture_default_str();
  cmd->add_option("--json", o->json, "also write the figures as JSON")->check(output_file());
  cmd->callback([o]() {
    session::SeasonJob job(o->manifest, o->demo_triangles_given ? std::optional(o->demo_triangles) : std::nullopt,
                             stderr_messages());
    const session::ScratchFolder scratch("bench-season");
    std::vector<std::vector<double>> seconds(o->shards);
    std::vector<session::SeasonJob::ShardReport> reports(o->shards);
    for (int r = 0; r < o->repeat; ++r) {
      job.set_output_root(scratch.path() + "/" + std::to_string(r));
      for (int k = 0; k < o->shards; ++k) {
        const int i = (k + r) % o->shards;
        reports[i] = job.render_shard(i, o->shards);
        seconds[i].push_back(reports[i].seconds);
      }
      std::fprintf(stderr, "beeview: bench season: round %d/%d done\n", r + 1, o->repeat);
    }
    std::vector<double> med(o->shards);
    for (int i = 0; i < o->shards; ++i) med[i] = median(seconds[i]);
    double mean = 0;
    for (const double s : med) mean += s / o->shards;
    const double largest = *std::max_element(med.begin(), med.end());
    const double cost_mean = job.total_cost() / o->shards;
    std::printf("season %s: %zu frames in %zu flights, %d shards, %d rounds; %zu ommatidia, %s\n", o->manifest.c_str(),
                job.total_frames(), job.season().flights.size(), o->shards, o->repeat, job.eye().size(),
                job.scene().demo ? "demo terrain" : job.scene().path.c_str());
    std::printf("%-8s %8s %8s %12s %10s %12s %12s\n", "shard", "frames", "flights", "est. cost", "vs mean", "median s",
                "vs mean");
    nlohmann::json shards = nlohmann::json::array();
    for (int i = 0; i < o->shards; ++i) {
      const auto& rep = reports[i];
      std::printf("%-8s %8zu %8zu %12.6g %+9.1f%% %12.3f %+11.1f%%\n",
                  (std::to_string(i) + "/" + std::to_string(o->shards)).c_str(), rep.items, rep.flights, rep.cost,
                  100 * (rep.cost / cost_mean - 1), med[i], 100 * (med[i] / mean - 1));
      shards.push_back({{"shard", i}, {"frames", rep.items}, {"flights", rep.flights}, {"estimated_cost", rep.cost},
                        {"seconds", seconds[i]}, {"median_s", med[i]}});
    }
    const double excess_pct = 100 * (largest / mean - 1);
    std::printf("largest shard: %.3f s, %+.1f %% above the mean of %.3f s (measured work; target <= 15 %%)\n", largest,
                excess_pct, mean);
    if (!o->json.empty()) {
      const nlohmann::json j = {{"manifest", o->manifest},  {"frames", job.total_frames()},
                                {"shards", shards},         {"mean_s", mean},
                                {"largest_s", largest},     {"largest_above_mean_pct", excess_pct},
                                {"frame_cost", job.season().frame_cost}};
      write_file_atomic(o->json, j.dump(2) + "\n");
    }
  });
}

}  // namespace beeview::app
