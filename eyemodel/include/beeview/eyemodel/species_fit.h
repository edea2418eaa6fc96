// Fitting the zone model to a measured eye (`beeview eye fit-species`,
// docs/eyemodel.md "Fitting a species to a real eye").
//
// Input: the viewing directions of one (right) eye in the eye-model frame
// (for a .eye scan: after eye_alignment). Output: the five interommatidial
// constants and a border table, i.e. a Species the zone routine can run.
//
// Constants — lattice-moment matching. For every ommatidium i, its six
// nearest neighbours (the first shell of a hexagonal lattice) with their
// offsets (x, y) east and north in the ommatidium's tangent plane (great-circle
// angle and bearing, degrees) give two moments:
//   Mxx = mean x^2,  Myy = mean y^2   (degrees^2).
// The zone model predicts them from its local spacings: rows along latitude
// circles, h = h(zone, a, e) apart within a row, rows v(e)/2 apart, every
// other row shifted by h/2 — the six nearest points of that lattice (a tied
// shell shares the weight). Where 2 v/2 = h the first shell changes between
// in-row and vertical neighbours and the oriented moments swap (as the data's
// do); bee lattices lie well to one side (Stürzl's honeybee: v/h = 0.3–1). Ceres minimises the
// relative differences (M_obs - M_pred) / M_pred over all interior
// ommatidia (neighbourhood balanced: the mean neighbour offset below 20 % of
// the mean neighbour distance, |e| <= 75 deg) under a Huber loss, the five
// constants bounded to [0.2, 30] degrees. The zone model's own rows do not
// keep the h/2 shift away from the midline (each row steps with its own h),
// so two more rounds correct the prediction by simulation: the zone model's
// eye at the current constants gives simulated/predicted ratios of the
// moments, carried to each target ommatidium from the nearest simulated one,
// and the fit is repeated with them.
//
// Border: the outline of the eye in elevation bands of border_band_deg: per
// band the largest azimuth (lateral) and the smallest (frontal), moved
// outwards by half the band's median same-row spacing (the zone routine stops
// a row within one spacing of the border). Caps as in Seidl's table: at half
// a band beyond the outermost bands the border meets the hard limits
// (270 / -90).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "beeview/eyemodel/ommatidia_csv.h"
#include "beeview/eyemodel/species.h"

namespace beeview::eye {

struct SpeciesFitOptions {
  double loss_scale = 0.1;         // Huber scale of the relative residuals, > 0
  double border_band_deg = 5.0;    // elevation band of the outline, [1, 30]
  InterommatidialAngles start;     // Ceres' starting point (default: Stürzl's honeybee)
  int max_iterations = 400;  // Ceres iterations per round (the moments have kinks: LM needs many small steps)
};

struct SpeciesFit {
  Species species;                 // fitted constants, measured border, acceptance as given
  InterommatidialAngles fitted;    // = species.angles
  std::size_t ommatidia = 0;       // directions given
  std::size_t used = 0;            // interior ommatidia in the objective
  double rms_relative_residual = 0;  // over all used residuals, at the solution
  double initial_cost = 0, final_cost = 0;
  // Standard error of each constant (h_min, h_mid, h_max, v_min, v_max;
  // degrees) from the Gauss-Newton covariance scaled by the residual
  // variance; infinity where the eye does not determine the constant. The
  // Huber loss and the correlated residuals make these indicative only.
  std::array<double, 5> standard_error_deg{};
  int iterations = 0;
  bool converged = false;
};

// The two moments of one ommatidium (see above). Exposed for tests.
struct LatticeMoments {
  double xx = 0, yy = 0;  // degrees^2
  bool interior = false;  // six neighbours found and balanced, |e| <= 75 deg
};
std::vector<LatticeMoments> lattice_moments(const std::vector<Direction>& eye);

// The zone model's prediction for spacing h_deg within a row and row
// distance row_deg (= v/2), both > 0 (otherwise all zero).
LatticeMoments predicted_lattice_moments(double h_deg, double row_deg);

// Fits constants and border. `right_eye` in the model frame (azimuth
// [-90, 270), elevation [-90, 90], degrees), at least 50 ommatidia;
// acceptance_deg in (0, 180) goes into the species unchanged. name/source
// become the species' name and provenance. Throws InputError(label, ...) on
// bad input or when too few interior ommatidia remain.
SpeciesFit fit_species(const std::vector<Direction>& right_eye, double acceptance_deg,
                       const std::string& name, const std::string& source,
                       const SpeciesFitOptions& options, const std::string& label);

// The outline border of an eye (see above): {lateral, frontal} tables.
BorderTables outline_border(const std::vector<Direction>& right_eye, double band_deg,
                            const std::string& label);

// A species as JSON in the layout parse_species_json reads (data/species/README.md).
std::string species_to_json(const Species& species);

}  // namespace beeview::eye
