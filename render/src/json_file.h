// Reading a JSON sidecar file (skydome, effects) with errors that name the file.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "beeview/core/input_error.h"

namespace beeview::render::detail {

// The parsed document; InputError(path, 0, "", "invalid JSON: ...") if it cannot be read or parsed.
inline nlohmann::json read_json_file(const std::string& path) {
  try {
    return nlohmann::json::parse(read_text_file(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, "", std::string("invalid JSON: ") + e.what());
  }
}

}  // namespace beeview::render::detail
