// beeview eye fit-border / --border fitted / fit-species from the command line.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "beeview/eyemodel/ommatidia_csv.h"
#include "cli_util.h"
#include "test_util.h"

using beeview::test::read_text;
using beeview::test::run_cli;
using beeview::test::TempDir;
using beeview::test::write_text;

TEST(CliFit, FitBorderWritesBorderReportAndTable) {
  TempDir dir;
  const auto r = run_cli("eye fit-border -o fb.json --table fb.csv", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_text(dir.file("fb.json")));
  EXPECT_LE(j["lateral"]["penalty"].get<double>(), 0.1);
  EXPECT_EQ(j["frontal"]["penalty"].get<double>(), 10.0);
  EXPECT_LT(j["lateral"]["rms_deg"].get<double>(), 0.1);
  EXPECT_EQ(j["frontal"]["points"].size(), 17u);
  const auto& cv = j["frontal"]["cross_validation"];
  EXPECT_LT(cv["fitted_rms_arc_deg"].get<double>(), cv["linear_rms_arc_deg"].get<double>());
  const std::string md = read_text(dir.file("fb.md"));
  EXPECT_NE(md.find("Leave-one-out"), std::string::npos);
  EXPECT_NE(md.find("(cap, kept)"), std::string::npos);
  // The tabulated border, used as a border table with linear interpolation,
  // gives nearly the same eye as --border fitted.
  ASSERT_EQ(run_cli("eye generate --border fitted -o fitted.csv", dir.path()).exit_code, 0);
  ASSERT_EQ(run_cli("eye generate --border-table fb.csv -o table.csv", dir.path()).exit_code, 0);
  const auto a = beeview::eye::load_ommatidia_csv(dir.file("fitted.csv"));
  const auto b = beeview::eye::load_ommatidia_csv(dir.file("table.csv"));
  EXPECT_EQ(a.size(), 5454u);
  EXPECT_NEAR(static_cast<double>(b.size()), static_cast<double>(a.size()), 10.0);
}

TEST(CliFit, FitBorderWithTooFewPointsFailsClearly) {
  TempDir dir;
  write_text(dir.file("b.csv"),
             "elevation_1_2,azimuth_max_1_2,elevation_3_4,azimuth_max_3_4\n-70,270,-70,-90\n0,156,0,-14\n69,270,69,-90\n");
  const auto r = run_cli("eye fit-border --border-table b.csv -o x.json", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("b.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at least 7 points"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.json")));
  const auto g = run_cli("eye generate --border fitted --border-table b.csv -o e.csv", dir.path());
  EXPECT_EQ(g.exit_code, 2);
  EXPECT_NE(g.err.find("at least 7 points"), std::string::npos) << g.err;
  EXPECT_NE(g.err.find("b.csv"), std::string::npos) << g.err;  // the border table, not the species
}

TEST(CliFit, FitSpeciesRejectsMalformedEyeFile) {
  TempDir dir;
  write_text(dir.file("bad.eye"), "1 0 0 1 0 0 0.045 0.2\n1 0 0 0 0 0 0.045 0.2\n");
  const auto r = run_cli("eye fit-species --against bad.eye -o s.json", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.eye"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad.eye:2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("axis"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("s.json")));
}

TEST(CliFit, RendererRendersOtherSpeciesAndTheFittedBorder) {
  // The bumblebee fitted to its micro-CT eye, and the honeybee with the fitted
  // border: the agent output has one record per ommatidium of both eyes.
  TempDir dir;
  ASSERT_EQ(run_cli("demo-scene --out demo --triangles 10000 --texture-px 128", dir.path()).exit_code, 0);
  const std::string species = "'" BEEVIEW_SOURCE_DIR "/data/species/fitted/BT_77970.json'";
  ASSERT_EQ(run_cli("eye generate --species " + species + " -o bt.csv", dir.path()).exit_code, 0);
  const auto bt = beeview::eye::load_ommatidia_csv(dir.file("bt.csv"));
  const auto r = run_cli("render --scene demo/scene.obj --height-above-ground 3 --samples 4 --species " + species +
                             " -o bt.png --agent bt_agent.csv",
                         dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = read_text(dir.file("bt_agent.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(2 * bt.size() + 1));
  const auto f = run_cli("render --scene demo/scene.obj --height-above-ground 3 --samples 4 --border fitted -o f.png "
                         "--agent f_agent.csv",
                         dir.path());
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const std::string fcsv = read_text(dir.file("f_agent.csv"));
  EXPECT_EQ(std::count(fcsv.begin(), fcsv.end(), '\n'), 2 * 5454 + 1);
}

TEST(CliFit, FitBorderPlotIsAPngAndBadNameIsRefused) {
  TempDir dir;
  const auto r = run_cli("eye fit-border -o fb.json --plot border.png", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(beeview::test::png_size(read_text(dir.file("border.png"))), std::make_pair(1400, 600));
  const auto bad = run_cli("eye fit-border -o x.json --plot border.jpg", dir.path());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.json")));
}

TEST(CliFit, FitSpeciesOnTheScannedHoneybeeConvergesAndReproducesTheShippedFit) {
  TempDir dir;
  const auto r = run_cli("eye fit-species --against '" BEEVIEW_SOURCE_DIR "/data/eyes/AM_60185-real.eye' -o s.json",
                         dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto got = nlohmann::json::parse(read_text(dir.file("s.json")));
  const auto shipped =
      nlohmann::json::parse(read_text(BEEVIEW_SOURCE_DIR "/data/species/fitted/AM_60185.json"));
  EXPECT_TRUE(got["fit"]["converged"].get<bool>());
  for (const char* k : {"h_min", "h_mid", "h_max", "v_min", "v_max"})
    EXPECT_NEAR(got["interommatidial_deg"][k].get<double>(), shipped["interommatidial_deg"][k].get<double>(), 1e-3) << k;
  // The well-determined frontal constants lie near Stürzl's honeybee values.
  EXPECT_NEAR(got["interommatidial_deg"]["h_mid"].get<double>(), 3.7, 0.4);
  EXPECT_NEAR(got["interommatidial_deg"]["v_min"].get<double>(), 1.5, 0.2);
  // The species it wrote is usable.
  ASSERT_EQ(run_cli("eye generate --species s.json -o e.csv", dir.path()).exit_code, 0);
  EXPECT_NE(read_text(dir.file("s.md")).find("standard error"), std::string::npos);
}

TEST(CliFit, OutputsAreWrittenTogetherOrNotAtAll) {
  TempDir dir;
  // The table cannot be written: neither the border nor the report appear.
  const auto r = run_cli("eye fit-border -o fb.json --table nodir/fb.csv", dir.path());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(dir.file("fb.json")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("fb.md")));
  // Two outputs naming one file are refused before any work.
  const auto same = run_cli("eye fit-border -o fb.md", dir.path());
  EXPECT_EQ(same.exit_code, 2);
  EXPECT_NE(same.err.find("same file"), std::string::npos) << same.err;
  const auto species = run_cli("eye fit-species --against '" BEEVIEW_SOURCE_DIR
                               "/data/eyes/1000-equidistant.eye' -o s.json --report nodir/s.md",
                               dir.path());
  EXPECT_NE(species.exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(dir.file("s.json")));
  EXPECT_EQ(beeview::test::files_in(dir.path()), std::vector<std::string>{});
}
