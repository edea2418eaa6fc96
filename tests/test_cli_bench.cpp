// beeview bench accuracy from the command line: outputs, convergence, determinism.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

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
  EXPECT_EQ(j["rows"][0]["samples"], 4);  // disk: 2 x 2
  EXPECT_EQ(j["rows"][3]["samples"], 64);
  const std::string csv = read_text(dir.file("a/accuracy.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 4 * 4);  // header + 4 configurations x (3 views + all)
  EXPECT_NE(read_text(dir.file("a/accuracy.md")).find("| vogel | 64 |"), std::string::npos);
  EXPECT_EQ(beeview::test::png_size(read_text(dir.file("a/accuracy.png"))), std::make_pair(1100, 650));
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
