#include "beeview/session/eye_options.h"

#include <filesystem>
#include <utility>

#include "beeview/core/input_error.h"

namespace beeview::session {

eye::Species load_species(const EyeOptions& o) {
  eye::Species s = o.species_file ? eye::load_species_file(*o.species_file) : eye::honeybee();
  if (o.border_table) {
    eye::BorderTables t = eye::load_border_csv(*o.border_table);
    s.lateral = std::move(t.lateral);
    s.frontal = std::move(t.frontal);
  }
  return s;
}

std::string eye_source_label(const EyeOptions& o, bool border_data) {
  if (border_data && o.border_table) return *o.border_table;
  return o.species_file.value_or("<built-in honeybee>");
}

std::string border_points_label(const EyeOptions& o) {
  if (!o.border_table && !o.species_file) return "Seidl & Kaiser 1981";
  return "border points of " + std::filesystem::path(eye_source_label(o, true)).filename().string();
}

eye::BorderMethod border_method(const EyeOptions& o) { return eye::parse_border_method(o.border); }

eye::ZoneRoutineOptions routine_options(const EyeOptions& o) {
  const eye::Zone3Factor factor =
      o.zone3_factor          ? eye::parse_zone3_factor(*o.zone3_factor)
      : o.profile == "thesis" ? eye::Zone3Factor::Thesis
                              : eye::Zone3Factor::Continuous;
  return eye::profile_by_name(o.profile, factor);
}

eye::Eye generate(const EyeOptions& o, const eye::Species& species) {
  try {
    return eye::generate_eye(species, border_method(o), routine_options(o));
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    // Errors of the border come from the border table when one is given.
    const bool border_error = e.field().rfind("border", 0) == 0;
    throw InputError(eye_source_label(o, border_error), e.line(), e.field(), e.reason());
  }
}

std::string zone_summary(const eye::Eye& eye) {
  const auto n = eye.count_per_zone();
  return "zone 1: " + std::to_string(n[0]) + ", zone 2: " + std::to_string(n[1]) +
         ", zone 3: " + std::to_string(n[2]) + ", zone 4: " + std::to_string(n[3]);
}

}  // namespace beeview::session
