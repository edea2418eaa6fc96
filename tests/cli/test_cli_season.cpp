// beeview season (docs/seasons.md): a season rendered in shards gives exactly the
// frames of one process; verify finds a missing frame; plan counts frames.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_util.h"
#include "test_util.h"

using beeview::test::CliRun;
using beeview::test::data_path;
using beeview::test::read_text;
using beeview::test::run_cli;
using beeview::test::TempDir;
using beeview::test::write_text;
namespace fs = std::filesystem;

namespace {
// The demo season (data/seasons/demo: 3 flights, 77 frames) on a small demo
// terrain, in folder `dir`: season.json, its tracks and demo/.
void make_season(const TempDir& dir) {
  ASSERT_EQ(run_cli("demo-scene --out demo --triangles 20000 --texture-px 256", dir.path()).exit_code, 0);
  for (const char* f : {"hive_approach.csv", "circling.csv"})
    fs::copy_file(data_path(std::string("data/seasons/demo/") + f), dir.file(f));
  std::string manifest = read_text(data_path("data/seasons/demo/season.json"));
  manifest.replace(manifest.find("\"flights\""), 0, "\"scene\": \"demo/scene.obj\",\n  ");
  write_text(dir.file("season.json"), manifest);
}

std::vector<std::string> frames_of(const std::string& out) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(out))
    if (e.is_regular_file()) names.push_back(fs::relative(e.path(), out).string());
  std::sort(names.begin(), names.end());
  return names;
}
}  // namespace

TEST(CliSeason, FourShardsGiveExactlyTheFramesOfOneProcessAndVerifyPasses) {
  TempDir one, four;
  make_season(one);
  make_season(four);
  const CliRun single = run_cli("season render season.json", one.path());
  ASSERT_EQ(single.exit_code, 0) << single.err;
  // Cost: 42 balanced (462 + 160) + 20 fast (49 + 160) + 15 accurate (1024 + 160) frames.
  EXPECT_EQ(beeview::test::out_of(one.path()).rfind("shard 0/1: 77 frames of 3 flights (77 rendered, 0 already complete), "
                                                    "cost 48064, ", 0),
            0u)
      << beeview::test::out_of(one.path());
  for (int i = 0; i < 4; ++i) {
    const CliRun r = run_cli("season render season.json --shard " + std::to_string(i) + "/4", four.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const auto names = frames_of(one.file("out"));
  EXPECT_EQ(names.size(), 77u + 3u);  // the frames and one flight.json per flight
  EXPECT_EQ(frames_of(four.file("out")), names);
  for (const auto& n : names) EXPECT_EQ(read_text(one.file("out/" + n)), read_text(four.file("out/" + n))) << n;
  // A second pass renders nothing (resumable).
  const CliRun again = run_cli("season render season.json --shard 2/4", four.path());
  EXPECT_EQ(again.exit_code, 0);
  EXPECT_NE(beeview::test::out_of(four.path()).find("(0 rendered, "), std::string::npos) << beeview::test::out_of(four.path());
  const CliRun ok = run_cli("season verify season.json", four.path());
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(beeview::test::out_of(four.path()), "season verify: all 77 frames of 3 flights present and complete\n");

  // A deleted frame and a truncated one: verify names both and exits 1.
  fs::remove(four.file("out/circling/frames/frame_000004.png"));
  write_text(four.file("out/demo-flight/frames/frame_000010.png"), "not a png");
  const CliRun bad = run_cli("season verify season.json", four.path());
  EXPECT_EQ(bad.exit_code, 1);
  const std::string out = beeview::test::out_of(four.path());
  EXPECT_NE(out.find("out/circling/frames/frame_000004.png: missing\n"), std::string::npos) << out;
  EXPECT_NE(out.find("out/demo-flight/frames/frame_000010.png: not a readable image\n"), std::string::npos) << out;
  EXPECT_NE(bad.err.find("beeview: error: season verify: 2 missing or invalid frames or sidecars (of 77 frames in 3 flights)"),
            std::string::npos)
      << bad.err;

  // Frames of other settings are not this season's frames: a changed height makes verify fail on the sidecar.
  std::string manifest = read_text(four.file("season.json"));
  const std::string height3 = "\"height_above_ground_m\": 3";
  manifest.replace(manifest.find(height3), height3.size(), "\"height_above_ground_m\": 4");
  write_text(four.file("season.json"), manifest);
  const CliRun changed = run_cli("season verify season.json", four.path());
  EXPECT_EQ(changed.exit_code, 1);
  EXPECT_NE(beeview::test::out_of(four.path())
                .find("out/circling/flight.json: another flight's or other settings' (track, quality, height, eye, scene or effects "
                      "differ from the manifest)\n"),
            std::string::npos)
      << beeview::test::out_of(four.path());
}

TEST(CliSeason, PlanCountsFramesPerFlightAndEstimatesTheWallTime) {
  TempDir dir;
  make_season(dir);
  const CliRun r = run_cli("season plan season.json --calibrate 1 --nodes 4", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string out = beeview::test::out_of(dir.path());
  for (const char* row : {"demo-flight                   0.4       42  balanced", "hive-approach                   1       20      fast",
                          "circling                        1       15  accurate", "total                                   77\n"})
    EXPECT_NE(out.find(row), std::string::npos) << row << "\n" << out;
  EXPECT_NE(out.find("on 4 such machines"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir.file("out")));  // the calibration writes nothing next to the manifest
}

TEST(CliSeason, BadManifestIsAnExactErrorBeforeAnyWork) {
  TempDir dir;
  write_text(dir.file("season.json"), R"({"flights": [{"track": "demo", "fps": -1}]})");
  const CliRun r = run_cli("season render season.json", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "beeview: error: season.json:1: flights[0].fps: must be in (0, 1000] frames per second\n");
  const CliRun s = run_cli("season render season.json --shard 4/4", dir.path());
  EXPECT_EQ(s.exit_code, 2);
  EXPECT_EQ(s.err.substr(0, s.err.find('\n')), "--shard: must be i/N with 0 <= i < N <= 1000000, not '4/4'");
  for (const char* bad : {"4294967296/5", "+1/2", " 1/2", "1/2x", "1/-2", "1/"}) {
    const CliRun b = run_cli(std::string("season render season.json --shard '") + bad + "'", dir.path());
    EXPECT_EQ(b.exit_code, 2) << bad;
    EXPECT_EQ(b.err.substr(0, b.err.find('\n')),
              std::string("--shard: must be i/N with 0 <= i < N <= 1000000, not '") + bad + "'");
  }
  // A track that cannot be read, or gives too many frames: the track's file, or the manifest and field, and the flight.
  write_text(dir.file("season.json"), R"({"flights": [{"track": "nope.csv"}]})");
  const CliRun t = run_cli("season plan season.json", dir.path());
  EXPECT_EQ(t.exit_code, 2);
  EXPECT_NE(t.err.find("nope.csv: "), std::string::npos) << t.err;
  EXPECT_NE(t.err.find(" (flight 'nope', flights[0] of season.json)\n"), std::string::npos) << t.err;
  write_text(dir.file("long.csv"), "time_s,x_m,y_m\n0,0,0\n20000,10,10\n");  // 20 M frames at 1000 fps
  write_text(dir.file("season.json"), R"({"flights": [{"track": "long.csv", "fps": 1000}]})");
  const CliRun u = run_cli("season plan season.json --demo-triangles 20000", dir.path());
  EXPECT_EQ(u.exit_code, 2);
  EXPECT_EQ(u.err.rfind("beeview: error: season.json:1: flights[0].", 0), 0u) << u.err;
  EXPECT_NE(u.err.find(" (flight 'long')\n"), std::string::npos) << u.err;
}
