// `beeview render --eye-file`: real micro-CT eyes on the small demo scene,
// bad .eye files (file, line and field in the message, exit code 2, no
// output), and the options that exclude each other.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_util.h"
#include "test_util.h"

using beeview::test::CliRun;
using beeview::test::files_in;
using beeview::test::out_of;
using beeview::test::png_size;
using beeview::test::read_text;
using beeview::test::run_cli;
using beeview::test::TempDir;
using beeview::test::write_text;

namespace {
// A small demo scene shared by the tests of this process (as in test_cli.cpp).
TempDir& scene_dir() {
  static TempDir dir;
  return dir;
}
const std::string& small_demo() {
  static std::string obj;
  if (obj.empty()) {
    const CliRun r = run_cli("demo-scene --out demo --triangles 20000 --texture-px 256", scene_dir().path());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    obj = scene_dir().file("demo/scene.obj");
  }
  return obj;
}
std::string am_60185() { return beeview::test::data_path("data/eyes/AM_60185-real.eye"); }

// Azimuth and elevation (degrees) of the first record with lens x > 0 in a .eye file.
std::pair<double, double> first_right_eye_angles(const std::string& path) {
  std::ifstream in(path);
  double v[8];
  while (in >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5] >> v[6] >> v[7])
    if (v[0] > 0) {
      const double n = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5]);
      return {std::atan2(v[3] / n, -v[5] / n) * 180 / M_PI, std::asin(v[4] / n) * 180 / M_PI};
    }
  return {NAN, NAN};
}
}  // namespace

// The honeybee micro-CT eye (6374 ommatidia) on the small demo scene: an
// image of the panel layout and one agent record per ommatidium, whose
// angles are those of the file's axes.
TEST(CliEyeFile, RenderRealHoneybeeEyeWritesImageAndAgentRecords) {
  TempDir dir;
  const CliRun r = run_cli("render --scene '" + small_demo() + "' --eye-file '" + am_60185() +
                               "' --samples 16 -o bee.png --agent agent.csv",
                           dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("6374 ommatidia"), std::string::npos) << r.err;
  const auto size = png_size(read_text(dir.file("bee.png")));
  // Two panels side by side, each taller than wide-ish; both well above 100 px at 4 px per ommatidium.
  EXPECT_GT(size.first, 300);
  EXPECT_GT(size.second, 150);
  EXPECT_LT(size.first, 2000);
  const std::string csv = read_text(dir.file("agent.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6374 + 1);
  // The first right-eye record (eye 1, index 0) has the first x > 0 line's axis angles.
  const auto want = first_right_eye_angles(am_60185());
  const auto at = csv.find("\n1,0,");
  ASSERT_NE(at, std::string::npos);
  double a = 0, e = 0;
  ASSERT_EQ(std::sscanf(csv.c_str() + at + 5, "%lf,%lf", &a, &e), 2);
  EXPECT_NEAR(a, want.first, 1e-9);
  EXPECT_NEAR(e, want.second, 1e-9);
  EXPECT_EQ(files_in(dir.path()), (std::vector<std::string>{"agent.csv", "bee.png"}));
}

// The local acceptance rule and a constant angle both work with a .eye eye;
// the rule reports its calibration; a scale changes nothing visible at 5 m
// but is validated.
TEST(CliEyeFile, AcceptanceRulesAndScaleOptions) {
  TempDir dir;
  const std::string base = "render --scene '" + small_demo() + "' --eye-file '" + am_60185() + "' --samples 4 ";
  CliRun r = run_cli(base + "--acceptance-rule local -o local.png", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("local acceptance rule"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("-> 2.6 deg"), std::string::npos) << r.err;  // the species' value at the frontal ommatidium
  r = run_cli(base + "--acceptance-rule constant --acceptance-deg 3 --eye-scale-m-per-mm 0.002 -o c.png", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(png_size(read_text(dir.file("c.png"))), png_size(read_text(dir.file("local.png"))));
  // The zone-model eye takes the local rule too, and a panel layout.
  r = run_cli("render --scene '" + small_demo() + "' --samples 4 --acceptance-rule local --eye-layout panels -o z.png",
              dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("local acceptance rule"), std::string::npos) << r.err;
  for (const char* bad : {"--eye-scale-m-per-mm 0", "--eye-scale-m-per-mm nan", "--eye-scale-m-per-mm -1e-3",
                          "--eye-layout rows", "--acceptance-rule sometimes", "--acceptance-deg 200"}) {
    const CliRun b = run_cli(base + bad + " -o bad.png", dir.path());
    EXPECT_EQ(b.exit_code, 2) << bad << ": " << b.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("bad.png"))) << bad;
  }
}

// Broken .eye files: exit code 2, the message names the file, the line and
// the field, and nothing is written.
TEST(CliEyeFile, BadEyeFilesNameFileLineAndFieldAndWriteNothing) {
  TempDir dir;
  const std::string good = "1.6 0.08 -0.25 0.55 0.07 -0.83 0.0453785606 0.27\n";
  const std::string left = "-1.6 0.08 -0.25 -0.55 0.07 -0.83 0.0453785606 0.27\n";
  struct Case {
    std::string text, expect;
  };
  const Case cases[] = {
      {good + left + "1.6 0.08 -0.25 0.55 0.07 -0.83 0.045\n", "bad.eye:3"},           // 7 numbers
      {"# comment\n" + good + "1 0 0 0 0 0 0.045 0.27\n" + left, "bad.eye:3: axis"},     // zero-length axis
      {good + "1 0 0 0.5 nan 0.1 0.045 0.27\n" + left, "bad.eye:2: axis_y"},            // NaN
      {good + left + "\n0 0.1 0.2 0.1 0.2 -1 0.045 0.27\n", "bad.eye:4: position_x"},  // lens on x = 0
      {good + good, "bad.eye: position_x"},                                             // no left eye
      {good + "1.6 0.08 -0.25 0.55 0.07 -0.83 0 0.27\n" + left, "bad.eye:2: acceptance_rad"},
  };
  for (const auto& c : cases) {
    write_text(dir.file("bad.eye"), c.text);
    const CliRun r = run_cli("render --scene '" + small_demo() + "' --eye-file bad.eye --samples 4 -o out.png --agent a.csv",
                             dir.path());
    EXPECT_EQ(r.exit_code, 2) << c.text;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.expect << " -> " << r.err;
    EXPECT_EQ(r.err.find("loaded"), std::string::npos) << "checked before the scene load: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("out.png")));
    EXPECT_FALSE(std::filesystem::exists(dir.file("a.csv")));
  }
  const CliRun missing = run_cli("render --scene '" + small_demo() + "' --eye-file nowhere.eye -o out.png", dir.path());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nowhere.eye"), std::string::npos) << missing.err;
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>{"bad.eye"});
}

// --eye (CSV) and --eye-file (and --eye-offset with --eye-file) exclude each other.
TEST(CliEyeFile, EyeCsvAndEyeFileAreMutuallyExclusive) {
  TempDir dir;
  write_text(dir.file("eye.csv"), "0,0\n3.7,0\n");
  const std::string scene = "render --scene '" + small_demo() + "' --samples 4 ";
  CliRun r = run_cli(scene + "--eye eye.csv --eye-file '" + am_60185() + "' -o out.png", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--eye"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("excludes"), std::string::npos) << r.err;
  r = run_cli(scene + "--eye-file '" + am_60185() + "' --eye-offset 0.001,0,0 -o out.png", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("excludes"), std::string::npos) << r.err;
  r = run_cli(scene + "--eye-scale-m-per-mm 0.001 -o out.png", dir.path());  // needs --eye-file
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("out.png")));
}

// beeview bench render takes the same eye options.
TEST(CliEyeFile, BenchRenderTracesTheFileEye) {
  TempDir dir;
  const CliRun r = run_cli("bench render --scene '" + small_demo() + "' --eye-file '" + am_60185() +
                               "' --samples 4 --views 1 --json b.json",
                           dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_text(dir.file("b.json")));
  EXPECT_EQ(j["ommatidia"].get<std::size_t>(), 6374u);
  EXPECT_EQ(j["rays_per_view"].get<std::size_t>(), 6374u * 4);
  EXPECT_GT(j["ratio_median"].get<double>(), 0.0);
}

TEST(CliEffects, SunAndHazeChangeTheImageAndBadDeclarationsFailClearly) {
  TempDir dir;
  ASSERT_EQ(run_cli("demo-scene --out demo --triangles 10000 --texture-px 128", dir.path()).exit_code, 0);
  const std::string base = "render --scene demo/scene.obj --camera panoramic --width 200 ";
  ASSERT_EQ(run_cli(base + "-o plain.png", dir.path()).exit_code, 0);
  ASSERT_EQ(run_cli(base + "--sun 135,30 -o sun.png", dir.path()).exit_code, 0);
  ASSERT_EQ(run_cli(base + "--haze 50 -o haze.png", dir.path()).exit_code, 0);
  EXPECT_NE(read_text(dir.file("plain.png")), read_text(dir.file("sun.png")));
  EXPECT_NE(read_text(dir.file("plain.png")), read_text(dir.file("haze.png")));
  // The same declaration in the scene's effects file gives the same image.
  std::ofstream(dir.file("demo/scene.effects.json")) << R"({"sun": {"heading_deg": 135, "elevation_deg": 30}})";
  ASSERT_EQ(run_cli(base + "-o sun_file.png", dir.path()).exit_code, 0);
  EXPECT_EQ(read_text(dir.file("sun.png")), read_text(dir.file("sun_file.png")));
  ASSERT_EQ(run_cli(base + "--no-effects -o plain2.png", dir.path()).exit_code, 0);
  EXPECT_EQ(read_text(dir.file("plain.png")), read_text(dir.file("plain2.png")));
  // Bad declarations: exit 2, the file and field named, no image.
  std::ofstream(dir.file("demo/scene.effects.json")) << R"({"haze": {"distance_m": -3}})";
  const auto bad = run_cli(base + "-o bad.png", dir.path());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("scene.effects.json"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("haze.distance_m"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.png")));
  std::filesystem::remove(dir.file("demo/scene.effects.json"));
  EXPECT_EQ(run_cli(base + "--sun 10,95 -o bad.png", dir.path()).exit_code, 2);
  EXPECT_EQ(run_cli(base + "--haze -1 -o bad.png", dir.path()).exit_code, 2);
  EXPECT_EQ(run_cli(base + "--sun-ambient 0.5 -o bad.png", dir.path()).exit_code, 2);  // no sun declared
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.png")));
}
