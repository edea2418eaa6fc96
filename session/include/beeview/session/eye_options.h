// beeview session: which eye the user asked for (species, border, profile),
// as plain data, and the eye model run on it. Shared by the command line and
// Python; the command line's bindings are in apps/cli_common.h.
#pragma once

#include <optional>
#include <string>

#include "beeview/eyemodel/zone_routine.h"

namespace beeview::session {

// Options that select a zone-model eye; std::optional: not given.
struct EyeOptions {
  std::optional<std::string> species_file;  // species JSON; not given: the built-in honeybee
  std::optional<std::string> border_table;  // Seidl-layout CSV replacing the species' border
  std::string border = "linear";            // linear, fritsch-carlson or fitted (eye::parse_border_method)
  std::string profile = "clean";            // clean or thesis (eye::profile_by_name)
  std::optional<std::string> zone3_factor;  // continuous or thesis; not given: the profile's default
};

// The species the options name, with the border table's points in place of
// its own when one is given. Throws InputError naming the file.
eye::Species load_species(const EyeOptions& o);
// The border method of o.border; throws InputError for an unknown name.
eye::BorderMethod border_method(const EyeOptions& o);
// How messages name where the eye's data come from: the species file or
// "<built-in honeybee>"; for the border (border_data) the border table when
// one is given.
std::string eye_source_label(const EyeOptions& o, bool border_data);
// The zone routine's options of o.profile and o.zone3_factor.
eye::ZoneRoutineOptions routine_options(const EyeOptions& o);
// Where the border points come from, for plot legends and reports: "Seidl &
// Kaiser 1981" for the built-in honeybee, else "border points of FILE".
std::string border_points_label(const EyeOptions& o);
// Runs the zone routine (Stürzl et al. 2010) for the options; errors name the
// species file or the border table.
eye::Eye generate(const EyeOptions& o, const eye::Species& species);
// "zone 1: 2493, zone 2: 2338, ..." for messages.
std::string zone_summary(const eye::Eye& eye);

}  // namespace beeview::session
