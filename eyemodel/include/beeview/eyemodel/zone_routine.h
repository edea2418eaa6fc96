// The zone routine: lays out the ommatidia of one (right) compound eye row by
// row in four zones (Stürzl et al. 2010, extending Giger 1996). See
// docs/eyemodel.md for the rules and docs/clean-vs-thesis.md for the profiles.
//
// Frame: azimuth a (degrees) 0 = straight ahead, positive to the eye's own
// (right, lateral) side, in [-90, 270); elevation e (degrees) positive up.
// Zones: 1 = (a >= 0, e >= 0), 2 = (a >= 0, e <= 0), 3 = (a <= 0, e <= 0),
// 4 = (a <= 0, e >= 0).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "beeview/eyemodel/border.h"
#include "beeview/eyemodel/species.h"

namespace beeview::eye {

// Horizontal-angle factor of zone 3's rule for -45 <= a <= 0, -50 < e <= 0.
enum class Zone3Factor {
  // (90 - e)/40 with signed e <= 0, i.e. 2.25..3.5: the published R routine
  // (the thesis' rule, thesis §4.1.1; docs/clean-vs-thesis.md); discontinuous at e = -50.
  Thesis,
  // (50 - |e|)/50: 1 at the equator, 0 at e = -50, continuous with the next
  // rule; the reading of an independent transcription (InvertPy; docs/clean-vs-thesis.md).
  Continuous,
};
std::string to_string(Zone3Factor f);
Zone3Factor parse_zone3_factor(const std::string& name);  // "thesis" / "continuous"

// What happens where the published rules give no horizontal angle ("NULL":
// zone 3, a < -45, -50 < e <= 0; zone 4, a <= -45, 0 <= e < 50); see
// docs/eyemodel.md, "What the clean profile does where the published rules
// are silent".
enum class NullRule {
  EndRow,      // the row ends after the point (R would stop with an error)
  Continuous,  // continuous extension along the row (docs/eyemodel.md)
};

// Every implementation accident of the published routine is a switch, so the
// thesis profile can reproduce the published CSV and each difference of the
// clean profile can be counted on its own.
struct ZoneRoutineOptions {
  // Degree-to-radian constant 0.01745329251 (truncated) instead of pi/180 in
  // the azimuth step; the back conversion always uses exact 180/pi.
  bool truncated_deg_to_rad = false;
  // The first point of every zone, (0, 0), is lost (R ignores writes to row 0).
  bool drop_first_point = false;
  // Each zone is stored in a zero-filled table of this many rows; unused rows
  // stay (0, 0) and take part in the de-duplication (0 = no padding).
  std::array<int, 4> padding_rows = {0, 0, 0, 0};
  // Zones 3 and 4 both walk the e = 0 row (thesis) instead of zone 4 alone;
  // zone 2 walks e = 0 too, and zones 3/4 start even rows at a = 0 (the
  // copies are then removed by `deduplicate`).
  bool overlapping_walks = false;
  // Remove exact duplicates from the concatenated zones 1..4, keeping first
  // occurrences (R `unique`).
  bool deduplicate = false;
  Zone3Factor zone3_factor = Zone3Factor::Continuous;
  NullRule null_rule = NullRule::Continuous;
  // Safety cap on the number of generated points (guards absurd constants).
  std::size_t max_ommatidia = 20'000'000;
};

// The two profiles. thesis(): reproduces ../shared/reference ommatidia CSV
// (with the linear border) including its artefacts. clean(): the same model
// without implementation accidents; zone3 selects the one modelling choice.
ZoneRoutineOptions thesis_profile();
ZoneRoutineOptions clean_profile(Zone3Factor zone3 = Zone3Factor::Continuous);
// "thesis" / "clean"; throws std::invalid_argument on other names.
ZoneRoutineOptions profile_by_name(const std::string& name, Zone3Factor zone3);

struct Ommatidium {
  double azimuth_deg;
  double elevation_deg;
  int zone;  // 1..4 (a padding row of the thesis profile carries its table's zone)
  int row;   // signed row index: elevation row k, negative below the equator
};

struct Eye {
  std::vector<Ommatidium> ommatidia;
  // Points each zone generated, before losses and de-duplication.
  std::array<std::size_t, 4> generated_per_zone{};
  // Points of each zone in the final list.
  std::array<std::size_t, 4> count_per_zone() const;
};

// Azimuth increment (degrees) that spans the great-circle angle h_deg at
// elevation e_deg: 2 asin(sin(h/2) / cos e). Empty when the argument leaves
// asin's domain (|e| > 90 - |h|/2: the whole latitude circle is closer than h)
// or inputs are not finite. deg_to_rad: pi/180 or the truncated constant.
std::optional<double> azimuth_step_deg(double h_deg, double e_deg, double deg_to_rad);

// Elevations of the rows (degrees, >= 0) visited by the routine: e_0 = 0,
// e_{k+1} = e_k + v(e_k)/2 while e_k <= 90. Throws InputError if the vertical
// angles cannot advance (checked by validate_species already).
std::vector<double> row_elevations_deg(const InterommatidialAngles& angles);

// Horizontal interommatidial angle (degrees) of zone (1..4) at (a, e). Empty
// where the published rules define none (only with NullRule::EndRow).
std::optional<double> horizontal_angle_deg(int zone, double azimuth_deg, double elevation_deg,
                                           const InterommatidialAngles& angles,
                                           const ZoneRoutineOptions& options);

// Runs the zone routine. lateral / frontal: the border functions of zones 1/2
// and 3/4. Rows end at the border, at the hard limits (a < 270, a > -90), at
// the species' pole guard, where the azimuth step leaves asin's domain, and
// where no positive finite horizontal angle exists. Throws InputError if more
// than options.max_ommatidia points would be generated.
Eye generate_eye(const Species& species, const BorderFunction& lateral,
                 const BorderFunction& frontal, const ZoneRoutineOptions& options);

// Convenience: builds the borders of `species` with `method` and runs the routine.
Eye generate_eye(const Species& species, BorderMethod method, const ZoneRoutineOptions& options);

}  // namespace beeview::eye
