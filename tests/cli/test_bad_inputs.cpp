// The bad-input corpus (tests/bad_inputs/): one folder per malformed input,
// holding the files, the beeview `command` that reads them and the exact
// error it must print (`expect`: the message after "beeview: error: ", which
// names the file, the line and the field where they apply). Each case runs the
// CLI in a copy of its folder and checks: exit code 2, that exact message, and
// that no file appeared (no output, no temporary left behind).
#include <gtest/gtest.h>

#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "cli_util.h"
#include "test_util.h"

namespace fs = std::filesystem;
using beeview::test::data_path;
using beeview::test::files_in;
using beeview::test::read_text;
using beeview::test::run_cli;
using beeview::test::TempDir;

namespace {
std::vector<std::string> corpus_cases() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(data_path("tests/bad_inputs")))
    if (e.is_directory()) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string first_line(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line;
}

class Corpus : public ::testing::TestWithParam<std::string> {};
}  // namespace

TEST(BadInputs, CorpusHasAtLeastThirtyCasesAcrossEveryFormat) {
  const std::vector<std::string> names = corpus_cases();
  EXPECT_GE(names.size(), 30u);
  for (const char* format : {"border_", "species_", "ommatidia_", "eye_file_", "track_", "georef_", "obj_", "mtl_",
                             "texture_", "skydome_", "effects_"}) {
    const auto n = std::count_if(names.begin(), names.end(),
                                 [&](const std::string& s) { return s.rfind(format, 0) == 0; });
    EXPECT_GE(n, 1) << format;
  }
}

TEST_P(Corpus, GivesItsExactErrorAndWritesNothing) {
  const std::string src = data_path("tests/bad_inputs/" + GetParam());
  TempDir dir;
  ASSERT_FALSE(dir.path().empty());
  for (const auto& e : fs::directory_iterator(src))
    if (e.path().filename() != "command" && e.path().filename() != "expect")
      fs::copy_file(e.path(), dir.file(e.path().filename().string()));
  const std::vector<std::string> before = files_in(dir.path());
  const std::string command = first_line(read_text(src + "/command"));
  const std::string expect = first_line(read_text(src + "/expect"));
  ASSERT_FALSE(command.empty());
  ASSERT_FALSE(expect.empty());
  // Under the sanitizers (scripts/test-sanitizers.sh): slow unwinding at every
  // malloc, so that tests/lsan.supp sees the OpenImageIO frame of the one
  // third-party leak (reading a truncated PNG). Only for these small inputs: it
  // makes allocation-heavy tests (scene loading) several times slower.
  if (const char* asan = std::getenv("ASAN_OPTIONS"))
    setenv("ASAN_OPTIONS", (std::string(asan) + ":fast_unwind_on_malloc=0").c_str(), 1);
  const auto run = run_cli(command, dir.path());
  EXPECT_EQ(run.exit_code, 2) << run.err;
  std::istringstream lines(run.err);
  std::string line;
  bool found = false;
  // An option's error is printed as the command line prints its own: the
  // line starts with the option ("--gltf-camera: ..."), no prefix.
  const std::string want = expect.rfind("--", 0) == 0 ? expect : "beeview: error: " + expect;
  while (std::getline(lines, line)) found = found || line == want;
  EXPECT_TRUE(found) << "expected: " << want << "\ngot:\n" << run.err;
  EXPECT_EQ(files_in(dir.path()), before);
}

INSTANTIATE_TEST_SUITE_P(BadInputs, Corpus, ::testing::ValuesIn(corpus_cases()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });
