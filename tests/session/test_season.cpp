// Seasons (docs/seasons.md): the manifest and the balanced, deterministic sharding.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <set>

#include "beeview/core/input_error.h"
#include "beeview/session/season.h"
#include "test_util.h"

using beeview::session::parse_season;
using beeview::session::quality_cost;
using beeview::session::Season;
using beeview::session::shard_items;
using beeview::session::WorkItem;

TEST(Season, ParsesAManifestWithDefaultsAndResolvesPaths) {
  const Season s = parse_season(R"({"scene": "terrain/scene.obj", "flights": [
      {"track": "tracks/bee12.csv", "fps": 2.5},
      {"name": "demo-fast", "track": "demo", "quality": "fast", "height_above_ground_m": 1.5,
       "format": "scene", "out": "/data/out/df"}]})",
                                "season.json", "/seasons/2013");
  EXPECT_EQ(s.scene, "/seasons/2013/terrain/scene.obj");
  ASSERT_EQ(s.flights.size(), 2u);
  const auto& a = s.flights[0];
  EXPECT_EQ(a.name, "bee12");
  EXPECT_EQ(a.track, "/seasons/2013/tracks/bee12.csv");
  EXPECT_EQ((std::vector<std::string>{a.format, a.quality, a.out}),
            (std::vector<std::string>{"radar", "balanced", "/seasons/2013/bee12"}));
  EXPECT_EQ(a.fps, 2.5);
  EXPECT_EQ(a.height_above_ground_m, 2.0);
  const auto& b = s.flights[1];
  EXPECT_EQ((std::vector<std::string>{b.name, b.track, b.format, b.quality, b.out}),
            (std::vector<std::string>{"demo-fast", "demo", "scene", "fast", "/data/out/df"}));
  EXPECT_EQ(b.fps, 1.0);
  EXPECT_EQ(b.height_above_ground_m, 1.5);
  EXPECT_EQ(parse_season(R"({"flights": [{"track": "demo"}]})", "s.json", ".").scene, "");  // the demo terrain
}

TEST(Season, BadManifestsNameTheFileAndField) {
  auto message = [](const std::string& text) {
    return beeview::test::error_message([&] { parse_season(text, "season.json", "/s"); });
  };
  EXPECT_EQ(message(R"({"flights": [{"track": "a.csv", "fps": 0}]})"),
            "season.json:1: flights[0].fps: must be in (0, 1000] frames per second");
  // The line is the misspelt key's.
  EXPECT_EQ(message("{\"flights\": [\n  {\"track\": \"a.csv\"},\n  {\"track\": \"b.csv\",\n   \"quailty\": \"fast\"}]}"),
            "season.json:4: flights[1].quailty: unknown key (known keys: name, track, format, fps, height_above_ground_m, "
            "quality, out)");
  EXPECT_EQ(message(R"({"flights": [{"track": "x/a.csv"}, {"track": "y/a.csv"}]})"),
            "season.json:1: flights[1].name: 'a' is used twice");
  EXPECT_EQ(message(R"({"flights": [{"track": "a.csv", "out": "o"}, {"track": "b.csv", "out": "o"}]})"),
            "season.json:1: flights[1].out: folder '/s/o' is used by another flight");
  EXPECT_EQ(message(R"({"flights": [{"fps": 1}]})"), "season.json:1: flights[0].track: missing (a track CSV, or \"demo\")");
  EXPECT_EQ(message(R"({"flights": [{"track": "a.csv", "quality": "best"}]})"),
            "season.json:1: flights[0].quality: must be one of fast, balanced, accurate, not 'best'");
  EXPECT_EQ(message(R"({"flights": [{"track": "a.csv", "format": "gps"}]})"),
            "season.json:1: flights[0].format: must be one of radar, lla, utm, scene, not 'gps'");
  EXPECT_EQ(message(R"({"flights": [{"track": "a.csv", "height_above_ground_m": -1}]})"),
            "season.json:1: flights[0].height_above_ground_m: must be in [0, 10000] m");
  EXPECT_EQ(message(R"({"flights": [{"track": "a.csv", "fps": "fast"}]})"), "season.json:1: flights[0].fps: must be a number, got string");
  EXPECT_EQ(message(R"({"flights": []})"), "season.json:1: flights: must be a non-empty list of flights");
  EXPECT_EQ(message(R"([1, 2])"), "season.json:1: a season manifest must be a JSON object, got array");
  EXPECT_EQ(message("{\"flights\": [\n{\"track\": \"a.csv\",}]}").substr(0, 29), "season.json:2: invalid JSON: ");
}

namespace {
// Every shard of a season, and checks that together they hold every item once.
std::vector<std::vector<WorkItem>> all_shards(const std::vector<std::size_t>& frames, const std::vector<double>& cost,
                                              int n) {
  std::vector<std::vector<WorkItem>> shards;
  std::vector<std::pair<std::size_t, std::size_t>> seen;
  for (int i = 0; i < n; ++i) {
    shards.push_back(shard_items(frames, cost, i, n));
    for (const auto& w : shards.back()) seen.push_back({w.flight, w.frame});
  }
  std::vector<std::pair<std::size_t, std::size_t>> expected;
  for (std::size_t f = 0; f < frames.size(); ++f)
    for (std::size_t k = 0; k < frames[f]; ++k) expected.push_back({f, k});
  EXPECT_EQ(seen, expected) << "the shards, in order, are the items in flight and frame order, each once";
  return shards;
}
double cost_of(const std::vector<WorkItem>& items) {
  return std::accumulate(items.begin(), items.end(), 0.0, [](double s, const WorkItem& w) { return s + w.cost; });
}
}  // namespace

TEST(Season, ShardsPartitionEveryItemExactlyOnceInOrder) {
  const std::vector<std::vector<std::size_t>> frame_sets = {{1}, {7, 0, 3}, {100, 1, 1, 1}, {60, 60, 60}, {1000, 3}};
  for (const auto& frames : frame_sets)
    for (const std::vector<double>& cost : {std::vector<double>(frames.size(), 1.0), std::vector<double>(frames.size(), 441.0)})
      for (int n : {1, 2, 3, 4, 7, 16, 200}) all_shards(frames, cost, n);
  const std::vector<std::size_t> frames = {13, 400, 27};
  const std::vector<double> mixed = {quality_cost("fast"), quality_cost("balanced"), quality_cost("accurate")};
  for (int n : {1, 4, 9, 64}) all_shards(frames, mixed, n);
}

// Balanced by estimated cost: one long flight and several short ones at
// different qualities; the largest shard is within 15 % of the
// mean (the bound is one item: here 1024 / (total / 4)).
TEST(Season, OneLongAndSeveralShortFlightsAreBalancedByCost) {
  const std::vector<std::size_t> frames = {1500, 40, 25, 60, 35, 20};
  const std::vector<double> cost = {441, 49, 1024, 441, 49, 1024};
  for (int n : {2, 4, 8, 32}) {
    const auto shards = all_shards(frames, cost, n);
    double total = 0, largest = 0;
    for (const auto& s : shards) {
      total += cost_of(s);
      largest = std::max(largest, cost_of(s));
    }
    const double mean = total / n;
    EXPECT_LE(largest, mean + 1024) << n;  // at most one item above the mean
    EXPECT_LE(largest / mean, 1.15) << n;
  }
  // Contiguous: the first shard starts with the long flight, the last one ends with the last flight.
  const auto four = all_shards(frames, cost, 4);
  EXPECT_EQ(four[0].front().flight, 0u);
  EXPECT_EQ(four[3].back().flight, 5u);
}

TEST(Season, TheAssignmentIsDeterministic) {
  const std::vector<std::size_t> frames = {123, 4, 56};
  const std::vector<double> cost = {441, 49, 1024};
  for (int i = 0; i < 5; ++i) {
    const auto a = shard_items(frames, cost, i, 5), b = shard_items(frames, cost, i, 5);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_TRUE(a[k].flight == b[k].flight && a[k].frame == b[k].frame);
  }
  EXPECT_EQ(beeview::test::error_message([&] { shard_items(frames, cost, 5, 5); }), "shard: must be i/N with 0 <= i < N");
  EXPECT_EQ(beeview::test::error_message([&] { shard_items(frames, {441, 0, 1}, 0, 2); }),
            "cost_per_frame: must be finite and > 0");
}

TEST(Season, SlurmScriptIsAJobArrayWithTheShardCountFixedAndQuotedPaths) {
  beeview::session::SlurmJob job;
  job.manifest = "/lab/season 2013/it's.json";
  job.beeview = "/opt/beeview/bin/beeview";
  job.log_dir = "/scratch/logs";
  job.shards = 100;
  job.cpus_per_task = 8;
  job.partition = "cpu";
  job.time = "1-12:00:00";
  job.job_name = "beeview-2013";
  job.max_running = 20;
  job.setup = {"module load embree"};
  const std::string s = beeview::session::slurm_script(job);
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
  for (const char* line : {"#SBATCH --job-name=beeview-2013\n", "#SBATCH --array=0-99%20\n", "#SBATCH --requeue\n",
                           "#SBATCH --cpus-per-task=8\n", "#SBATCH --partition=cpu\n", "#SBATCH --time=1-12:00:00\n",
                           "#SBATCH --output=/scratch/logs/%x-%A_%a.out\n", "\nmodule load embree\n", "\nSHARDS=100\n",
                           "exec '/opt/beeview/bin/beeview' season render '/lab/season 2013/it'\\''s.json' --shard "
                           "\"${SLURM_ARRAY_TASK_ID}/${SHARDS}\" --threads \"${SLURM_CPUS_PER_TASK:-8}\"\n"})
    EXPECT_NE(s.find(line), std::string::npos) << line << "\n" << s;
  EXPECT_EQ(s.find("SLURM_ARRAY_TASK_COUNT}"), std::string::npos);  // N is never read from the submission
  EXPECT_EQ(s.find("--demo-triangles"), std::string::npos);
  job.partition = job.time = "";
  job.max_running = 0;
  job.demo_triangles = 20000;
  const std::string t = beeview::session::slurm_script(job);
  EXPECT_NE(t.find("#SBATCH --array=0-99\n"), std::string::npos);
  EXPECT_EQ(t.find("--partition"), std::string::npos);
  EXPECT_EQ(t.find("--time"), std::string::npos);
  EXPECT_NE(t.find("\" --demo-triangles 20000\n"), std::string::npos);
}

TEST(Season, SlurmScriptRejectsWhatSlurmOrTheShellWouldMisread) {
  auto message = [](auto change) {
    beeview::session::SlurmJob job;
    job.manifest = "/s/season.json", job.beeview = "/b/beeview", job.log_dir = "/s/logs", job.job_name = "bv";
    change(job);
    return beeview::test::error_message([&] { beeview::session::slurm_script(job); });
  };
  EXPECT_EQ(message([](auto& j) { j.time = "1h"; }),
            "time: must be a Slurm time limit (minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS), not '1h'");
  EXPECT_EQ(message([](auto& j) { j.shards = 0; }), "shards: must be in [1, 1000000]");
  EXPECT_EQ(message([](auto& j) { j.partition = "gpu; rm -rf /"; }),
            "partition: must be a partition name (or a comma-separated list), not 'gpu; rm -rf /'");
  EXPECT_EQ(message([](auto& j) { j.manifest = "season.json"; }), "manifest: must be an absolute path, not 'season.json'");
  EXPECT_EQ(message([](auto& j) { j.log_dir = "/s/my logs"; }),
            "log_dir: must not contain spaces or any of % # \" ' \\, not '/s/my logs'");
  EXPECT_EQ(message([](auto& j) { j.log_dir = "/s/a#b"; }),  // sbatch would cut the path at the #
            "log_dir: must not contain spaces or any of % # \" ' \\, not '/s/a#b'");
  EXPECT_EQ(message([](auto& j) { j.setup = {"module load a\nrm x"}; }), "setup: one line per entry");
  EXPECT_EQ(message([](auto& j) { j.job_name = "a b"; }), "job_name: must be letters, digits and _ . + -, not 'a b'");
  EXPECT_EQ(message([](auto& j) { j.cpus_per_task = 0; }), "cpus_per_task: must be in [1, 4096]");
  for (const char* ok : {"30", "30:00", "2:00:00", "1-12", "1-12:30", "1-12:30:00", "UNLIMITED"})
    EXPECT_EQ(message([&](auto& j) { j.time = ok; }), "no error") << ok;
}

TEST(Season, FrameCostIsSamplesPlusTheFrameOverheadUnlessTheManifestMeasuredIt) {
  EXPECT_EQ(quality_cost("fast"), 49 + 160);
  EXPECT_EQ(quality_cost("balanced"), 462 + 160);
  EXPECT_EQ(quality_cost("accurate"), 1024 + 160);
  const Season d = parse_season(R"({"flights": [{"track": "demo"}]})", "s.json", ".");
  EXPECT_EQ(d.frame_cost.at("balanced"), 622);
  const Season m = parse_season(
      R"({"frame_cost": {"balanced": 0.097, "fast": 0.026}, "flights": [{"track": "demo"}, {"track": "a.csv", "quality": "fast"}]})",
      "s.json", ".");
  EXPECT_EQ(m.frame_cost.at("balanced"), 0.097);
  EXPECT_EQ(m.frame_cost.at("fast"), 0.026);
  auto message = [](const std::string& text) {
    return beeview::test::error_message([&] { parse_season(text, "season.json", "/s"); });
  };
  // Measured costs come as a set: a quality the flights use cannot fall back to the default's unit.
  EXPECT_EQ(message(R"({"frame_cost": {"fast": 0.02}, "flights": [{"track": "demo"}]})"),
            "season.json:1: frame_cost.balanced: missing (flights use this quality)");
  EXPECT_EQ(message(R"({"frame_cost": {"balanced": 0}, "flights": [{"track": "demo"}]})"),
            "season.json:1: frame_cost.balanced: must be in (0, 1e12]");
  EXPECT_EQ(message(R"({"frame_cost": {"balanced": 1, "best": 2}, "flights": [{"track": "demo"}]})"),
            "season.json:1: frame_cost.best: unknown key (known keys: fast, balanced, accurate)");
  EXPECT_EQ(message(R"({"frame_cost": [1, 2], "flights": [{"track": "demo"}]})"),
            "season.json:1: frame_cost: must be an object {fast, balanced, accurate}, got array");
}

TEST(Season, OneOutputFolderHoweverSpelledAndHeightsAndNamesInRange) {
  auto message = [](const std::string& text) {
    return beeview::test::error_message([&] { parse_season(text, "season.json", "/s"); });
  };
  EXPECT_EQ(message(R"({"flights": [{"track": "a.csv", "out": "o"}, {"track": "b.csv", "out": "o/"}]})"),
            "season.json:1: flights[1].out: folder '/s/o/' is used by another flight");
  EXPECT_EQ(message(R"({"flights": [{"track": "a.csv", "out": "o"}, {"track": "b.csv", "out": "./x/../o"}]})"),
            "season.json:1: flights[1].out: folder '/s/o' is used by another flight");
  EXPECT_EQ(message(R"({"flights": [{"track": "a.csv", "height_above_ground_m": 1e308}]})"),
            "season.json:1: flights[0].height_above_ground_m: must be in [0, 10000] m");
  EXPECT_EQ(message(R"({"flights": [{"track": "a.csv", "name": ".."}]})"),
            "season.json:1: flights[0].name: must not contain '/' or be '.' or '..'");
  EXPECT_EQ(message(R"({"flights": [{"track": "a.csv", "height_above_ground_m": 10000}]})"), "no error");
}

TEST(Season, AFieldSiteFromRastersIsTheManifestsScene) {
  // "dem" and "ortho" instead of "scene", resolved against the manifest's folder.
  const Season s = parse_season(R"({"dem": "site/dem.tif", "ortho": "site/ortho.tif", "flights": [{"track": "demo"}]})",
                                "season.json", "/seasons/2013");
  EXPECT_EQ(s.scene, "");
  EXPECT_EQ(s.dem, "/seasons/2013/site/dem.tif");
  EXPECT_EQ(s.ortho, "/seasons/2013/site/ortho.tif");
  auto message = [](const std::string& text) {
    return beeview::test::error_message([&] { parse_season(text, "season.json", "/s"); });
  };
  EXPECT_EQ(message(R"({"scene": "a.obj", "dem": "d.tif", "flights": [{"track": "demo"}]})"),
            "season.json:1: dem: is the scene: give either \"scene\" or \"dem\"");
  EXPECT_EQ(message(R"({"ortho": "o.tif", "flights": [{"track": "demo"}]})"),
            "season.json:1: ortho: drapes an orthophoto on a DEM: it needs \"dem\"");
}
