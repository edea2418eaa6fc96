// Fitting the zone model to a measured eye (`beeview eye fit-species`,
// docs/eyemodel.md "Fitting a species to a real eye").
//
// Input: the viewing directions of one (right) eye in the eye-model frame
// (for a .eye scan: after eye_alignment). Output: the five interommatidial
// constants and a border table, i.e. a Species the zone routine can run.
//
// Constants — lattice-moment matching. For every ommatidium i, Gaussian-
// weighted neighbour sums over the other ommatidia within 5 sigma
// (w = exp(-r^2 / 2 sigma^2), r the great-circle angle, offsets (x, y) east
// and north in the ommatidium's tangent plane, degrees):
//   S0 = sum w,  and the moment tensor Sxx = sum w x^2, Syy = sum w y^2,
//   Sxy = sum w x y, compared through its eigenvalues (rotation-invariant:
//   a real eye's rows need not run along latitude circles).
// The zone model predicts them from its local spacings h = h(zone, a, e)
// along a row and v(e)/2 between rows: the own row contributes the points at
// x = +-m h; every other row n (at y = n v/2) contributes its points at a
// phase that drifts along the eye, so on average
//   (1/h) integral w(x, y_n) [1, x^2, y_n^2] dx   (closed-form Gaussian integrals).
// Ceres minimises the relative differences (S_obs - S_pred) / S_pred of S0
// and of the two eigenvalues over all interior ommatidia (neighbourhood balanced: the mean
// neighbour offset below 20 % of the mean neighbour distance, |e| <= 75 deg)
// under a Huber loss, the five constants bounded to [0.2, 30] degrees. The
// lattice prediction is biased (row phases are not random near the midline,
// spacings vary within the neighbourhood), so two more rounds correct it by
// simulation: the zone model's own eye at the current constants gives
// simulated/predicted ratios of the sums, carried to each target ommatidium
// from the nearest simulated one, and the fit is repeated with them.
// Measured: an eye generated with Stürzl's constants is recovered within
// 1.3 % per constant; one with constants perturbed by up to 20 % within 3.5 %.
//
// Border: the outline of the eye in elevation bands of border_band_deg: per
// band the largest azimuth (lateral) and the smallest (frontal), moved
// outwards by half the band's median same-row spacing (the zone routine stops
// a row within one spacing of the border). Caps as in Seidl's table: at half
// a band beyond the outermost bands the border meets the hard limits
// (270 / -90).
#pragma once

#include <string>
#include <vector>

#include "beeview/eyemodel/ommatidia_csv.h"
#include "beeview/eyemodel/species.h"

namespace beeview::eye {

struct SpeciesFitOptions {
  double sigma_deg = 2.5;          // neighbour weight width, (0.2, 20)
  double loss_scale = 0.1;         // Huber scale of the relative residuals, > 0
  double border_band_deg = 5.0;    // elevation band of the outline, [1, 30]
  InterommatidialAngles start;     // Ceres' starting point (default: Stürzl's honeybee)
  int max_iterations = 100;
};

struct SpeciesFit {
  Species species;                 // fitted constants, measured border, acceptance as given
  InterommatidialAngles fitted;    // = species.angles
  std::size_t ommatidia = 0;       // directions given
  std::size_t used = 0;            // interior ommatidia in the objective
  double rms_relative_residual = 0;  // over all used residuals, at the solution
  double initial_cost = 0, final_cost = 0;
  int iterations = 0;
  bool converged = false;
};

// Neighbour sums of one ommatidium (see above). Exposed for tests.
struct NeighbourMoments {
  double s0 = 0, sxx = 0, syy = 0, sxy = 0;
  bool interior = false;
};
std::vector<NeighbourMoments> neighbour_moments(const std::vector<Direction>& eye, double sigma_deg);

// The zone model's prediction of the sums for local spacings h_deg (along
// the row) and row distance row_deg (= v/2), both > 0.
NeighbourMoments predicted_moments(double h_deg, double row_deg, double sigma_deg);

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
