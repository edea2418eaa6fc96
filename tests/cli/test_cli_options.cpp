// Regression tests of the command line's options, one per finding of the
// new-user review (docs/cli.md): each fails on the bug it names.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "cli_util.h"
#include "test_util.h"

using beeview::test::CliRun;
using beeview::test::data_path;
using beeview::test::files_in;
using beeview::test::out_of;
using beeview::test::read_text;
using beeview::test::run_cli;
using beeview::test::shared_dir;
using beeview::test::small_demo;
using beeview::test::TempDir;
using beeview::test::write_text;

namespace {
std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }
const std::string kCanvas = data_path("data/test_canvas/test_scene.obj");
std::string demo() { return "'" + small_demo(shared_dir()) + "'"; }
// A short radar track (3 s) over the demo world.
std::string short_track(const TempDir& dir) {
  write_text(dir.file("t.csv"), "time_s,x_m,y_m\n0,0,0\n1,3,4\n2,6,7\n");
  return dir.file("t.csv");
}
}  // namespace

// --heading on a scene without a georeference was a segmentation
// fault (exit 139), with the bee and the pinhole camera alike.
TEST(CliOptions, HeadingWithoutGeoreferenceIsAnErrorNotASegfault) {
  TempDir dir;
  for (const char* camera : {"bee", "pinhole"}) {
    const CliRun r = run_cli("render --scene '" + kCanvas + "' --position 0,0,1 --heading 90 --camera " + camera +
                                 " -o out.png",
                             dir.path());
    EXPECT_EQ(r.exit_code, 2) << camera << ": " << r.err;
    EXPECT_EQ(first_line(r.err), "--heading: needs a georeferenced scene (" +
                                     kCanvas.substr(0, kCanvas.size() - 4) + ".georef.json)")
        << camera;
    EXPECT_EQ(r.err.find("loaded"), std::string::npos) << "checked before the scene load";
    EXPECT_TRUE(files_in(dir.path()).empty());
  }
}

// flight ignored --heading, --position (byte-identical frames).
// Pose options are not offered; --yaw turns the head relative to the flight.
TEST(CliOptions, FlightRefusesPoseOptionsAndYawTurnsTheHead) {
  TempDir dir;
  const std::string base = "flight --scene " + demo() + " --track '" + short_track(dir) + "' --quality fast --no-movie ";
  for (const char* option : {"--heading 90", "--position 0,0,0", "--at-lla 50.8,8.8,250", "--direction 1,0,0",
                             "--look-at 0,0,0", "--up 0,1,0", "--eye-offset 0.1,0,0"}) {
    const CliRun r = run_cli(base + option + " --out x", dir.path());
    EXPECT_EQ(r.exit_code, 2) << option;
    const std::string name = std::string(option).substr(0, std::string(option).find(' '));
    EXPECT_NE(r.err.find(name), std::string::npos) << option << ": " << r.err;
  }
  ASSERT_EQ(run_cli(base + "--out straight", dir.path()).exit_code, 0);
  const CliRun turned = run_cli(base + "--yaw 30 --out turned", dir.path());
  ASSERT_EQ(turned.exit_code, 0) << turned.err;
  EXPECT_NE(read_text(dir.file("straight/frames/frame_000000.png")), read_text(dir.file("turned/frames/frame_000000.png")));
  const auto sidecar = nlohmann::json::parse(read_text(dir.file("turned/flight.json")));
  EXPECT_EQ(sidecar.at("head_yaw_deg").get<double>(), 30.0);
  EXPECT_FALSE(nlohmann::json::parse(read_text(dir.file("straight/flight.json"))).contains("head_yaw_deg"));
}

// flight --help said --height-above-ground defaults to 5; flights
// use 2 m. The help's default is the value the flight then uses.
TEST(CliOptions, FlightHelpStatesTheHeightTheFlightUses) {
  TempDir dir;
  ASSERT_EQ(run_cli("flight --help", dir.path()).exit_code, 0);
  const std::string help = out_of(dir.path());
  const auto at = help.find("--height-above-ground");
  ASSERT_NE(at, std::string::npos);
  const std::string line = help.substr(at, help.find('\n', at) - at);
  EXPECT_EQ(line.find("default 5"), std::string::npos) << line;
  const auto eq = line.find("]=");
  ASSERT_NE(eq, std::string::npos) << line;
  const double help_default = std::stod(line.substr(eq + 2));
  ASSERT_EQ(run_cli("flight --scene " + demo() + " --track '" + short_track(dir) + "' --quality fast --no-movie --out f",
                    dir.path())
                .exit_code,
            0);
  EXPECT_EQ(nlohmann::json::parse(read_text(dir.file("f/flight.json"))).at("height_above_ground_m").get<double>(),
            help_default);
}

// --acceptance-deg 0 silently meant the species' 2.6 degrees.
TEST(CliOptions, AcceptanceZeroIsAnError) {
  TempDir dir;
  for (const char* cmd : {"render", "eye export"}) {
    const CliRun r = run_cli(std::string(cmd) + " --acceptance-deg 0 -o out.x", dir.path());
    EXPECT_EQ(r.exit_code, 2) << cmd;
    EXPECT_EQ(first_line(r.err), "--acceptance-deg: must be in (0, 180), got '0'") << cmd;
  }
}

// --samples 0 printed a 310-digit range.
TEST(CliOptions, RangeMessagesReadLikeTheOthers) {
  TempDir dir;
  CliRun r = run_cli("render --samples 0", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(first_line(r.err), "--samples: must be a positive integer (at most 100000), got '0'");
  write_text(dir.file("s.json"), "{\"flights\": []}\n");  // exists: the option's check is what answers
  r = run_cli("season plan s.json --nodes 0", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(first_line(r.err), "--nodes: must be a positive integer (at most 1000000), got '0'");
  r = run_cli("bench season s.json --shards 0", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(first_line(r.err), "--shards: must be a positive integer (at most 10000), got '0'");
}

// -o into a missing folder exited 1 and named the temporary file.
TEST(CliOptions, OutputIntoAMissingFolderNamesThePathAndExits2BeforeAnyWork) {
  TempDir dir;
  for (const std::string cmd : {"render", "eye generate", "eye plot", "eye export", "eye fit-border"}) {
    const CliRun r = run_cli(cmd + " -o /nonexistent/dir/x.png", dir.path());
    EXPECT_EQ(r.exit_code, 2) << cmd;
    EXPECT_EQ(first_line(r.err), "--out: folder '/nonexistent/dir' does not exist (for '/nonexistent/dir/x.png')") << cmd;
    EXPECT_EQ(r.err.find(".tmp"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("generating"), std::string::npos) << r.err;
  }
  const CliRun agent = run_cli("render --agent /nonexistent/a.csv", dir.path());
  EXPECT_EQ(first_line(agent.err), "--agent: folder '/nonexistent' does not exist (for '/nonexistent/a.csv')");
  // A folder that exists but takes no files (/proc: even root cannot create
  // one there) is the same kind of error: exit 2 naming the option, not 1.
  for (const std::string cmd : {"render -o /proc/x.png", "flight --out /proc/f", "eye generate -o /proc/x.csv",
                                "bench effects --out /proc/e", "demo-scene --out /proc/d"}) {
    const CliRun r = run_cli(cmd, dir.path());
    EXPECT_EQ(r.exit_code, 2) << cmd << ": " << r.err;
    EXPECT_EQ(first_line(r.err).rfind("--out: cannot write into folder '/proc' (for '/proc/", 0), 0u) << cmd << ": " << r.err;
  }
}

// The warning about an undefined usemtl reaches the user, with file and
// line (the loader's side is tested in SceneMtl.*).
TEST(CliOptions, UndefinedMaterialIsAWarningWithFileAndLine) {
  TempDir dir;
  write_text(dir.file("m.mtl"), "newmtl known\nKd 0.5 0.5 0.5\n");
  write_text(dir.file("s.obj"), "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl bark\nf 1 2 3\n");
  const CliRun r = run_cli("render --scene s.obj --position 0.2,0.2,1 --quality fast -o out.png", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("beeview: warning: s.obj:5: usemtl 'bark' is not defined in any mtllib file"), std::string::npos)
      << r.err;
}

// --height-above-ground replaced the h of --at-lla without a word,
// and the log gave only scene coordinates; a camera kilometres away rendered
// sky without a warning.
TEST(CliOptions, OverridesAndFarCamerasAreSaidAndThePoseIsLoggedAsGiven) {
  TempDir dir;
  const std::string base = "render --scene " + demo() + " --camera pinhole --width 8 --height 8 ";
  CliRun r = run_cli(base + "--at-lla 50.8155,8.8786,250 --height-above-ground 5 -o a.png", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("note: --height-above-ground 5 replaces the height 250 m of --at-lla"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("camera at lat 50.8155"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("5 m above the ground"), std::string::npos) << r.err;
  r = run_cli(base + "--position 20000,10,0 -o b.png", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("km outside the scene's bounds"), std::string::npos) << r.err;
  r = run_cli(base + "--position 10,10,10 -o c.png", dir.path());
  EXPECT_EQ(r.err.find("outside the scene"), std::string::npos) << r.err;
}

// --at-lla 95,... failed with a library field name
// (point.lat_deg), after the scene had loaded; track errors came after the
// scene load too.
TEST(CliOptions, PositionAndTrackErrorsNameTheOptionBeforeTheSceneLoads) {
  TempDir dir;
  CliRun r = run_cli("render --scene " + demo() + " --at-lla 95,8.8,250 -o a.png", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(first_line(r.err), "--at-lla: latitude must be in [-90, 90] degrees, got 95");
  EXPECT_EQ(r.err.find("loaded"), std::string::npos) << r.err;
  write_text(dir.file("bad.csv"), "time_s,x_m,y_m\n0,0,0\n1,abc,4\n");
  r = run_cli("flight --scene " + demo() + " --track bad.csv --no-movie --out f", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(first_line(r.err).find("bad.csv:3"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("loaded"), std::string::npos) << r.err;
}

// --agent out.json wrote CSV into a .json file.
TEST(CliOptions, AgentOutputNeedsACsvOrNpyName) {
  TempDir dir;
  const CliRun r = run_cli("render --scene " + demo() + " --quality fast -o v.png --agent out.json", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(first_line(r.err), "--agent: must end in .csv or .npy, got 'out.json'");
  EXPECT_TRUE(files_in(dir.path()).empty());
}

// the left eye's azimuths were not normalised (-268.6..89.9) and
// the first printed as "-0".
TEST(CliOptions, AgentAzimuthsAreInPlusMinus180WithoutMinusZero) {
  TempDir dir;
  const CliRun r = run_cli("render --scene " + demo() + " --quality fast -o v.png --agent a.csv", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(read_text(dir.file("a.csv")));
  std::string line;
  std::getline(in, line);
  int rows = 0;
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::string eye, index, az;
    std::getline(cells, eye, ',');
    std::getline(cells, index, ',');
    std::getline(cells, az, ',');
    const double a = std::stod(az);
    EXPECT_TRUE(a > -180 && a <= 180) << line;
    EXPECT_NE(az, "-0") << line;
    ++rows;
  }
  EXPECT_EQ(rows, 10928);
}

// eye plot and eye export replaced their default outputs, while
// eye generate and render refuse.
TEST(CliOptions, EyePlotAndExportKeepAnExistingDefaultOutput) {
  TempDir dir;
  for (const auto& [cmd, file] : {std::pair{"eye export", "eye.eye"}, std::pair{"eye plot", "eye.png"}}) {
    write_text(dir.file(file), "precious\n");
    const CliRun r = run_cli(cmd, dir.path());
    EXPECT_EQ(r.exit_code, 2) << cmd;
    EXPECT_NE(r.err.find("exists; pass -o FILE or --force"), std::string::npos) << r.err;
    EXPECT_EQ(read_text(dir.file(file)), "precious\n") << cmd;
  }
  ASSERT_EQ(run_cli("eye export --force", dir.path()).exit_code, 0);
  EXPECT_NE(read_text(dir.file("eye.eye")), "precious\n");
}

// species files accepted v_min > v_max and h_min > h_mid.
TEST(CliOptions, SpeciesMinimaAboveTheirMaximaAreErrors) {
  TempDir dir;
  auto species = nlohmann::json::parse(read_text(data_path("data/species/honeybee.json")));
  auto bad = species;
  bad["interommatidial_deg"]["v_min"] = 5.0;  // v_max is 4.5
  write_text(dir.file("v.json"), bad.dump());
  CliRun r = run_cli("eye generate --species v.json -o v.csv", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("v.json:1: interommatidial_deg.v_min: must not exceed v_max (5 > 4.5)"), std::string::npos) << r.err;
  bad = species;
  bad["interommatidial_deg"]["h_min"] = 4.0;  // h_mid is 3.7
  write_text(dir.file("h.json"), bad.dump());
  r = run_cli("eye generate --species h.json -o h.csv", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("h.json:1: interommatidial_deg.h_min: must not exceed h_mid (4 > 3.7)"), std::string::npos) << r.err;
}

// validation.md called any border "Seidl & Kaiser 1981".
TEST(CliOptions, ValidationNamesTheBorderDataTheUserGave) {
  TempDir dir;
  write_text(dir.file("mine.csv"), read_text(data_path("data/borders/seidl1981_honeybee.csv")));
  ASSERT_EQ(run_cli("eye validate --border-table mine.csv -o v", dir.path()).exit_code, 0);
  const std::string md = read_text(dir.file("v/validation.md"));
  EXPECT_NE(md.find("## Outline vs the measured border (border points of mine.csv)"), std::string::npos);
  EXPECT_EQ(md.find("Seidl & Kaiser"), std::string::npos);
  ASSERT_EQ(run_cli("eye validate -o w", dir.path()).exit_code, 0);
  EXPECT_NE(read_text(dir.file("w/validation.md")).find("(Seidl & Kaiser 1981)"), std::string::npos);
}

// The option rules cannot go stale: docs/cli.md is the binary's command tree.
TEST(CliOptions, DocsCliMdIsTheBinarysCommandTree) {
  TempDir dir;
  ASSERT_EQ(run_cli("help-tree --format markdown", dir.path()).exit_code, 0);
  EXPECT_EQ(out_of(dir.path()), read_text(data_path("docs/cli.md")))
      << "regenerate: build/apps/beeview help-tree --format markdown > docs/cli.md";
}

// Review of the fixes: looking straight down with --direction must still work
// (the default up hint falls back to another axis); an --up the user gave
// that is parallel to the direction is an error naming --up.
TEST(CliOptions, StraightDownWorksAndOnlyAGivenParallelUpIsAnError) {
  TempDir dir;
  const std::string base = "render --scene " + demo() + " --camera pinhole --width 8 --height 8 ";
  CliRun r = run_cli(base + "--direction 0,-1,0 -o a.png", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = run_cli(base + "--direction 0,0,1 --up 0,0,2 -o b.png", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(first_line(r.err), "--up: must not be parallel to --direction");
}

// Review of the fixes: the bench commands offer only the options they use
// (bench accuracy varies sampling and texture lookups itself; bench effects
// switches the effects itself).
TEST(CliOptions, BenchCommandsRefuseTheOptionsTheyVaryThemselves) {
  TempDir dir;
  for (const std::string& args : {std::string("bench accuracy --samples 7"), std::string("bench accuracy --quality fast"),
                                  std::string("bench accuracy --texture-filter nearest"),
                                  std::string("bench effects --sun 90,10"), std::string("bench effects --haze 5"),
                                  std::string("bench effects --acceptance-rule local"),
                                  std::string("bench render --eye-layout rows")}) {
    const CliRun r = run_cli(args, dir.path());
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find(args.substr(args.rfind(" --") + 1, args.find(' ', args.rfind(" --") + 1) - args.rfind(" --") - 1)),
              std::string::npos)
        << args << ": " << r.err;
  }
}

// Review of the fixes: options that nothing reads in a combination are errors
// there: --species with an eye file's own angles, filtered lookups with the
// pinhole camera, --height-above-ground for a track whose fixes all have heights.
TEST(CliOptions, OptionsNothingReadsInACombinationAreErrors) {
  TempDir dir;
  const std::string am = "'" + data_path("data/eyes/AM_60185-real.eye") + "'";
  const std::string species = "'" + data_path("data/species/template.json") + "'";
  CliRun r = run_cli("render --scene " + demo() + " --eye-file " + am + " --species " + species + " -o a.png", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(first_line(r.err).rfind("--species: has no effect with --eye-file", 0), 0u) << r.err;
  r = run_cli("render --scene " + demo() + " --eye-file " + am + " --species " + species +
                  " --acceptance-rule constant --quality fast -o b.png",
              dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;  // the constant rule reads the species' angle
  r = run_cli("render --scene " + demo() + " --camera pinhole --texture-filter filtered -o c.png", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(first_line(r.err).rfind("--texture-filter: filtered lookups follow", 0), 0u) << r.err;
  write_text(dir.file("h.csv"), "time_s,x_m,y_m,h_m\n0,0,0,3\n1,3,4,3\n");
  r = run_cli("flight --scene " + demo() + " --track h.csv --height-above-ground 7 --no-movie --out f", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(first_line(r.err).find("--height-above-ground: every fix of h.csv has its own height"), std::string::npos)
      << r.err;
}

// Review of the fixes: flight.json did not record the effects, the texture
// filter or the skydome, so a resumed flight with --haze kept the frames
// rendered without it. Every setting that changes a frame is in the sidecar.
TEST(CliOptions, ResumedFlightWithOtherEffectsIsRefused) {
  TempDir dir;
  const std::string base = "flight --scene " + demo() + " --track '" + short_track(dir) + "' --quality fast --no-movie --out f ";
  ASSERT_EQ(run_cli(base, dir.path()).exit_code, 0);
  const std::string frame0 = read_text(dir.file("f/frames/frame_000000.png"));
  for (const char* other : {"--haze 50", "--texture-filter nearest", "--no-skydome", "--sun 90,30"}) {
    const CliRun r = run_cli(base + other, dir.path());
    EXPECT_EQ(r.exit_code, 2) << other << ": " << r.err;
    EXPECT_NE(r.err.find("flight.json: the output folder holds frames of a different flight or settings"),
              std::string::npos)
        << other << ": " << r.err;
    EXPECT_EQ(read_text(dir.file("f/frames/frame_000000.png")), frame0) << other;
  }
  const CliRun same = run_cli(base, dir.path());  // the same settings resume
  EXPECT_EQ(same.exit_code, 0) << same.err;
  const auto sidecar = nlohmann::json::parse(read_text(dir.file("f/flight.json")));
  EXPECT_EQ(sidecar.at("texture_filter"), "bilinear");
  EXPECT_EQ(sidecar.at("effects").at("skydome"), true);
  EXPECT_EQ(sidecar.at("skydome_fnv1a64").get<std::string>().size(), 16u);
}

// Review of the fixes: season plan/render/verify/slurm and bench season
// accepted --demo-triangles for a manifest that names its own scene, and
// ignored it.
TEST(CliOptions, DemoTrianglesWithAManifestsOwnSceneIsAnError) {
  TempDir dir;
  write_text(dir.file("t.csv"), "time_s,x_m,y_m,z_m\n0,0,0.5,0\n1,0.1,0.5,0\n");
  write_text(dir.file("own.json"), "{\"scene\": \"" + kCanvas + "\", \"flights\": [{\"track\": \"t.csv\", \"format\": \"scene\"}]}");
  write_text(dir.file("demo.json"), "{\"flights\": [{\"track\": \"demo\", \"fps\": 0.2}]}");
  for (const char* cmd : {"season plan --calibrate 0", "season verify", "season render", "bench season",
                          "season slurm --shards 2 -o job.sbatch"}) {
    const CliRun r = run_cli(std::string(cmd) + " own.json --demo-triangles 20000", dir.path());
    EXPECT_EQ(r.exit_code, 2) << cmd << ": " << r.err;
    EXPECT_EQ(first_line(r.err), "--demo-triangles: sizes the demo terrain; own.json names its own scene (" + kCanvas + ")")
        << cmd;
  }
  const CliRun demo_plan = run_cli("season plan --calibrate 0 demo.json --demo-triangles 20000", dir.path());
  EXPECT_EQ(demo_plan.exit_code, 0) << demo_plan.err;
  const CliRun own_plan = run_cli("season plan --calibrate 0 own.json", dir.path());
  EXPECT_EQ(own_plan.exit_code, 0) << own_plan.err;
}

// Review of the fixes: flight on a plain OBJ with the default (radar) track
// format failed naming only the track file and "scene.georef.json"; it names
// --scene, the sidecar it looked for and the way out.
TEST(CliOptions, RadarTrackOnAPlainObjNamesTheSceneAndItsSidecar) {
  TempDir dir;
  const CliRun r = run_cli("flight --scene '" + kCanvas + "' --track '" + short_track(dir) + "' --no-movie --out f", dir.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(first_line(r.err), "--scene: a radar track (--track-format radar, the default) needs a georeferenced scene, and " +
                                   kCanvas.substr(0, kCanvas.size() - 4) +
                                   ".georef.json does not exist; for a track in scene coordinates give --track-format scene");
  EXPECT_FALSE(std::filesystem::exists(dir.file("f")));
}
