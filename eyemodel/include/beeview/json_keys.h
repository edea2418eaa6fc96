// beeview: refusing unknown keys in JSON input files (species, effects, ...),
// so that a misspelt key is an error instead of a silently kept default.
#pragma once

#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

#include "beeview/input_error.h"

namespace beeview {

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
