// beeview: the two JSON helpers that apps/season.cpp still uses. Every other
// JSON input is read with JsonReader (json_reader.h), which also gives the
// lines of type, range and unknown-key errors; this header goes when
// season.cpp reads its manifests with JsonReader too.
#pragma once

#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

#include "beeview/core/input_error.h"
#include "beeview/core/json_reader.h"

namespace beeview {

// Parses `text`; throws InputError(label, line, "", "invalid JSON: ...") with
// the line of the syntax error, as JsonReader does.
inline nlohmann::json parse_json_text(const std::string& text, const std::string& label) {
  return JsonReader(text, label).json();
}

// Throws InputError(file, 0, where + key, "unknown key") for the first key of
// the JSON object `obj` that is not in `keys`; keys starting with '_' are
// comments and always allowed. `where`: the dotted prefix of obj's fields
// ("" at the top level, "border." inside "border"). No line: the DOM has no
// positions (JsonReader's objects check their keys with lines).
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
