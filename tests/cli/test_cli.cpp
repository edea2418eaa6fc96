// The beeview command line as a user runs it: files, exit codes, messages.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>

#include "beeview/eyemodel/ommatidia_csv.h"
#include "agent_util.h"
#include "cli_util.h"
#include "test_util.h"

using beeview::test::read_text;
using beeview::test::TempDir;
using beeview::test::write_text;

using beeview::test::CliRun;
using beeview::test::files_in;
using beeview::test::out_of;
using beeview::test::png_size;
using beeview::test::run_cli;

TEST(Cli, EyeGenerateThesisReproducesPublishedCsv) {
  TempDir dir;
  const CliRun r = run_cli("eye generate --profile thesis --border linear -o thesis.csv", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("wrote 5440 ommatidia"), std::string::npos) << r.err;
  const auto got = beeview::eye::load_ommatidia_csv(dir.file("thesis.csv"));
  const auto ref =
      beeview::eye::load_ommatidia_csv(std::string(BEEVIEW_TEST_DATA_DIR) + "/ommatidia_reference_linear.csv");
  ASSERT_EQ(got.size(), ref.size());
  for (std::size_t i = 0; i < ref.size(); ++i) {
    ASSERT_NEAR(got[i].azimuth_deg, ref[i].azimuth_deg, 1e-9) << "row " << i + 1;
    ASSERT_NEAR(got[i].elevation_deg, ref[i].elevation_deg, 1e-9) << "row " << i + 1;
  }
  // 17 significant digits, no header, two columns.
  const std::string text = read_text(dir.file("thesis.csv"));
  EXPECT_EQ(text.substr(0, text.find('\n')), "3.6999999978920775,0");
}

TEST(Cli, EyeGenerateDefaultOutputIsNeverSilentlyOverwritten) {
  TempDir dir;
  ASSERT_EQ(run_cli("eye generate", dir.path()).exit_code, 0);
  const std::string file = dir.file("ommatidia-clean-linear.csv");
  ASSERT_TRUE(std::filesystem::exists(file));
  write_text(file, "precious\n");
  const CliRun again = run_cli("eye generate", dir.path());
  EXPECT_NE(again.exit_code, 0);
  EXPECT_NE(again.err.find("exists"), std::string::npos) << again.err;
  EXPECT_EQ(read_text(file), "precious\n");
  EXPECT_EQ(run_cli("eye generate --force", dir.path()).exit_code, 0);
  EXPECT_EQ(beeview::eye::parse_ommatidia_csv(read_text(file), file).size(), 5464u);
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>{"ommatidia-clean-linear.csv"});
}

TEST(Cli, EyeBorderTabulatesBothSides) {
  TempDir dir;
  const CliRun r = run_cli("eye border --from -80 --to 80 --step 10", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = out_of(dir.path());
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "elevation,lateral,frontal");
  EXPECT_NE(csv.find("\n0,156.69999999999999,-14.5\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n-80,300,-200\n"), std::string::npos);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 18);  // header + 17 rows

  const CliRun fc = run_cli("eye border --border fritsch-carlson --from 7.52 --to 7.52 --step 1", dir.path());
  ASSERT_EQ(fc.exit_code, 0);
  const std::string row = out_of(dir.path()).substr(std::string("elevation,lateral,frontal\n").size());
  EXPECT_NEAR(std::stod(row.substr(row.rfind(',') + 1)), -14.3448, 1e-4);  // R's overshoot
}

TEST(Cli, EyeBorderRejectsBadRanges) {
  TempDir dir;
  for (const char* args : {"--from 0 --to 10 --step 0", "--from 0 --to 10 --step -1",
                           "--from 10 --to 0 --step 1", "--from nan --to 0 --step 1"}) {
    const CliRun r = run_cli(std::string("eye border ") + args, dir.path());
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_FALSE(r.err.empty()) << args;
  }
}

TEST(Cli, EyePlotWritesAPngOfTheDocumentedSize) {
  TempDir dir;
  const CliRun r = run_cli("eye plot -o eye.png", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string png = read_text(dir.file("eye.png"));
  EXPECT_EQ(png_size(png), std::make_pair(1200, 650));
  EXPECT_GT(png.size(), 20000u);  // a real plot, not an empty canvas
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>{"eye.png"});
}

TEST(Cli, BadSpeciesFileGivesClearErrorAndNoOutput) {
  TempDir dir;
  write_text(dir.file("nan.json"), "{\n  \"name\": \"x\",\n  \"pole_guard_deg\": NaN\n}\n");
  const CliRun r = run_cli("eye generate --species nan.json -o out.csv", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nan.json:3:"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("out.csv")));

  write_text(dir.file("dup.csv"),
             "elevation_1_2,azimuth_max_1_2,elevation_3_4,azimuth_max_3_4\n0,150,0,-14\n0,151,10,-15\n");
  const CliRun d = run_cli("eye generate --border-table dup.csv -o out.csv", dir.path());
  EXPECT_EQ(d.exit_code, 2);
  EXPECT_NE(d.err.find("dup.csv"), std::string::npos) << d.err;
  EXPECT_NE(d.err.find("duplicate elevation"), std::string::npos) << d.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("out.csv")));

  const CliRun missing = run_cli("eye generate --species nowhere.json -o out.csv", dir.path());
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.err.find("nowhere.json"), std::string::npos) << missing.err;
  EXPECT_EQ(files_in(dir.path()), (std::vector<std::string>{"dup.csv", "nan.json"}));
}

TEST(Cli, ShippedSpeciesFileGivesTheBuiltInEye) {
  TempDir dir;
  ASSERT_EQ(run_cli("eye generate -o a.csv", dir.path()).exit_code, 0);
  ASSERT_EQ(run_cli("eye generate --species '" BEEVIEW_SOURCE_DIR "/data/species/honeybee.json' -o b.csv",
                    dir.path())
                .exit_code,
            0);
  EXPECT_EQ(read_text(dir.file("a.csv")), read_text(dir.file("b.csv")));
}

// ---------------------------------------------------------------- render

using beeview::test::shared_dir;
using beeview::test::small_demo;

TEST(Cli, DemoSceneWritesObjMtlAndTextures) {
  const std::string obj = small_demo(shared_dir());
  for (const char* f : {"scene.obj", "scene.mtl", "ground.jpg", "leaves.png", "bark.png"})
    EXPECT_TRUE(std::filesystem::exists(shared_dir().file(std::string("demo/") + f))) << f;
  const std::string text = read_text(obj);
  std::size_t faces = 0;
  for (std::size_t at = text.find("\nf "); at != std::string::npos; at = text.find("\nf ", at + 1)) ++faces;
  EXPECT_GT(faces, 18000u);  // "about" the requested 20000 triangles
  EXPECT_LT(faces, 22000u);
}

TEST(Cli, RenderBeeViewWithAgentOutput) {
  TempDir dir;
  const CliRun r = run_cli("render --scene '" + small_demo(shared_dir()) +
                               "' --height-above-ground 5 --samples 16 -o bee.png --agent agent.csv",
                           dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(png_size(read_text(dir.file("bee.png"))), std::make_pair(452, 524));  // clean honeybee, 4 px
  const std::string csv = read_text(dir.file("agent.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2 * 5464 + 1);
  ASSERT_EQ(run_cli("render --scene '" + small_demo(shared_dir()) + "' --samples 4 -o b2.png --agent agent.npy",
                    dir.path()).exit_code, 0);
  const std::string npy = read_text(dir.file("agent.npy"));
  EXPECT_EQ(npy.compare(0, 6, "\x93NUMPY"), 0);
  EXPECT_GE(npy.size(), 2u * 5464 * 7 * 8);
}

// A scene given as PLY (--scene x.ply, any case of the extension) renders as
// the same scene given as OBJ: the test canvas (data/test_canvas) written as
// a PLY with its texture named in a TextureFile comment, and its two
// triangles as tinyobjloader makes them of the OBJ's quad, gives the same bee
// view and agent output, byte for byte.
TEST(Cli, PlySceneRendersAsTheSameSceneInObj) {
  TempDir dir;
  const std::string canvas = BEEVIEW_SOURCE_DIR "/data/test_canvas/";
  std::filesystem::copy_file(canvas + "test_image.ppm", dir.file("canvas.ppm"));
  write_text(dir.file("canvas.PLY"),
             "ply\nformat ascii 1.0\ncomment TextureFile canvas.ppm\nelement vertex 4\nproperty float x\n"
             "property float y\nproperty float z\nproperty float s\nproperty float t\nelement face 2\n"
             "property list uchar int vertex_indices\nend_header\n1 -1 0 0.0001 0.0001\n1 1 0 0.9999 0.0001\n"
             "-1 -1 0 0.0001 0.9999\n-1 1 0 0.9999 0.9999\n3 0 1 3\n3 0 3 2\n");
  const std::string view = " --position 0.3,0.2,2.5 --look-at 0,0.1,0 --samples 4";
  const CliRun obj = run_cli("render --scene '" + canvas + "test_scene.obj'" + view + " -o obj.png --agent obj.csv", dir.path());
  ASSERT_EQ(obj.exit_code, 0) << obj.err;
  const CliRun ply = run_cli("render --scene canvas.PLY" + view + " -o ply.png --agent ply.csv", dir.path());
  ASSERT_EQ(ply.exit_code, 0) << ply.err;
  EXPECT_NE(ply.err.find("loaded canvas.PLY (2 triangles"), std::string::npos) << ply.err;
  EXPECT_EQ(ply.err.find("warning"), std::string::npos) << ply.err;
  EXPECT_EQ(read_text(dir.file("ply.png")), read_text(dir.file("obj.png")));
  EXPECT_EQ(read_text(dir.file("ply.csv")), read_text(dir.file("obj.csv")));
  EXPECT_GT(read_text(dir.file("ply.csv")).size(), 100000u);
}

// --agent's dir columns: each ommatidium's axis in the world frame for the
// pose rendered (its azimuth/elevation direction turned by the camera's
// rotation, unit length), for every kind of eye: the zone-model eye, an
// ommatidia CSV and a .eye file, in CSV and NPY output.
TEST(Cli, AgentDirectionsAreEachAxisInTheWorldForEveryEye) {
  TempDir dir;
  const std::string scene = " --scene '" BEEVIEW_SOURCE_DIR "/data/test_canvas/test_scene.obj'";
  const std::string pose = " --position 0.3,0.2,2.5 --look-at 0,0.1,0 --samples 1";
  const Eigen::Matrix3d rotation = beeview::test::look_rotation(Eigen::Vector3d(-0.3, -0.1, -2.5));
  const std::string eyes[3] = {"", " --eye '" BEEVIEW_TEST_DATA_DIR "/ommatidia_reference_linear.csv'",
                               " --eye-file '" BEEVIEW_SOURCE_DIR "/data/eyes/AM_60185-real.eye'"};
  for (const std::string& eye : eyes) {
    SCOPED_TRACE(eye);
    const CliRun r = run_cli("render" + scene + pose + eye + " -o bee.png --agent agent.csv", dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto rows = beeview::test::parse_agent_csv(read_text(dir.file("agent.csv")));
    ASSERT_GT(rows.size(), 6000u);
    const Eigen::Vector3d first = rotation * beeview::test::camera_direction(rows[0][2], rows[0][3]);
    EXPECT_LT((Eigen::Vector3d(rows[0][7], rows[0][8], rows[0][9]) - first).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_EQ(beeview::test::expect_agent_directions(rows, rotation), rows.size());
    // The NPY holds the same 10 columns (the CSV prints the float colours to 9 digits).
    ASSERT_EQ(run_cli("render" + scene + pose + eye + " -o bee.png --agent agent.npy", dir.path()).exit_code, 0);
    const std::string npy = read_text(dir.file("agent.npy"));
    const std::size_t header = 10 + static_cast<unsigned char>(npy[8]) + 256 * static_cast<unsigned char>(npy[9]);
    ASSERT_EQ(npy.size(), header + rows.size() * 10 * 8);
    double last[10];
    std::memcpy(last, npy.data() + npy.size() - sizeof last, sizeof last);
    for (int c = 0; c < 10; ++c) EXPECT_NEAR(last[c], rows.back()[c], c >= 4 && c < 7 ? 1e-8 : 0) << c;
  }
}

TEST(Cli, RenderPinholeAndPanoramicSizes) {
  TempDir dir;
  const std::string scene = "--scene '" + small_demo(shared_dir()) + "'";
  ASSERT_EQ(run_cli("render " + scene + " --camera pinhole --width 64 --height 32 -o p.png", dir.path()).exit_code, 0);
  EXPECT_EQ(png_size(read_text(dir.file("p.png"))), std::make_pair(64, 32));
  ASSERT_EQ(run_cli("render " + scene + " --camera panoramic --width 90 --hfov 360 --vfov 120 -o q.png", dir.path()).exit_code, 0);
  EXPECT_EQ(png_size(read_text(dir.file("q.png"))), std::make_pair(90, 30));
}

TEST(Cli, RenderWithoutArgumentsUsesTheCachedDemoScene) {
  TempDir dir;
  const std::string env = "BEEVIEW_CACHE_DIR='" + dir.file("cache") + "' ";
  // --demo-triangles keeps the test small; everything else is the default.
  const std::string cmd = "cd '" + dir.path() + "' && " + env + "'" BEEVIEW_EXE "' render --demo-triangles 20000 2> err.txt";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text(dir.file("err.txt"));
  EXPECT_EQ(png_size(read_text(dir.file("bee-view.png"))), std::make_pair(452, 524));
  EXPECT_TRUE(std::filesystem::exists(dir.file("cache/demo-scene-v3-20000/scene.obj")));
  EXPECT_NE(read_text(dir.file("err.txt")).find("generating the demo scene"), std::string::npos);
  // Second run: the scene is reused, and the existing default output is kept.
  EXPECT_NE(std::system(cmd.c_str()), 0);
  EXPECT_NE(read_text(dir.file("err.txt")).find("exists"), std::string::npos);
  EXPECT_EQ(read_text(dir.file("err.txt")).find("generating"), std::string::npos);
}

TEST(Cli, RenderBadInputGivesClearErrorsAndNoOutput) {
  TempDir dir;
  const std::string scene = "--scene '" + small_demo(shared_dir()) + "'";
  struct Case {
    std::string args, expect;
  };
  write_text(dir.file("bad.obj"), "mtllib bad.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl m\nf 1/1 2/1 3/1\n");
  write_text(dir.file("bad.mtl"), "newmtl m\nmap_Kd missing.png\n");
  write_text(dir.file("idx.obj"), "v 0 0 0\nv 1 0 0\nf 1 2 7\n");
  const Case cases[] = {
      {scene + " --position nan,0,0", "--position"},
      {scene + " --camera pinhole --width 0", "width"},
      {scene + " --camera panoramic --vfov 200", "vfov"},
      {scene + " --samples 0", "samples"},
      {scene + " --look-at 0,0,0 --position 0,0,0", "--look-at: must differ from the camera position"},
      {"--scene bad.obj", "missing.png"},
      {"--scene idx.obj --position 0,0,1", "idx.obj"},
      {"--scene nowhere.obj", "nowhere.obj"},
      {scene + " --height-above-ground nan", "--height-above-ground"},
      {scene + " --height-above-ground -3", "--height-above-ground"},
  };
  for (const auto& c : cases) {
    const CliRun r = run_cli("render " + c.args + " -o out.png", dir.path());
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << " -> " << r.err;
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_FALSE(std::filesystem::exists(dir.file("out.png"))) << c.args;
    EXPECT_FALSE(std::filesystem::exists(dir.file("agent.csv"))) << c.args;
  }
  // An output name no image writer knows is refused before any work, and the
  // agent file is not written either.
  const CliRun bad_ext = run_cli("render " + scene + " --samples 4 --agent agent.csv -o out.xyz", dir.path());
  EXPECT_EQ(bad_ext.exit_code, 2);
  EXPECT_NE(bad_ext.err.find("out.xyz"), std::string::npos) << bad_ext.err;
  EXPECT_EQ(bad_ext.err.find("loaded"), std::string::npos);  // refused before loading the scene
  EXPECT_FALSE(std::filesystem::exists(dir.file("agent.csv")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("out.xyz")));
  // A `usemtl` name the MTL does not define gets the default material (no error).
  write_text(dir.file("u.obj"), "v -1 -1 -1\nv 1 -1 -1\nv 0 1 -1\nusemtl undefined\nf 1 2 3\n");
  EXPECT_EQ(run_cli("render --scene u.obj --camera pinhole --position 0,0,0 -o u.png", dir.path()).exit_code, 0);
}

// ---------------------------------------------------------------- flight

namespace {
const char* kShortTrack = "time_s,x_m,y_m\n0,0,0\n1,3,4\n2,6,9\n3,8,15\n5,9,24\n6,12,27\n";
std::string flight_args(const std::string& scene, const std::string& track, const std::string& out, int samples = 4) {
  return "flight --scene '" + scene + "' --track '" + track + "' --fps 2 --samples " + std::to_string(samples) +
         " --out '" + out + "'";
}
std::vector<std::string> frame_files(const std::string& dir) {
  std::vector<std::string> names;
  if (!std::filesystem::exists(dir)) return names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}
}  // namespace

TEST(Cli, FlightWritesFramesTiffMovieAndAReloadableSidecar) {
  TempDir dir;
  write_text(dir.file("track.csv"), kShortTrack);
  const CliRun r = run_cli(flight_args(small_demo(shared_dir()), "track.csv", "out") + " --tiff out/flight.tif", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto frames = frame_files(dir.file("out/frames"));
  ASSERT_EQ(frames.size(), 12u);  // 6 s x 2 fps
  EXPECT_EQ(frames.front(), "frame_000000.png");
  EXPECT_EQ(png_size(read_text(dir.file("out/frames/frame_000011.png"))), std::make_pair(452, 524));
  const std::string mp4 = read_text(dir.file("out/flight.mp4"));
  EXPECT_GT(mp4.size(), 1000u);
  EXPECT_EQ(mp4.substr(4, 4), "ftyp");  // an MP4 container
  const std::string tif = read_text(dir.file("out/flight.tif"));
  EXPECT_EQ(tif.substr(0, 2), "II");  // little-endian TIFF
  EXPECT_GT(tif.size(), 12u * 1000);
  const auto sidecar = nlohmann::json::parse(read_text(dir.file("out/flight.json")));
  EXPECT_EQ(sidecar["frame_count"], 12);
  EXPECT_EQ(sidecar["frames"].size(), 12u);
  EXPECT_EQ(sidecar["frames"][3]["file"], "frames/frame_000003.png");
  EXPECT_NEAR(sidecar["frames"][3]["time_s"].get<double>(), 1.5, 1e-12);
  EXPECT_NEAR(sidecar["frames"][0]["lat_deg"].get<double>(), 50.8153, 1e-6);  // the demo world's radar site
  EXPECT_EQ(sidecar["track_fnv1a64"].get<std::string>().size(), 16u);
}

// Acceptance: SIGKILL during a render, rerun: every frame exactly once and
// byte-identical to an uninterrupted run; two shards make the same frames.
TEST(Cli, FlightSurvivesSigkillAndShardsAddUpToTheSameFrames) {
  TempDir dir;
  write_text(dir.file("track.csv"), kShortTrack);
  const std::string scene = small_demo(shared_dir());
  ASSERT_EQ(run_cli(flight_args(scene, "track.csv", "ref") + " --no-movie", dir.path()).exit_code, 0);
  // Another flight (other fps) into the same folder is refused: no mixed movies.
  const CliRun mixed = run_cli("flight --scene '" + scene + "' --track track.csv --fps 1 --samples 4 --out ref --no-movie",
                               dir.path());
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_NE(mixed.err.find("different flight"), std::string::npos) << mixed.err;
  // So is a different eye of the same size (the same ommatidia, another acceptance angle).
  const CliRun other_eye = run_cli(flight_args(scene, "track.csv", "ref") + " --acceptance-deg 3 --no-movie", dir.path());
  EXPECT_EQ(other_eye.exit_code, 2);
  EXPECT_NE(other_eye.err.find("different flight"), std::string::npos) << other_eye.err;
  EXPECT_EQ(frame_files(dir.file("ref/frames")).size(), 12u);

  // Start a render and kill it after a few frames.
  const std::string cmd = "cd '" + dir.path() + "' && exec '" BEEVIEW_EXE "' " + flight_args(scene, "track.csv", "killed", 400) +
                          " --no-movie 2> /dev/null";
  const pid_t pid = beeview::test::start_in_background(cmd);
  ASSERT_GE(pid, 0);
  for (int i = 0; i < 600 && frame_files(dir.file("killed/frames")).size() < 3; ++i) usleep(20000);
  beeview::test::kill_and_reap(pid);
  const std::size_t before = frame_files(dir.file("killed/frames")).size();
  EXPECT_GE(before, 1u);
  EXPECT_LT(before, 12u) << "the render finished before it could be killed";
  // The complete frames' identities (inode, modification time): a frame
  // rendered again is a new file, renamed into place.
  std::map<std::string, std::pair<ino_t, std::int64_t>> kept;
  for (const auto& f : frame_files(dir.file("killed/frames"))) {
    if (f.rfind("frame_", 0) != 0 || f.size() < 4 || f.substr(f.size() - 4) != ".png") continue;  // a temporary
    struct stat st {};
    ASSERT_EQ(stat(dir.file("killed/frames/" + f).c_str(), &st), 0);
    kept[f] = {st.st_ino, static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec};
  }
  // Rerun with the same settings as the reference: completes the frame set,
  // rendering only the missing frames.
  const CliRun again = run_cli(flight_args(scene, "track.csv", "killed", 400) + " --no-movie", dir.path());
  ASSERT_EQ(again.exit_code, 0) << again.err;
  std::size_t complete = 0;  // frames written atomically before the kill: each is complete
  for (const auto& [f, id] : kept) {
    struct stat st {};
    ASSERT_EQ(stat(dir.file("killed/frames/" + f).c_str(), &st), 0);
    complete += st.st_ino == id.first &&
                static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec == id.second;
  }
  EXPECT_EQ(complete, kept.size()) << "the rerun rendered frames that were already complete";
  EXPECT_GE(complete, 1u);
  EXPECT_NE(again.err.find("rendered " + std::to_string(12 - complete) + " frames, kept " + std::to_string(complete) +
                           " already complete"),
            std::string::npos)
      << again.err;
  ASSERT_EQ(run_cli(flight_args(scene, "track.csv", "ref400", 400) + " --no-movie", dir.path()).exit_code, 0);
  const auto killed = frame_files(dir.file("killed/frames")), ref = frame_files(dir.file("ref400/frames"));
  ASSERT_EQ(killed, ref);  // no temporary files left, nothing missing
  for (const auto& f : ref)
    EXPECT_EQ(read_text(dir.file("killed/frames/" + f)), read_text(dir.file("ref400/frames/" + f))) << f;

  // Shards 0/2 and 1/2 into one folder: the same frames as one run.
  ASSERT_EQ(run_cli(flight_args(scene, "track.csv", "sharded") + " --no-movie --shard 0/2", dir.path()).exit_code, 0);
  EXPECT_EQ(frame_files(dir.file("sharded/frames")).size(), 6u);
  ASSERT_EQ(run_cli(flight_args(scene, "track.csv", "sharded") + " --no-movie --shard 1/2", dir.path()).exit_code, 0);
  const auto sharded = frame_files(dir.file("sharded/frames")), one = frame_files(dir.file("ref/frames"));
  ASSERT_EQ(sharded, one);
  for (const auto& f : one) EXPECT_EQ(read_text(dir.file("sharded/frames/" + f)), read_text(dir.file("ref/frames/" + f))) << f;
}

TEST(Cli, FlightBadTracksNameTheLineAndWriteNothing) {
  TempDir dir;
  const std::string scene = small_demo(shared_dir());
  const std::pair<const char*, const char*> cases[] = {
      {"time_s,x_m,y_m\n0,0,0\n2,1,1\n1,2,2\n", "bad.csv:4: time_s"},
      {"time_s,x_m,y_m\n0,0,0\n1,nan,1\n", "bad.csv:3: x_m"},
      {"time_s,x_m,y_m,colour\n0,0,0,1\n", "bad.csv:1: colour"},
      {"", "empty"},
  };
  for (const auto& [text, expect] : cases) {
    write_text(dir.file("bad.csv"), text);
    const CliRun r = run_cli(flight_args(scene, "bad.csv", "out"), dir.path());
    EXPECT_EQ(r.exit_code, 2) << text;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("out"))) << text;
  }
  write_text(dir.file("bad.csv"), "time_s,lat,lon\n0,50.8,8.8\n1,91,8.8\n");
  const CliRun lla = run_cli(flight_args(scene, "bad.csv", "out") + " --track-format lla", dir.path());
  EXPECT_EQ(lla.exit_code, 2);
  EXPECT_NE(lla.err.find("bad.csv:3: lat"), std::string::npos) << lla.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("out")));
}

TEST(Cli, GeoreferencedPositionsAndHeadings) {
  TempDir dir;
  const std::string scene = "render --scene '" + small_demo(shared_dir()) + "' --camera pinhole --width 8 --height 8 ";
  // The demo world's origin and radar are at 50.8153 N, 8.8782 E, 245 m; x east, y up, z south.
  CliRun r = run_cli(scene + "--at-radar 100,50,3 --heading 90 -o a.png", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("heading 90.0 deg"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(scene 100,"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(",-50)"), std::string::npos) << r.err;
  r = run_cli(scene + "--at-lla 50.8153,8.8782,255 -o b.png", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(",10,"), std::string::npos) << r.err;  // 10 m above the origin
  r = run_cli(scene + "--at-utm 32n,491419.457,5629292.946,250 -o c.png", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli(scene + "--at-utm 99q,1,2,3 -o d.png", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("d.png")));
  r = run_cli(scene + "--at-radar 1,2 --position 0,0,0 -o e.png", dir.path());
  EXPECT_EQ(r.exit_code, 2);
}

TEST(Cli, BenchRenderReportsViewTimeLimitRatioLoadAndMemory) {
  TempDir dir;
  const CliRun r = run_cli("bench render --scene '" + small_demo(shared_dir()) + "' --samples 16 --views 2 --json b.json",
                           dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* line : {"rays per view", "view time", "renderer throughput", "limit (Embree only)", "ratio limit/view",
                           "scene load", "memory"})
    EXPECT_NE(out_of(dir.path()).find(line), std::string::npos) << line;
  const auto j = nlohmann::json::parse(read_text(dir.file("b.json")));
  EXPECT_EQ(j["rays_per_view"].get<std::size_t>(), 2u * 5464 * 16);
  EXPECT_EQ(j["view_s"].size(), 2u);
  EXPECT_EQ(j["limit_s"].size(), 2u);
  const double view = j["view_s_median"], limit = j["limit_s_median"];
  EXPECT_GT(view, 0.0);
  EXPECT_GT(limit, 0.0);
  EXPECT_NEAR(j["mrays_per_s"].get<double>(), 2.0 * 5464 * 16 / view / 1e6, 1e-6);
  EXPECT_GT(j["ratio_median"].get<double>(), 0.0);
  EXPECT_GT(j["peak_memory_mib"].get<double>(), j["memory_after_load_mib"].get<double>() * 0.5);
  EXPECT_GT(j["scene_load_s"].get<double>(), 0.0);
}
