// Fitting the zone model to a measured eye (`beeview eye fit-species`,
// docs/eyemodel.md "Fitting a species to a real eye").
//
// Input: the viewing directions of one (right) eye in the eye-model frame
// (for a .eye scan: after eye_alignment). Output: the five interommatidial
// constants and a border table, i.e. a Species the zone routine can run.
//
// Constants — lattice-moment matching. For every ommatidium i, its
// neighbours' offsets (x, y) east and north in its tangent plane (great-circle
// angle and bearing, degrees) give two soft six-neighbour moments
//   Mxx = sum w x^2 / sum w,  Myy = sum w y^2 / sum w   (degrees^2),
// w = 1 / (1 + exp((r - rho) / tau)), rho halfway between the 6th and 7th
// neighbour distance, tau = 0.05 rho: continuous when neighbours swap places.
// The zone model predicts them from its local spacings: rows along latitude
// circles, h = h(zone, a, e) apart within a row, rows v(e)/2 apart, every
// other row shifted by h/2; the same soft moments of that lattice are h^2
// times a function of (v/2)/h, tabulated once. Ceres minimises the moment
// differences relative to the predicted Mxx + Myy over all interior
// ommatidia (weighted mean offset below 20 % of the weighted mean distance,
// |e| <= 75 deg) under a Huber loss, the constants bounded to [0.2, 30] deg.
// The zone model's own rows do not keep the h/2 shift away from the midline
// (each row steps with its own h), so four more rounds correct the
// prediction by simulation: the zone model's eye at the current constants
// gives simulated - predicted moments, carried to each target ommatidium
// from the nearest simulated one, and the fit is repeated with them.
//
// Border: the outline of the eye in elevation bands of border_band_deg: per
// band the largest azimuth (lateral) and the smallest (frontal, clamped to
// <= 0: the model's rows start at the midline), each pushed outwards by half
// the model's h at the fitted constants (the routine stops a row within one
// step of the border). The outline closes half a band beyond the outermost
// bands at the mean of the last band's two sides. The pole guard is the
// larger extent; rows beyond the smaller one keep their a = 0 ommatidium.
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
  bool interior = false;  // seven neighbours within 8 deg, balanced, |e| <= 75 deg
};
std::vector<LatticeMoments> lattice_moments(const std::vector<Direction>& eye);

// The zone model's prediction for spacing h_deg within a row and row
// distance row_deg (= v/2), both > 0 with row/h in [0.002, 110] (otherwise
// all zero and interior false).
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
