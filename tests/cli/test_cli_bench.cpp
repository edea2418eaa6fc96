// beeview bench accuracy from the command line: outputs, convergence, determinism.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <regex>
#include <string>

#include "cli_util.h"
#include "test_util.h"

using beeview::test::read_text;
using beeview::test::run_cli;
using beeview::test::TempDir;

TEST(CliBench, AccuracyWritesTablesErrorsFallAndRunsAreDeterministic) {
  TempDir dir;
  ASSERT_EQ(run_cli("demo-scene --out demo --triangles 10000 --texture-px 128", dir.path()).exit_code, 0);
  const std::string args =
      "bench accuracy --scene demo/scene.obj --runs 1 --counts 4,64 --reference-samples 400 --methods disk,vogel";
  const auto r = run_cli(args + " --out a", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_text(dir.file("a/accuracy.json")));
  ASSERT_EQ(j["rows"].size(), 4u);
  EXPECT_EQ(j["viewpoints"].size(), 3u);
  EXPECT_EQ(j["reference"]["samples"], 400);
  for (int m = 0; m < 2; ++m) {
    const auto& few = j["rows"][2 * m];
    const auto& many = j["rows"][2 * m + 1];
    EXPECT_GT(few["rmse_255"].get<double>(), many["rmse_255"].get<double>()) << few["method"];
    EXPECT_GT(many["rmse_255"].get<double>(), 0.0);
    EXPECT_GE(few["max_255"].get<double>(), few["p99_255"].get<double>());
    EXPECT_EQ(many["rays_per_view"].get<std::size_t>(), 10928u * many["samples"].get<std::size_t>());
  }
  // The reference's own error (a second, independent reference) is reported,
  // and every row below it is marked as not resolved by it.
  const double own = j["reference"]["own_rmse_255"].get<double>();
  EXPECT_GT(own, 0.0);
  EXPECT_LT(own, j["rows"][1]["rmse_255"].get<double>());  // 400 samples resolve disk 64's error
  for (const auto& row : j["rows"])
    EXPECT_EQ(row["resolved_by_reference"].get<bool>(), row["rmse_255"].get<double>() >= own) << row["method"];
  EXPECT_NE(read_text(dir.file("a/accuracy.md")).find("The reference's own error: RMSE "), std::string::npos);
  EXPECT_EQ(j["rows"][0]["samples"], 4);  // disk: 2 x 2
  EXPECT_EQ(j["rows"][3]["samples"], 64);
  const std::string csv = read_text(dir.file("a/accuracy.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 4 * 4);  // header + 4 configurations x (3 views + all)
  EXPECT_NE(read_text(dir.file("a/accuracy.md")).find("| vogel | 64 |"), std::string::npos);
  EXPECT_EQ(beeview::test::png_size(read_text(dir.file("a/accuracy.png"))), std::make_pair(1500, 650));
  // The same command gives the same errors.
  ASSERT_EQ(run_cli(args + " --out b", dir.path()).exit_code, 0);
  const auto k = nlohmann::json::parse(read_text(dir.file("b/accuracy.json")));
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(k["rows"][i]["rmse_255"], j["rows"][i]["rmse_255"]) << i;
  // Bad options: exit 2, nothing written.
  EXPECT_EQ(run_cli("bench accuracy --scene demo/scene.obj --counts 0 --out c", dir.path()).exit_code, 2);
  EXPECT_EQ(run_cli("bench accuracy --scene demo/scene.obj --runs 0 --out c", dir.path()).exit_code, 2);
  EXPECT_EQ(run_cli("bench accuracy --scene demo/scene.obj --distances 1,2 --out c", dir.path()).exit_code, 2);  // no --look-at
  EXPECT_FALSE(std::filesystem::exists(dir.file("c")));
}

TEST(CliBench, QualityPresetsAreDeterministicAndMatchTheirSampleCounts) {
  TempDir dir;
  ASSERT_EQ(run_cli("demo-scene --out demo --triangles 10000 --texture-px 128", dir.path()).exit_code, 0);
  const std::string base = "render --scene demo/scene.obj --height-above-ground 3 ";
  // fast = disk 49: the same colours as asking for them; the same twice.
  ASSERT_EQ(run_cli(base + "--quality fast -o a.png --agent a.csv", dir.path()).exit_code, 0);
  ASSERT_EQ(run_cli(base + "--quality fast -o b.png --agent b.csv", dir.path()).exit_code, 0);
  ASSERT_EQ(run_cli(base + "--samples 49 --sampler disk -o c.png --agent c.csv", dir.path()).exit_code, 0);
  EXPECT_EQ(read_text(dir.file("a.csv")), read_text(dir.file("b.csv")));
  EXPECT_EQ(read_text(dir.file("a.csv")), read_text(dir.file("c.csv")));
  // The default is balanced = the thesis' 462 (441 traced) disk samples.
  const auto d = run_cli(base + "-o d.png", dir.path());
  ASSERT_EQ(d.exit_code, 0) << d.err;
  EXPECT_NE(d.err.find("x 441 disk samples"), std::string::npos) << d.err;
  const auto acc = run_cli(base + "--quality accurate --sampler vogel -o e.png", dir.path());
  ASSERT_EQ(acc.exit_code, 0) << acc.err;
  EXPECT_NE(acc.err.find("x 1024 vogel samples"), std::string::npos) << acc.err;
  EXPECT_EQ(run_cli(base + "--quality best -o f.png", dir.path()).exit_code, 2);
  EXPECT_EQ(run_cli(base + "--samples 0 -o f.png", dir.path()).exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("f.png")));
}

TEST(CliBench, AdaptiveTracesMoreRaysOnlyWhereNeededAndReportsThem) {
  TempDir dir;
  ASSERT_EQ(run_cli("demo-scene --out demo --triangles 10000 --texture-px 128", dir.path()).exit_code, 0);
  const auto r = run_cli(
      "bench accuracy --scene demo/scene.obj --runs 1 --counts 16 --reference-samples 400 --methods disk,adaptive "
      "--refine-factor 4 --out a",
      dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_text(dir.file("a/accuracy.json")));
  ASSERT_EQ(j["rows"].size(), 2u);
  const auto& adaptive = j["rows"][1];
  EXPECT_EQ(adaptive["method"], "adaptive");
  // Probes for all 10928 ommatidia, 4 x 16 more rays for the refined ones: strictly between.
  const std::size_t rays = adaptive["rays_per_view"].get<std::size_t>();
  EXPECT_GT(rays, 10928u * 16);
  EXPECT_LT(rays, 10928u * (16 + 64));
  EXPECT_LT(adaptive["rmse_255"].get<double>(), j["rows"][0]["rmse_255"].get<double>());
  EXPECT_EQ(run_cli("bench accuracy --scene demo/scene.obj --refine-factor 1 --out c", dir.path()).exit_code, 2);
}

TEST(CliBench, EffectsTableListsEveryEffectWithTheLimit) {
  TempDir dir;
  ASSERT_EQ(run_cli("demo-scene --out demo --triangles 10000 --texture-px 128", dir.path()).exit_code, 0);
  const auto r = run_cli("bench effects --scene demo/scene.obj --runs 3 --samples 16 --out fx", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_text(dir.file("fx/effects.json")));
  ASSERT_EQ(j["rows"].size(), 9u);
  std::vector<std::string> names;
  for (const auto& row : j["rows"]) {
    names.push_back(row["effect"]);
    EXPECT_EQ(row["off_s"].size(), 3u);
    EXPECT_EQ(row["on_s"].size(), 3u);
    for (double t : row["on_s"]) EXPECT_GT(t, 0.0);
  }
  for (const char* e : {"skydome", "haze", "sun with shadow rays", "texture lookup: filtered", "per-ommatidium acceptance",
                        "receptor signals"})
    EXPECT_NE(std::find(names.begin(), names.end(), e), names.end()) << e;
  EXPECT_EQ(j["limit_s"].size(), 9u * 3);
  const std::string md = read_text(dir.file("fx/effects.md"));
  EXPECT_NE(md.find("ratio limit/view"), std::string::npos);
  EXPECT_NE(md.find("| A/A (baseline vs baseline) |"), std::string::npos);
  EXPECT_EQ(run_cli("bench effects --scene demo/scene.obj --runs 2", dir.path()).exit_code, 2);
}

// No --quality preset claims an error below what the reference of
// docs/accuracy can resolve (its own error), and each claim is that table's
// measured error for the preset's disk count.
TEST(CliBench, PresetErrorClaimsAreWhatDocsAccuracyMeasuredAndAboveItsReferencesOwnError) {
  const auto j = nlohmann::json::parse(read_text(std::string(BEEVIEW_SOURCE_DIR) + "/docs/accuracy/accuracy.json"));
  const double own = j["reference"]["own_rmse_255"].get<double>();
  TempDir dir;
  ASSERT_EQ(run_cli("render --help", dir.path()).exit_code, 0);
  const std::string help = read_text(dir.file(".stdout"));
  static const std::regex claim(R"(disk (\d+)[^~]*~(\d+\.\d+)/255)");
  int claims = 0;
  for (auto it = std::sregex_iterator(help.begin(), help.end(), claim); it != std::sregex_iterator(); ++it) {
    const int samples = std::stoi((*it)[1]);
    const double claimed = std::stod((*it)[2]);
    ++claims;
    EXPECT_GE(claimed, own) << "disk " << samples << " claims ~" << claimed << "/255, below the reference's own error";
    bool measured = false;
    for (const auto& row : j["rows"])
      if (row["method"] == "disk" && row["samples"] == samples) {
        measured = true;
        EXPECT_NEAR(claimed, row["rmse_255"].get<double>(), 0.05 * claimed + 0.005) << "disk " << samples;
      }
    EXPECT_TRUE(measured) << "disk " << samples << " is not in docs/accuracy/accuracy.json";
  }
  EXPECT_EQ(claims, 3) << help;
}

// The claim of adaptive refinement, where docs/renderer.md makes it: on the
// demo world (here with 300 000 triangles), 16 filtered probes refined where
// they disagree are more accurate than uniform filtered sampling with about
// the same rays (56 per ommatidium). Measured: RMSE 0.44 against 0.65/255.
// (Where a view has no geometric detail the probes resolve, it is not:
// docs/renderer.md lists the scenes.)
TEST(CliBench, AdaptiveBeatsUniformSamplingWithTheSameRaysOnTheDemoWorld) {
  TempDir dir;
  const auto r = run_cli("bench accuracy --demo-triangles 300000 --runs 1 --counts 16,56 --reference-samples 2000 "
                         "--methods filtered,adaptive --out acc",
                         dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_text(dir.file("acc/accuracy.json")));
  const nlohmann::json *uniform = nullptr, *adaptive = nullptr;
  for (const auto& row : j["rows"]) {
    if (row["method"] == "filtered" && row["requested_samples"] == 56) uniform = &row;
    if (row["method"] == "adaptive" && row["requested_samples"] == 16) adaptive = &row;
  }
  ASSERT_TRUE(uniform && adaptive) << j.dump();
  const double rays_ratio = (*adaptive)["rays_per_view"].get<double>() / (*uniform)["rays_per_view"].get<double>();
  EXPECT_NEAR(rays_ratio, 1.0, 0.06);  // the same rays, to a few percent
  EXPECT_LT((*adaptive)["rmse_255"].get<double>(), 0.8 * (*uniform)["rmse_255"].get<double>())
      << "adaptive " << (*adaptive)["rmse_255"] << ", uniform " << (*uniform)["rmse_255"];
}
