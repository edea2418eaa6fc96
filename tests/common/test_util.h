// Small helpers shared by the test files.
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "beeview/core/input_error.h"

namespace beeview::test {

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// The what() of the exception that f throws, or "no error" (hard cases
// compare it with the exact message).
template <class F>
std::string error_message(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

// The InputError that f throws; a test failure (and an empty error with
// line -1) when it throws none.
template <class F>
beeview::InputError input_error_of(F&& f) {
  try {
    f();
  } catch (const beeview::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError thrown";
  return beeview::InputError("", -1, "", "none");
}

// The option an OptionError names and its reason; {"", "no OptionError"}
// when f throws none.
template <class F>
std::pair<std::string, std::string> option_error(F&& f) {
  try {
    f();
  } catch (const beeview::OptionError& e) {
    return {e.field(), e.reason()};
  }
  return {"", "no OptionError"};
}

inline std::string data_path(const std::string& rel) {
  return std::string(BEEVIEW_SOURCE_DIR) + "/" + rel;
}

// A private temporary folder, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "beeview-test-XXXXXX").string();
    path_ = mkdtemp(pattern.data()) ? pattern : std::string();
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace beeview::test
