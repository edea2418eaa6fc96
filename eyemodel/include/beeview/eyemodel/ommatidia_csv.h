// The ommatidia CSV: one ommatidium per line, `azimuth,elevation` in degrees,
// no header (the format of the published bee_view data/ommatidia.csv).
#pragma once

#include <string>
#include <vector>

#include "beeview/eyemodel/zone_routine.h"

namespace beeview::eye {

struct Direction {
  double azimuth_deg;
  double elevation_deg;
};

// Formats the ommatidia as CSV lines with 17 significant digits (round-trips
// every double exactly), in the given order.
std::string format_ommatidia_csv(const std::vector<Ommatidium>& ommatidia);

// Parses an ommatidia CSV. Blank lines and lines starting with '#' are skipped.
// Each value must be finite, azimuth in [-180, 360], elevation in [-90, 90].
// Throws InputError(label, line, "azimuth"/"elevation", ...).
std::vector<Direction> parse_ommatidia_csv(const std::string& text, const std::string& label);
std::vector<Direction> load_ommatidia_csv(const std::string& path);

}  // namespace beeview::eye
