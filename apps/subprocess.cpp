#include "subprocess.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "beeview/core/atomic_file.h"

#ifndef BEEVIEW_PYTHON_DEFAULT
#define BEEVIEW_PYTHON_DEFAULT "python3"
#endif

namespace beeview::app {

std::string python_interpreter() {
  const char* env = std::getenv("BEEVIEW_PYTHON");
  return env && *env ? env : BEEVIEW_PYTHON_DEFAULT;
}

void run_python_script(const std::string& script, const std::string& work_dir,
                       const std::vector<std::string>& args) {
  const std::string script_path = work_dir + "/script.py";
  write_file_atomic(script_path, script);
  const std::string python = python_interpreter();
  std::vector<std::string> argv = {python, script_path};
  argv.insert(argv.end(), args.begin(), args.end());
  run_program(argv, "the plotting script (" + python + "; needs matplotlib: apt-get install python3-matplotlib)");
}

void run_program(const std::vector<std::string>& argv_s, const std::string& what) {
  std::vector<std::string> copy = argv_s;
  std::vector<char*> argv;
  for (auto& s : copy) argv.push_back(s.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("cannot fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::execvp(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) throw std::runtime_error("cannot run '" + argv_s[0] + "' for " + what);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error(what + " failed");
}

TemporaryDirectory::TemporaryDirectory() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/beeview-XXXXXX";
  if (!::mkdtemp(pattern.data()))
    throw std::runtime_error("cannot create a temporary folder: " + std::string(std::strerror(errno)));
  path_ = pattern;
}

TemporaryDirectory::~TemporaryDirectory() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

}  // namespace beeview::app
