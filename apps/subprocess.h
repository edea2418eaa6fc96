// Running helper programs: Python scripts (matplotlib plots) with Debian's
// interpreter, and tools such as ffmpeg.
#pragma once

#include <string>
#include <vector>

namespace beeview::app {

// The interpreter: $BEEVIEW_PYTHON if set, else the one found at build time.
std::string python_interpreter();

// Writes `script` to a file in `work_dir` and runs it with `args`; throws
// std::runtime_error if it cannot start or exits non-zero.
void run_python_script(const std::string& script, const std::string& work_dir,
                       const std::vector<std::string>& args);

// Runs argv[0] (searched on PATH) with the arguments; throws
// std::runtime_error naming the program if it cannot start or exits non-zero.
void run_program(const std::vector<std::string>& argv, const std::string& what);

// A fresh private temporary folder; removed by the destructor.
class TemporaryDirectory {
 public:
  TemporaryDirectory();
  ~TemporaryDirectory();
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace beeview::app
