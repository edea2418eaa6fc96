// Shared helpers for the libFuzzer harnesses (tests/fuzz/README.md).
//
// Contract every harness checks: a parser either returns values that are all
// finite, or throws beeview::InputError (a message naming file, line, field).
// Any other exception, a non-finite value, or a sanitizer report is a crash.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "beeview/core/input_error.h"

namespace beeview::fuzz {

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Stops the run (libFuzzer saves the input) when a parser returned a NaN/inf.
inline void require_finite(double v, const char* what) {
  if (!std::isfinite(v)) {
    std::fprintf(stderr, "fuzz: non-finite %s returned without an error\n", what);
    std::abort();
  }
}

// Stops the run when an InputError has an empty message or no file label.
inline void require_labelled(const InputError& e, const std::string& label) {
  if (e.reason().empty() || e.file() != label) {
    std::fprintf(stderr, "fuzz: error without a proper location: '%s'\n", e.what());
    std::abort();
  }
}

// A private directory for harnesses whose parser reads files (created once
// per process and removed when it exits normally, e.g. at -max_total_time;
// files are overwritten per input). The path lives in a static char array and
// a never-destroyed string: the exit handler runs after static destructors.
inline const std::string& scratch_dir() {
  static char made[32] = {};
  static const std::string* const dir = [] {
    std::strcpy(made, "/tmp/beeview-fuzz-XXXXXX");
    if (!mkdtemp(made)) std::abort();
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(made, ec);
    });
    return new std::string(made);
  }();
  return *dir;
}

inline std::string write_scratch(const std::string& name, const std::string& content) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << content;
  out.close();
  if (!out) std::abort();
  return path;
}

// Writes a small RGB image once per process (for inputs that reference
// textures or panoramas by this name); returns its path.
const std::string& scratch_image(const std::string& name);

}  // namespace beeview::fuzz

namespace beeview::render {
class Scene;
}

namespace beeview::fuzz {

// Stops the run unless a scene a loader returned has a triangle (an empty
// scene is an error) and finite, ordered bounds (the scene loaders' harnesses).
void require_scene(const render::Scene& scene);

}  // namespace beeview::fuzz
