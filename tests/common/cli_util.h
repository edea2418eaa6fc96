// Running the beeview executable from tests: exit code, captured output, PNG sizes.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "test_util.h"

namespace beeview::test {

struct CliRun {
  int exit_code;
  std::string err;
};

// Runs `beeview ARGS` in folder `cwd`, capturing stderr.
inline CliRun run_cli(const std::string& args, const std::string& cwd) {
  const std::string err_file = cwd + "/.stderr";
  const std::string cmd = "cd '" + cwd + "' && '" BEEVIEW_EXE "' " + args + " 2> '" + err_file + "' > '" +
                          cwd + "/.stdout'";
  const int status = std::system(cmd.c_str());
  CliRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, beeview::test::read_text(err_file)};
  std::filesystem::remove(err_file);
  return r;
}

inline std::string out_of(const std::string& cwd) { return beeview::test::read_text(cwd + "/.stdout"); }

// Width and height from a PNG's IHDR chunk; {0,0} if not a PNG.
inline std::pair<int, int> png_size(const std::string& bytes) {
  static const std::string sig("\x89PNG\r\n\x1a\n", 8);
  if (bytes.size() < 24 || bytes.compare(0, 8, sig) != 0 || bytes.compare(12, 4, "IHDR") != 0)
    return {0, 0};
  auto be32 = [&](std::size_t i) {
    return (static_cast<unsigned char>(bytes[i]) << 24) | (static_cast<unsigned char>(bytes[i + 1]) << 16) |
           (static_cast<unsigned char>(bytes[i + 2]) << 8) | static_cast<unsigned char>(bytes[i + 3]);
  };
  return {static_cast<int>(be32(16)), static_cast<int>(be32(20))};
}

// Starts `command` with /bin/sh in the background (write it with `exec` so that
// the pid is the program's); returns the pid, or -1 if fork failed.
inline pid_t start_in_background(const std::string& command) {
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// SIGKILLs the process and reaps it; returns its wait status.
inline int kill_and_reap(pid_t pid) {
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

// Only the listed files exist in the folder (besides the capture files).
inline std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n != ".stdout" && n != ".stderr") names.push_back(n);
  }
  std::sort(names.begin(), names.end());
  return names;
}

// A small demo scene (20k triangles, georeferenced, with its skydome) made
// once per test process in `keep`; returns its OBJ path.
inline const std::string& small_demo(const TempDir& keep) {
  static std::string obj;
  if (obj.empty()) {
    const CliRun r = run_cli("demo-scene --out demo --triangles 20000 --texture-px 256", keep.path());
    if (r.exit_code != 0) throw std::runtime_error("demo-scene failed: " + r.err);
    obj = keep.file("demo/scene.obj");
  }
  return obj;
}
// The folder of the process' shared test scenes.
inline TempDir& shared_dir() {
  static TempDir dir;
  return dir;
}

}  // namespace beeview::test
