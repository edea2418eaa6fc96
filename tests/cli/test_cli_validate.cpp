// beeview eye validate from the command line: files, numbers, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "beeview/eyemodel/eye_metrics.h"
#include "beeview/eyemodel/ommatidia_csv.h"
#include "cli_util.h"
#include "test_util.h"

using beeview::test::files_in;
using beeview::test::png_size;
using beeview::test::read_text;
using beeview::test::run_cli;
using beeview::test::TempDir;
using beeview::test::write_text;

namespace {
constexpr double kFourPi = 4 * 3.14159265358979323846;

void expect_sane_eye(const nlohmann::json& m) {
  const auto& f = m["fov"];
  const double right = f["right_sr"]["value"], both = f["both_sr"]["value"], overlap = f["overlap_sr"]["value"],
               blind = f["blind_sr"]["value"], left = f["left_sr"]["value"];
  EXPECT_GT(right, 1.0);
  EXPECT_LT(right, kFourPi);
  EXPECT_GE(both + 1e-9, right);
  EXPECT_LE(overlap, right + 1e-9);
  EXPECT_NEAR(both + blind, kFourPi, 1e-6);
  EXPECT_NEAR(both + overlap, right + left, 1e-6);
  EXPECT_LE(f["right_sr"]["lower"].get<double>(), right);
  EXPECT_GE(f["right_sr"]["upper"].get<double>(), right);
  EXPECT_EQ(m["elevation_profile"].size(), 181u);
  EXPECT_EQ(m["elevation_bands"].size(), 18u);
  EXPECT_EQ(m["density_map"]["ommatidia_per_sr"].size(), 18u);
  EXPECT_EQ(m["density_map"]["ommatidia_per_sr"][0].size(), 36u);
  std::size_t zones = 0, banded = 0, mapped = 0;
  for (const auto& z : m["zones"]) zones += z.get<std::size_t>();
  for (const auto& b : m["elevation_bands"]) banded += b["ommatidia"].get<std::size_t>();
  for (const auto& row : m["density_map"]["count"])
    for (const auto& c : row) mapped += c.get<std::size_t>();
  EXPECT_EQ(zones, m["ommatidia"].get<std::size_t>());
  EXPECT_EQ(banded, zones);
  EXPECT_EQ(mapped, zones);
}
}  // namespace

// --border all: the three methods side by side; report, JSON and PNGs; the
// numbers match `beeview eye generate` and the library.
TEST(CliValidate, AllBordersWriteReportJsonAndPlots) {
  TempDir dir;
  const auto r = run_cli("eye validate --border all -o out", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("wrote out/"), std::string::npos) << r.err;
  EXPECT_EQ(files_in(dir.file("out")), (std::vector<std::string>{"density.png", "outline.png", "overlap.png",
                                                                  "validation.json", "validation.md"}));
  for (const char* png : {"outline.png", "overlap.png", "density.png"}) {
    const std::string bytes = read_text(dir.file(std::string("out/") + png));
    const auto [w, h] = png_size(bytes);
    EXPECT_GE(w, 1000) << png;
    EXPECT_GE(h, 500) << png;
    EXPECT_LT(bytes.size(), 1u << 20) << png;
  }
  const auto j = nlohmann::json::parse(read_text(dir.file("out/validation.json")));
  ASSERT_EQ(j["methods"].size(), 3u);
  EXPECT_EQ(j["methods"][0]["border"], "linear");
  EXPECT_EQ(j["methods"][1]["border"], "fritsch-carlson");
  EXPECT_EQ(j["methods"][2]["border"], "fitted");
  EXPECT_FALSE(j.contains("against"));
  for (const auto& m : j["methods"]) expect_sane_eye(m);

  // The clean linear honeybee: 5464 ommatidia, zones as the generated CSV.
  ASSERT_EQ(run_cli("eye generate -o lin.csv", dir.path()).exit_code, 0);
  ASSERT_EQ(run_cli("eye generate --border fritsch-carlson -o fc.csv", dir.path()).exit_code, 0);
  const auto lin = beeview::eye::load_ommatidia_csv(dir.file("lin.csv"));
  const auto fc = beeview::eye::load_ommatidia_csv(dir.file("fc.csv"));
  const auto& ml = j["methods"][0];
  EXPECT_EQ(ml["ommatidia"].get<std::size_t>(), 5464u);
  EXPECT_EQ(lin.size(), 5464u);
  const auto zl = beeview::eye::count_per_zone(lin);
  for (int z = 0; z < 4; ++z) EXPECT_EQ(ml["zones"][z].get<std::size_t>(), zl[z]);
  EXPECT_EQ(ml["zones"], nlohmann::json({2494, 2338, 350, 282}));
  EXPECT_EQ(j["methods"][1]["ommatidia"].get<std::size_t>(), fc.size());
  // The outline lies within one horizontal step of the measured border.
  EXPECT_GT(ml["outline"]["lateral"]["rms_deg"].get<double>(), 0.5);
  EXPECT_LT(ml["outline"]["lateral"]["max_deg"].get<double>(), 4.6);
  EXPECT_LT(ml["outline"]["frontal"]["max_deg"].get<double>(), 4.6);
  EXPECT_EQ(ml["outline"]["lateral"]["points"].size(), 17u);
  // The library gives the same FOV for the same eye.
  const auto cones = beeview::eye::coverage_cones(lin);
  const double fov = beeview::eye::Coverage(cones).solid_angle_sr().value;
  EXPECT_NEAR(ml["fov"]["right_sr"]["value"].get<double>(), fov, 1e-9);
  // Binocular overlap frontally and a blind sector caudally at the equator.
  const double overlap = ml["equator"]["overlap_frontal_deg"], blind = ml["equator"]["blind_caudal_deg"];
  EXPECT_GT(overlap, 25.0);
  EXPECT_LT(overlap, 35.0);
  EXPECT_GT(blind, 35.0);
  EXPECT_LT(blind, 50.0);
  EXPECT_NEAR(ml["equator"]["overlap_caudal_deg"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(ml["equator"]["both_deg"].get<double>() + blind + ml["equator"]["blind_frontal_deg"].get<double>(),
              360.0, 1e-9);
  const std::string md = read_text(dir.file("out/validation.md"));
  EXPECT_NE(md.find("| linear | 5464 | 2494 | 2338 | 350 | 282 |"), std::string::npos) << md.substr(0, 2000);
  EXPECT_NE(md.find("| fitted |"), std::string::npos);
  EXPECT_NE(md.find("![outline.png](outline.png)"), std::string::npos);
}

// --against a scanned honeybee: aligned, measured, plotted; a later run
// without --against removes the real-eye plots of the earlier one.
TEST(CliValidate, AgainstTheScannedHoneybee) {
  TempDir dir;
  const std::string eye = beeview::test::data_path("data/eyes/AM_60185-real.eye");
  const auto r = run_cli("eye validate --against '" + eye + "' -o out", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(files_in(dir.file("out")),
            (std::vector<std::string>{"against.png", "alignment.png", "density.png", "outline.png", "overlap.png",
                                      "validation.json", "validation.md"}));
  for (const char* png : {"against.png", "alignment.png"}) {
    const auto [w, h] = png_size(read_text(dir.file(std::string("out/") + png)));
    EXPECT_GE(w, 1000) << png;
    EXPECT_GE(h, 500) << png;
  }
  const auto j = nlohmann::json::parse(read_text(dir.file("out/validation.json")));
  ASSERT_TRUE(j.contains("against"));
  const auto& a = j["against"];
  EXPECT_EQ(a["ommatidia"].get<std::size_t>(), 3187u);
  EXPECT_EQ(a["ommatidia_left"].get<std::size_t>(), 3187u);
  EXPECT_EQ(a["reference_border"], "linear");
  const auto& al = a["alignment"];
  EXPECT_TRUE(al["converged"].get<bool>());
  EXPECT_TRUE(al["converged_3dof"].get<bool>());
  EXPECT_LT(std::fabs(al["pitch_deg"].get<double>()), 10.0);
  EXPECT_NEAR(al["rotation_vector_3dof_deg"][0].get<double>(), al["pitch_deg"].get<double>(), 0.05);
  EXPECT_LT(al["yaw_roll_3dof_deg"].get<double>(), 0.05);
  EXPECT_LT(al["mirror_asymmetry_deg"].get<double>(), 1e-9);
  EXPECT_GT(al["rms_mismatch_deg"].get<double>(), 0.1);
  EXPECT_LT(al["rms_mismatch_deg"].get<double>(), 3.0);
  EXPECT_GT(al["pitch_standard_error_deg"].get<double>(), 0.0);
  EXPECT_EQ(a["alignment_profile"]["pitch_deg"].size(), 61u);
  expect_sane_eye(a);
  // The scanned eye's viewing directions cover less than the model's field.
  EXPECT_LT(a["fov"]["right_sr"]["value"].get<double>(), j["methods"][0]["fov"]["right_sr"]["value"].get<double>());
  const std::string md = read_text(dir.file("out/validation.md"));
  EXPECT_NE(md.find("## Against AM_60185-real.eye"), std::string::npos);

  ASSERT_EQ(run_cli("eye validate -o out", dir.path()).exit_code, 0);
  EXPECT_EQ(files_in(dir.file("out")), (std::vector<std::string>{"density.png", "outline.png", "overlap.png",
                                                                  "validation.json", "validation.md"}));
}

// Bad input: exit 2, the file (and line) in the message, nothing written, an
// earlier report left as it was.
TEST(CliValidate, BadEyeFilesFailWithFileAndLine) {
  TempDir dir;
  std::filesystem::create_directory(dir.file("old"));
  write_text(dir.file("old/validation.md"), "previous report\n");
  write_text(dir.file("short.eye"),
             "1 0 0 1 0 0 0.045 0.2\n# comment\n-1 0 0 -1 0 0 0.045 0.2\n1 0 0 1 0 0 0.045\n");
  write_text(dir.file("nan.eye"), "1 0 0 1 0 0 0.045 0.2\n-1 0 0 -1 0 0 0.045 0.2\n1 0 nan 1 0 0 0.045 0.2\n");
  write_text(dir.file("right_only.eye"), "1 0 0 1 0 0 0.045 0.2\n2 0 0 1 0.1 0 0.045 0.2\n");
  write_text(dir.file("zero_x.eye"), "1 0 0 1 0 0 0.045 0.2\n-1 0 0 -1 0 0 0.045 0.2\n0 1 0 0 1 0 0.045 0.2\n");

  auto r = run_cli("eye validate --against short.eye -o out", dir.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("short.eye:4"), std::string::npos) << r.err;
  r = run_cli("eye validate --against nan.eye -o out", dir.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("nan.eye:3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("position_z"), std::string::npos) << r.err;
  r = run_cli("eye validate --against missing.eye -o out", dir.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("missing.eye"), std::string::npos) << r.err;
  r = run_cli("eye validate --against right_only.eye -o out", dir.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("right_only.eye"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("left eye is missing"), std::string::npos) << r.err;
  r = run_cli("eye validate --against zero_x.eye -o out", dir.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("zero_x.eye"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("record 3"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("out")));

  r = run_cli("eye validate --against nan.eye -o old", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(read_text(dir.file("old/validation.md")), "previous report\n");
  EXPECT_EQ(files_in(dir.file("old")), (std::vector<std::string>{"validation.md"}));

  // Bad options and species.
  EXPECT_EQ(run_cli("eye validate --border cubic -o out", dir.path()).exit_code, 2);
  write_text(dir.file("bad.json"), "{\"name\": \"x\",\n \"interommatidial_deg\": NaN}\n");
  r = run_cli("eye validate --species bad.json -o out", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
  write_text(dir.file("file"), "x");
  r = run_cli("eye validate -o file", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("out")));
}
