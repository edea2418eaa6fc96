// beeview: parsing JSON input files with errors that name the file and line,
// and refusing unknown keys (species, effects, seasons, ...), so that a
// misspelt key is an error instead of a silently kept default.
#pragma once

#include <algorithm>
#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

#include "beeview/core/input_error.h"

namespace beeview {

// Line number (1-based) of a byte offset in text.
inline int line_of_byte(const std::string& text, std::size_t byte) {
  byte = std::min(byte, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(byte), '\n'));
}

// Parses `text`; throws InputError(label, line, "", "invalid JSON: ...") with
// the line of the syntax error (or of the token nlohmann names, e.g. a number
// that overflows).
inline nlohmann::json parse_json_text(const std::string& text, const std::string& label) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann's message names line and column; keep it, prefixed with the file.
    throw InputError(label, line_of_byte(text, e.byte), "", std::string("invalid JSON: ") + e.what());
  } catch (const nlohmann::json::exception& e) {
    // e.g. "number overflow parsing '1e999'": locate the quoted token for the line.
    const std::string msg = e.what();
    int line = 0;
    const auto q1 = msg.find('\''), q2 = msg.rfind('\'');
    if (q1 != std::string::npos && q2 > q1) {
      const auto at = text.find(msg.substr(q1 + 1, q2 - q1 - 1));
      if (at != std::string::npos) line = line_of_byte(text, at);
    }
    throw InputError(label, line, "", "invalid JSON: " + msg);
  }
}

// Throws InputError(file, 0, where + key, "unknown key") for the first key of
// the JSON object `obj` that is not in `keys`; keys starting with '_' are
// comments and always allowed. `where`: the dotted prefix of obj's fields
// ("" at the top level, "border." inside "border").
inline void check_json_keys(const nlohmann::json& obj, std::initializer_list<const char*> keys,
                            const std::string& file, const std::string& where) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (!it.key().empty() && it.key()[0] == '_') continue;
    bool known = false;
    for (const char* k : keys) known = known || it.key() == k;
    if (!known) throw InputError(file, 0, where + it.key(), "unknown key");
  }
}

}  // namespace beeview
