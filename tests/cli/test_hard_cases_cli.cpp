// Hard cases of the command line (docs/hard-cases.md): NaN and infinity in every FLOAT
// option of every command and in --at-utm, and vectors that cannot define a
// direction. Each
// must be an error naming the option, exit 2, before any work, with no file
// written.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cli_util.h"
#include "test_util.h"

using beeview::test::data_path;
using beeview::test::files_in;
using beeview::test::out_of;
using beeview::test::run_cli;
using beeview::test::TempDir;

namespace {
// The FLOAT options (name, number of values) listed by `beeview CMD --help`.
struct FloatOption {
  std::string name;
  int values;
};
std::vector<FloatOption> float_options(const std::string& command) {
  TempDir dir;
  const auto r = run_cli(command + " --help", dir.path());
  EXPECT_EQ(r.exit_code, 0);
  std::vector<FloatOption> out;
  // "  --position FLOAT x 3   ...", "  --hfov FLOAT   ...", "  --distances FLOAT ...   ..."
  static const std::regex line(R"(^\s+(?:-\w,)?(--[a-z0-9-]+) FLOAT(?:=\S*)?(?: x (\d+))?)");
  std::istringstream help(out_of(dir.path()));
  for (std::string l; std::getline(help, l);) {
    std::smatch m;
    if (std::regex_search(l, m, line)) out.push_back({m[1], m[2].matched ? std::stoi(m[2]) : 1});
  }
  return out;
}

// The commands with FLOAT options (HardCases.CommandListCoversEveryCommandWithFloatOptions checks this list).
const char* const kCommandsWithFloats[] = {"eye border",     "eye export",    "eye fit-border", "render", "demo-site",
                                           "bench render",   "bench accuracy", "bench effects",  "flight", "sun"};

// Every leaf command of `beeview --help` ("eye border", "render", ...).
std::vector<std::string> leaf_commands(const std::string& prefix) {
  TempDir dir;
  EXPECT_EQ(run_cli(prefix + " --help", dir.path()).exit_code, 0) << prefix;
  std::istringstream help(out_of(dir.path()));
  std::vector<std::string> subs;
  bool in_list = false;
  for (std::string l; std::getline(help, l);) {
    if (l.rfind("Subcommands:", 0) == 0) {
      in_list = true;
      continue;
    }
    std::smatch m;
    static const std::regex sub(R"(^  ([a-z][a-z-]*)\s)");
    if (in_list && std::regex_search(l, m, sub)) subs.push_back(m[1]);
  }
  if (subs.empty()) return {prefix};
  std::vector<std::string> out;
  for (const std::string& s : subs)
    for (const std::string& leaf : leaf_commands(prefix.empty() ? s : prefix + " " + s)) out.push_back(leaf);
  return out;
}

class EveryFloatOption : public ::testing::TestWithParam<const char*> {};
}  // namespace

// The list of commands the NaN/inf case runs is exactly the set of commands
// whose --help lists a FLOAT option (13 leaf commands walked from `beeview --help`).
TEST(HardCases, CommandListCoversEveryCommandWithFloatOptions) {
  const std::vector<std::string> leaves = leaf_commands("");
  EXPECT_GE(leaves.size(), 13u);
  std::vector<std::string> with_floats;
  for (const std::string& c : leaves)
    if (!float_options(c).empty()) with_floats.push_back(c);
  std::vector<std::string> listed(std::begin(kCommandsWithFloats), std::end(kCommandsWithFloats));
  std::sort(with_floats.begin(), with_floats.end());
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(with_floats, listed);
}

// Every FLOAT option of the command, given NaN, +inf, -inf or an overflowing
// literal (cycled over the options), gives exactly
// "--option: must be a finite number, got 'VALUE'" (or, for options with a
// range check of their own, that check's message), exit 2, no scene loaded and
// no file written. The view options shared with `render` are run once there;
// the other commands run their own options and the first shared one.
TEST_P(EveryFloatOption, NanOrInfinityIsAnErrorNamingTheOptionBeforeAnyWork) {
  const std::string command = GetParam();
  std::vector<FloatOption> options = float_options(command);
  ASSERT_GE(options.size(), command == "render" ? 20u : 1u) << "the --help parse found too few FLOAT options";
  if (command != "render") {
    std::vector<std::string> shared;
    for (const auto& o : float_options("render")) shared.push_back(o.name);
    bool first_shared = true;
    std::vector<FloatOption> own;
    for (const auto& o : options) {
      const bool is_shared = std::find(shared.begin(), shared.end(), o.name) != shared.end();
      if (!is_shared || first_shared) own.push_back(o);
      if (is_shared) first_shared = false;
    }
    options = own;
  }
  // Options with a range say it: "must be a finite number in [0, 1], got 'nan'".
  static const char* bad[] = {"nan", "inf", "-inf", "1e999"};
  for (std::size_t i = 0; i < options.size(); ++i) {
    TempDir dir;
    const std::string v = bad[i % 4];
    std::string value = v;
    for (int k = 1; k < options[i].values; ++k) value += ",1";  // the bad value first, the rest valid
    const auto r = run_cli(command + " " + options[i].name + " " + value, dir.path());
    EXPECT_EQ(r.exit_code, 2) << options[i].name << " " << value << ": " << r.err;
    const std::regex expected(options[i].name + ": must be a finite number( in [\\[(][^,]+, [^\\])]+[\\])])?, got '" +
                              std::regex_replace(v, std::regex("\\+"), "\\+") + "'");
    EXPECT_TRUE(std::regex_match(r.err.substr(0, r.err.find('\n')), expected)) << options[i].name << " " << value << ": " << r.err;
    EXPECT_EQ(r.err.find("loaded"), std::string::npos) << options[i].name << ": the scene was loaded first";
    EXPECT_TRUE(files_in(dir.path()).empty()) << options[i].name << ": wrote a file";
  }
}

INSTANTIATE_TEST_SUITE_P(HardCases, EveryFloatOption,
                         ::testing::ValuesIn(kCommandsWithFloats),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == ' ' || c == '-') c = '_';
                           return n;
                         });

// A zero up hint or viewing direction defines no orientation: an exact error
// before the scene is loaded (the up hint used to be ignored silently).
TEST(HardCases, ZeroUpHintOrDirectionIsAnErrorBeforeTheSceneIsLoaded) {
  TempDir dir;
  const std::string scene = "--scene '" + data_path("data/test_canvas/test_scene.obj") + "' --out v.png ";
  auto r = run_cli("render " + scene + "--up 0,0,0", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--up: must not be the zero vector"), std::string::npos) << r.err;
  r = run_cli("render " + scene + "--direction 0,0,0", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--direction: must not be the zero vector"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("loaded"), std::string::npos) << r.err;
  EXPECT_TRUE(files_in(dir.path()).empty());
}

// --at-utm is one string option (ZONE,EASTING,NORTHING,H): its numbers are
// checked while parsing too, with the exact error, before the scene is loaded.
TEST(HardCases, AtUtmWithNanOrAMissingPartIsAnErrorBeforeTheSceneIsLoaded) {
  TempDir dir;
  const std::string scene = "--scene '" + data_path("data/test_canvas/test_scene.obj") + "' --out v.png ";
  auto r = run_cli("render " + scene + "--at-utm 32n,nan,5629293,250", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')), "--at-utm: easting: not a finite number: 'nan'");
  r = run_cli("render " + scene + "--at-utm 32n,491419,5629293", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')), "--at-utm: expects ZONE,EASTING,NORTHING,H");
  EXPECT_TRUE(files_in(dir.path()).empty());
}

// Found by the Python review: `render --position 1e20,0,0` aborted in Embree
// (SIGABRT). It is now the exact error of a coordinate beyond 1e9 m, before
// the scene is loaded, exit 2, and no image is written; --look-at likewise.
TEST(HardCases, PositionBeyond1e9MetresIsAnErrorNotAnAbort) {
  TempDir dir;
  const auto r = run_cli("render --scene '" + data_path("data/test_canvas/test_scene.obj") +
                             "' --position 1e20,0,0 --samples 4 --out v.png",
                         dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')), "--position: must be within 1e9 m of the scene origin on every axis");
  const auto l = run_cli("render --scene '" + data_path("data/test_canvas/test_scene.obj") +
                             "' --position 0,0,3 --look-at 0,-2e9,0 --samples 4 --out v.png",
                         dir.path());
  EXPECT_EQ(l.exit_code, 2);
  EXPECT_EQ(l.err.substr(0, l.err.find('\n')), "--look-at: must be within 1e9 m of the scene origin on every axis");
  EXPECT_TRUE(files_in(dir.path()).empty());
}
