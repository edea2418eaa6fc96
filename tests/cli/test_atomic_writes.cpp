// Nothing lost (docs/hard-cases.md): every output is written to "<name>.tmp-<host>-<pid>.<n>"
// and renamed into place, so a killed command leaves the old file or the new
// one, never half a file; the next write into the folder removes what a
// killed process left behind.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "beeview/core/atomic_file.h"
#include "cli_util.h"
#include "test_util.h"

namespace fs = std::filesystem;
using beeview::test::files_in;
using beeview::test::png_size;
using beeview::test::read_text;
using beeview::test::run_cli;
using beeview::test::TempDir;
using beeview::test::write_text;

namespace {
// The pid of a process that has exited (and been reaped): no process runs with it now.
pid_t dead_pid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  int status = 0;
  waitpid(pid, &status, 0);
  return pid;
}

std::vector<std::string> temporaries_in(const std::string& dir) {
  std::vector<std::string> out;
  for (const std::string& n : files_in(dir))
    if (n.find(".tmp-") != std::string::npos) out.push_back(n);
  return out;
}
}  // namespace

// Only this host's temporaries of processes that no longer run are removed:
// not a live process's (the parent's), not another host's, not other files.
TEST(AtomicWrites, StaleTemporariesOfDeadProcessesOfThisHostAreRemovedAndNothingElse) {
  TempDir dir;
  const std::string host = beeview::temporary_host_tag();
  const std::string dead = "view.png.tmp-" + host + "-" + std::to_string(dead_pid());
  const std::string live = "view.png.tmp-" + host + "-" + std::to_string(getppid());  // a running process
  const std::string other_host = "view.png.tmp-otherhost-" + std::to_string(dead_pid());
  const std::string not_a_pid = "notes.tmp-" + host + "-12ab";
  // Current names carry a per-process sequence number: "<pid>.<n>".
  const std::string dead_seq = "frame.png.tmp-" + host + "-" + std::to_string(dead_pid()) + ".17";
  const std::string live_seq = "frame.png.tmp-" + host + "-" + std::to_string(getppid()) + ".3";
  const std::string bad_seq = "frame.png.tmp-" + host + "-" + std::to_string(dead_pid()) + ".x1";
  for (const std::string& n : {dead, live, other_host, not_a_pid, dead_seq, live_seq, bad_seq, std::string("view.png")})
    write_text(dir.file(n), "x");
  fs::create_directories(dir.file("demo-scene-v3-10000.tmp-" + host + "-" + std::to_string(dead_pid())) + "/sub");
  EXPECT_EQ(beeview::remove_stale_temporaries(dir.path()), 3u);  // the dead files (old and new names) and the dead folder
  std::vector<std::string> expected = {live, not_a_pid, other_host, live_seq, bad_seq, "view.png"};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(files_in(dir.path()), expected);
  EXPECT_EQ(beeview::remove_stale_temporaries(dir.file("no-such-folder")), 0u);  // never throws
}

// Found by the Python review: threads of one process got the same temporary
// name for one path, so concurrent writes of a file (or two demo-scene
// builds) collided. Each call now gives a new name of this process.
TEST(AtomicWrites, EachTemporaryNameOfAProcessIsNew) {
  const std::string a = beeview::temporary_path_for("/x/view.png"), b = beeview::temporary_path_for("/x/view.png");
  EXPECT_NE(a, b);
  const std::string prefix = "/x/view.png.tmp-" + beeview::temporary_host_tag() + "-" + std::to_string(getpid()) + ".";
  EXPECT_EQ(a.rfind(prefix, 0), 0u) << a;
  EXPECT_EQ(b.rfind(prefix, 0), 0u) << b;
  EXPECT_EQ(std::stoul(b.substr(prefix.size())), std::stoul(a.substr(prefix.size())) + 1);
}

// SIGKILL while a 6000 x 5000 PNG is being written (its temporary exists):
// the old image is untouched, byte for byte. The rerun writes the new image and
// removes the killed process's temporary, so only the new image is left.
TEST(AtomicWrites, SigkillWhileAnImageIsWrittenKeepsTheOldFileAndTheRerunLeavesNoTemporary) {
  TempDir dir;
  const std::string scene = "--scene '" + beeview::test::data_path("data/test_canvas/test_scene.obj") +
                            "' --camera pinhole --position 0,0,3 --out view.png";
  ASSERT_EQ(run_cli("render " + scene + " --width 64 --height 48", dir.path()).exit_code, 0);
  const std::string old_bytes = read_text(dir.file("view.png"));
  ASSERT_EQ(png_size(old_bytes), std::make_pair(64, 48));

  const std::string cmd = "cd '" + dir.path() + "' && exec '" BEEVIEW_EXE "' render " + scene +
                          " --width 6000 --height 5000 2> /dev/null";
  const pid_t pid = beeview::test::start_in_background(cmd);
  ASSERT_GE(pid, 0);
  // Wait for the temporary, stop the process, and kill it only if it is still
  // writing (the rename may have happened in between on a busy machine: retry).
  bool writing = false;
  for (int i = 0; i < 300000 && !writing; ++i) {  // up to 300 s (a busy machine, sanitizers)
    if (temporaries_in(dir.path()).empty()) {
      usleep(1000);
      continue;
    }
    kill(pid, SIGSTOP);
    writing = !temporaries_in(dir.path()).empty();
    if (!writing) kill(pid, SIGCONT);
  }
  const int status = beeview::test::kill_and_reap(pid);
  ASSERT_TRUE(writing) << "the image's temporary never appeared";
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the render ended before it was killed";
  const std::vector<std::string> left = temporaries_in(dir.path());
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(read_text(dir.file("view.png")), old_bytes) << "the old image was changed";

  ASSERT_EQ(run_cli("render " + scene + " --width 80 --height 60", dir.path()).exit_code, 0);
  EXPECT_EQ(png_size(read_text(dir.file("view.png"))), std::make_pair(80, 60));
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>{"view.png"});
}
