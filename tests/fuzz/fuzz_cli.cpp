// The command-line fuzzer: argument vectors built from the command tree of
// the binary itself (every command and option, `beeview help-tree`) and
// values from a dictionary of hard cases (bounds, NaN, huge, negative zero,
// empty, missing or odd files) plus raw bytes of the input, run in-process
// through run_cli(), the function main() calls. The property is the one of
// the option-space test (tests/cli/option_space.py): no signal or sanitizer
// report, and exit code 0 or 2; exit 1 (an error no one turned into a
// message for the user) stops the run too.
//
// To keep every execution short, runs use a two-triangle scene, one sample
// per ommatidium and small demo scenes unless the input chooses otherwise
// (demo-site's DEM at most 64 posts a side);
// commands that start Python (plots), Ceres fits (and --border fitted) or
// benchmarks are left out (tests/fuzz/README.md): the option-space test runs them.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "beeview/terrain/demo_site.h"
#include "cli_app.h"

namespace {
namespace fs = std::filesystem;

struct Option {
  std::string name, type;
  int values_min = 1, values_max = 1;
  bool flag = false, positional = false;
  std::vector<std::string> choices;
};
struct Command {
  std::vector<std::string> path;
  std::vector<Option> options;
};
std::vector<Command> commands;

// Commands the fuzzer does not run, and why: each starts Python (matplotlib),
// a Ceres fit or a timed benchmark, seconds per execution.
const char* const kSkipped[] = {"eye plot", "eye validate", "eye fit-border", "eye fit-species", "bench render",
                                "bench accuracy", "bench effects", "bench season", "season render", "help-tree"};
// Options that start external programs (ffmpeg) or touch the machine outside the run folder.
const char* const kSkippedOptions[] = {"--movie", "--tiff", "--beeview"};

const char* const kNumbers[] = {"0",     "1",     "-1",     "0.5",   "2",       "-0",  "1e308", "-1e308", "1e-300",
                                "nan",   "inf",   "90",     "-90",   "180",     "360", "1e9",   "64",     "65",
                                "10000", "2e9",   "100000", "abc",   "",        "1,2", "3.5",   "-45.5",  "0x10"};
const char* const kFiles[] = {"tiny.obj", "eye.csv", "track.csv", "season.json", "missing.file", ".", "/dev/null",
                              "out/x.png", "x.png", "no/dir/x.csv", "x.npy", "x.json", "tiny.eye", "",
                              "site/dem.tif", "site/ortho.tif"};
const char* const kText[] = {"32n,491419,5629293,250", "0/1", "1/2", "0/0", "5/3", "10", "bogus", "a b", "#", "..",
                             "-", "--", "'", "\xff", "01:00:00", "EPSG:25832,491420,5629295",
                             "EPSG:4326,8.878,50.815,250", "EPSG:25832", "EPSG:4326", "EPSG:999999,1,2"};
// demo-site's largest DEM here (its default is 5000 posts a side: minutes).
constexpr int kMaxDemoSitePosts = 64;

class Input {
 public:
  Input(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  bool empty() const { return i_ >= n_; }
  unsigned byte() { return i_ < n_ ? d_[i_++] : 0; }
  std::string raw() {  // up to 12 raw bytes, up to the first NUL: an argv string cannot hold one
    const std::size_t len = std::min<std::size_t>(byte() % 13, n_ - std::min(i_, n_));
    std::string s(reinterpret_cast<const char*>(d_ + i_), len);
    i_ += len;
    return s.substr(0, s.find('\0'));
  }

 private:
  const std::uint8_t* d_;
  std::size_t n_, i_ = 0;
};

std::string value_for(const Option& o, Input& in) {
  const unsigned k = in.byte();
  if (k % 16 == 15) return in.raw();
  if (!o.choices.empty() && k % 4 != 3) return o.choices[in.byte() % o.choices.size()];
  if (o.type == "INT" || o.type == "FLOAT" || o.type == "UINT") {
    std::string v = kNumbers[in.byte() % std::size(kNumbers)];
    for (int i = 1; i < o.values_min; ++i) v += "," + std::string(kNumbers[in.byte() % std::size(kNumbers)]);
    return v;
  }
  if (k % 2) return kFiles[in.byte() % std::size(kFiles)];
  return kText[in.byte() % std::size(kText)];
}

void write(const std::string& name, const std::string& text) { std::ofstream(name, std::ios::binary) << text; }

std::ofstream null_stream;
fs::path home, work;
std::set<std::string> fixtures;  // the files of the private folder that every input starts from
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // A private folder for every output; the demo cache inside it.
  char pattern[] = "/tmp/beeview-fuzz-cli-XXXXXX";
  if (!mkdtemp(pattern)) std::abort();
  // libFuzzer reads its corpus folders after this, relative to where it was
  // started: each input runs in the private folder and returns (see below).
  home = fs::current_path();
  work = pattern;
  fs::current_path(work);
  setenv("BEEVIEW_CACHE_DIR", (std::string(pattern) + "/cache").c_str(), 1);
  fs::create_directories("out");
  fs::create_directories("cache");  // kept across inputs: a demo scene is generated once
  write("tiny.obj", "v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nf 1 2 3\nf 1 3 4\n");
  write("tiny.georef.json",
        "{\"origin\": {\"lat_deg\": 50.8, \"lon_deg\": 8.8, \"height_m\": 200}, \"radar\": {\"lat_deg\": 50.8, "
        "\"lon_deg\": 8.8, \"height_m\": 200}}\n");
  write("eye.csv", "0,0\n10,0\n20,5\n-30,10\n45,-20\n");
  write("track.csv", "time_s,x_m,y_m\n0,0,0\n1,0.2,0.1\n");
  write("season.json", "{\"scene\": \"tiny.obj\", \"flights\": [{\"name\": \"a\", \"track\": \"track.csv\", \"fps\": 1, "
                       "\"quality\": \"fast\", \"out\": \"out/a\"}]}\n");
  write("tiny.eye", "");
  // A field site of 16 x 16 posts for --dem, --ortho and scene info (docs/field-sites.md).
  beeview::terrain::DemoSiteOptions site;
  site.dem_posts = 16;
  site.ortho_per_post = 1;
  beeview::terrain::write_demo_site("site", site);
  for (const auto& e : fs::directory_iterator(work)) fixtures.insert(e.path().filename().string());
  // Quiet: the messages are the property's business, not the log's.
  null_stream.open("/dev/null");
  std::cout.rdbuf(null_stream.rdbuf());
  std::cerr.rdbuf(null_stream.rdbuf());
  const auto tree = nlohmann::json::parse(beeview::app::cli_tree_json());
  for (const auto& c : tree["commands"]) {
    if (c["has_subcommands"].get<bool>()) continue;
    const std::string path = c["path"];
    bool skip = false;
    for (const char* s : kSkipped) skip = skip || path == s;
    if (skip) continue;
    Command cmd;
    std::stringstream ss(path);
    for (std::string w; ss >> w;) cmd.path.push_back(w);
    for (const auto& o : c["options"]) {
      bool skip_option = false;
      for (const char* s : kSkippedOptions) skip_option = skip_option || o["name"] == s;
      if (skip_option) continue;
      Option opt{o["name"], o["type"], o["values_min"], o["values_max"], o["flag"], o["positional"], {}};
      // --border fitted runs the Ceres fit (seconds under the sanitizers), like eye fit-border.
      if (o.contains("choices"))
        for (const auto& c : o["choices"].get<std::vector<std::string>>())
          if (c != "fitted") opt.choices.push_back(c);
      cmd.options.push_back(opt);
    }
    commands.push_back(cmd);
  }
  fs::current_path(home);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Input in(data, size);
  const Command& cmd = commands[in.byte() % commands.size()];
  std::vector<std::string> args{"beeview"};
  args.insert(args.end(), cmd.path.begin(), cmd.path.end());
  std::vector<std::string> used;
  for (int k = 0; k < 8 && !in.empty(); ++k) {
    const unsigned pick = in.byte();
    if (pick % 8 == 7) break;
    const Option& o = cmd.options[pick % cmd.options.size()];
    if (!o.positional) args.push_back(o.name);
    used.push_back(o.name);
    if (!o.flag) args.push_back(value_for(o, in));
  }
  auto has = [&](const std::string& name) {
    for (const auto& o : cmd.options)
      if (o.name == name) return true;
    return false;
  };
  auto chosen = [&](const std::string& name) { return std::find(used.begin(), used.end(), name) != used.end(); };
  // Short executions unless the input asks otherwise.
  if (has("--scene") && !chosen("--scene") && !chosen("--demo-triangles")) args.insert(args.end(), {"--scene", "tiny.obj"});
  // --samples is the bee camera's (an error with the others).
  bool other_camera = false;
  for (std::size_t i = 0; i + 1 < args.size(); ++i) other_camera = other_camera || (args[i] == "--camera" && args[i + 1] != "bee");
  if (has("--samples") && !chosen("--samples") && !other_camera) args.insert(args.end(), {"--samples", "1"});
  if (has("--no-movie") && !chosen("--no-movie")) args.push_back("--no-movie");
  if (has("--triangles") && !chosen("--triangles")) args.insert(args.end(), {"--triangles", "10000", "--texture-px", "16"});
  if (has("--track") && !chosen("--track")) args.insert(args.end(), {"--track", "track.csv"});  // 2 s, not the demo's 105
  if (has("--fps") && !chosen("--fps")) args.insert(args.end(), {"--fps", "1"});
  if (has("--calibrate") && !chosen("--calibrate")) args.insert(args.end(), {"--calibrate", "0"});
  if (has("--demo-triangles") && !chosen("--demo-triangles") && !has("--scene"))
    args.insert(args.end(), {"--demo-triangles", "10000"});
  if (has("manifest") && !chosen("manifest")) args.push_back("season.json");
  if (has("--dem-size")) {
    for (std::size_t i = 1; i + 1 < args.size(); ++i)
      if (args[i] == "--dem-size" && std::atof(args[i + 1].c_str()) > kMaxDemoSitePosts)
        args[i + 1] = std::to_string(kMaxDemoSitePosts);
    if (!chosen("--dem-size")) args.insert(args.end(), {"--dem-size", "16"});
  }
  if (std::getenv("BEEVIEW_FUZZ_VERBOSE")) {  // to see what a saved input runs
    for (const auto& a : args) std::fprintf(stderr, "'%s' ", a.c_str());
    std::fprintf(stderr, "\n");
  }
  fs::current_path(work);
  const int code = beeview::app::run_cli(args);
  // Each input starts from the fixtures alone (no bee-view.png or flight/ of an earlier input).
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(work, ec))
    if (!fixtures.count(e.path().filename().string())) fs::remove_all(e.path(), ec);
  fs::create_directories(work / "out", ec);
  fs::current_path(home);
  const bool verify = cmd.path.size() == 2 && cmd.path[1] == "verify";  // exit 1: the season is incomplete
  if (code != 0 && code != 2 && !(verify && code == 1)) {
    std::string line;
    for (const auto& a : args) line += "'" + a + "' ";
    std::fprintf(stderr, "fuzz: exit %d for %s\n", code, line.c_str());
    std::abort();
  }
  return 0;
}
