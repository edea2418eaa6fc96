// The beeview command line as a user runs it: files, exit codes, messages.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "beeview/eyemodel/ommatidia_csv.h"
#include "test_util.h"

using beeview::test::read_text;
using beeview::test::TempDir;
using beeview::test::write_text;

namespace {

struct CliRun {
  int exit_code;
  std::string err;
};

// Runs `beeview ARGS` in folder `cwd`, capturing stderr.
CliRun run_cli(const std::string& args, const std::string& cwd) {
  const std::string err_file = cwd + "/.stderr";
  const std::string cmd = "cd '" + cwd + "' && '" BEEVIEW_EXE "' " + args + " 2> '" + err_file + "' > '" +
                          cwd + "/.stdout'";
  const int status = std::system(cmd.c_str());
  CliRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(err_file)};
  std::filesystem::remove(err_file);
  return r;
}

std::string out_of(const std::string& cwd) { return read_text(cwd + "/.stdout"); }

// Width and height from a PNG's IHDR chunk; {0,0} if not a PNG.
std::pair<int, int> png_size(const std::string& bytes) {
  static const std::string sig("\x89PNG\r\n\x1a\n", 8);
  if (bytes.size() < 24 || bytes.compare(0, 8, sig) != 0 || bytes.compare(12, 4, "IHDR") != 0)
    return {0, 0};
  auto be32 = [&](std::size_t i) {
    return (static_cast<unsigned char>(bytes[i]) << 24) | (static_cast<unsigned char>(bytes[i + 1]) << 16) |
           (static_cast<unsigned char>(bytes[i + 2]) << 8) | static_cast<unsigned char>(bytes[i + 3]);
  };
  return {static_cast<int>(be32(16)), static_cast<int>(be32(20))};
}

// Only the listed files exist in the folder (besides the capture files).
std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n != ".stdout" && n != ".stderr") names.push_back(n);
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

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
