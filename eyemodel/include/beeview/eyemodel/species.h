// Species description: the constants and eye-border table that drive the zone
// routine (Stürzl et al. 2010, after Giger 1996), read from a JSON species file.
//
// Angles are in degrees. Azimuth a: 0 = straight ahead (frontal), positive
// towards the eye's own (lateral) side, range [-90, 270) for the right eye.
// Elevation e: 0 = equator, positive up, range [-90, 90].
#pragma once

#include <string>
#include <vector>

#include "beeview/spectral/receptors.h"

namespace beeview::eye {

// The five interommatidial angles of the zone routine (degrees, each in (0, 90]).
// h_* are horizontal great-circle angles between neighbours in a row; v_* the
// vertical angles (rows are spaced by half of v(e) = v_min + (v_max - v_min)|e|/90).
struct InterommatidialAngles {
  double h_min_deg = 2.4;
  double h_mid_deg = 3.7;
  double h_max_deg = 4.6;
  double v_min_deg = 1.5;
  double v_max_deg = 4.5;
};

// One measured border point: at elevation_deg the eye sees up to azimuth_deg.
struct BorderPoint {
  double elevation_deg;
  double azimuth_deg;
};

// A validated border table: at least 2 points, finite values, strictly
// increasing elevations within [-90, 90] (unsorted input is sorted on load,
// duplicate elevations are rejected).
struct BorderTable {
  std::vector<BorderPoint> points;
  double min_elevation_deg() const { return points.front().elevation_deg; }
  double max_elevation_deg() const { return points.back().elevation_deg; }
};

struct Species {
  std::string name;
  std::string source;  // citation
  InterommatidialAngles angles;
  // Rows with |e| above this get no ommatidia (degrees, [0, 90]). Stürzl: 88.9.
  double pole_guard_deg = 88.9;
  // Acceptance angle (FWHM of the Gaussian acceptance function), degrees, (0, 180).
  double acceptance_deg = 2.6;
  // Lateral border (zones 1/2, caudal side, positive azimuths) and frontal
  // border (zones 3/4, negative = across the midline), as in Seidl's table.
  BorderTable lateral;
  BorderTable frontal;
  // Border value used outside the table's elevation range (degrees). Seidl's
  // tables end with 270 / -90 rows, and the zone routine's hard limits
  // (a < 270, a > -90) take over; 300 / -200 are the published constants.
  double lateral_outside_deg = 300.0;
  double frontal_outside_deg = -200.0;
  // Photoreceptor classes (docs/receptors.md): each by lambda_max (the
  // Govardovskii et al. 2000 A1 template) or by a measured sensitivity table
  // (a CSV path, made relative to the species file's folder on load). Empty:
  // the species declares none (receptor outputs are then refused).
  std::vector<spectral::ReceptorSpec> receptors;
  std::string receptors_source;  // citation of the receptors
};

// Checks every field of an in-memory species; throws InputError naming the
// field (file is `label`). Sorts border tables by elevation.
void validate_species(Species& species, const std::string& label);

// Builds a border table from raw points: sorts by elevation, rejects fewer than
// 2 points, non-finite values, elevations outside [-90, 90] and duplicates.
// Throws InputError(label, 0, field, ...).
BorderTable make_border_table(std::vector<BorderPoint> points, const std::string& label,
                              const std::string& field);

// Parses a species JSON document (see data/species/README.md for the keys).
// label names the source in errors (a path). Throws InputError.
Species parse_species_json(const std::string& text, const std::string& label);

// Reads and parses a species JSON file. Throws InputError (also if unreadable).
Species load_species_file(const std::string& path);

// The built-in honeybee (Stürzl et al. 2010 constants, Seidl & Kaiser 1981 border),
// compiled from data/species/honeybee.json.
const Species& honeybee();

// Reads a border table CSV in Seidl's layout: header
// `elevation_1_2,azimuth_max_1_2,elevation_3_4,azimuth_max_3_4`, one row per
// point; either half of a row may be empty. Returns {lateral, frontal}.
// Throws InputError with file, line and column name.
struct BorderTables {
  BorderTable lateral;
  BorderTable frontal;
};
BorderTables load_border_csv(const std::string& path);
BorderTables parse_border_csv(const std::string& text, const std::string& label);

}  // namespace beeview::eye
