// Bringing a real eye (a `.eye` file, e.g. a micro-CT scan) into the eye-model
// frame, so that it can be compared with (or fitted by) a zone-model eye.
// docs/validation.md "Alignment" describes the method and its results.
//
// Frames. The model (head) frame is beeview's camera frame: +x right, +y up,
// -z forward. A model direction (azimuth a, elevation e, degrees) is the unit
// vector d = (cos e sin a, sin e, -cos e cos a). Azimuth 0 = straight ahead,
// positive towards +x (the right eye's lateral side); elevation positive up.
//
// What is known about the files (data/eyes/*-real.eye): they hold both eyes,
// mirror-symmetric in x (lens x > 0 = right eye), and the mean viewing
// direction points to -z; the head's pitch in the scanner is unknown. So:
//  * the eyes are split by the sign of the lens x coordinate (a lens exactly
//    at x = 0 is an error);
//  * the only rotation that keeps the bilateral symmetry (the x -> -x mirror)
//    is a rotation about the x axis: the pitch. It is fitted against a
//    reference right eye (normally the zone-model honeybee eye);
//  * as a check, a full 3-DOF rotation is fitted from the same pitch start
//    (with yaw and roll started deliberately off, at +3 and -3 degrees). For
//    mirror-symmetric eyes the objective is even in yaw and roll, so the check
//    must return yaw = roll = 0 (to the solver tolerance) and the same pitch.
//
// Objective (a soft, robust ICP). Both eyes are used: the right eye against
// the reference, the mirrored left eye against the same reference (the
// mirror of a rotation about x is itself; for an exactly mirror-symmetric
// file the left eye repeats the right eye's terms, so the pitch fit then uses
// the right eye alone: the same objective). Each real direction y = R x scores
//     l(y) = -log( (1 - w) * mean_j vMF_kappa(y . m_j) + w / (4 pi) ),
// the negative log-likelihood of y under a mixture of von Mises-Fisher
// kernels (a spherical Gaussian of width sigma, kappa = 1/sigma^2) centred on
// the reference directions m_j, plus a uniform outlier component of weight w.
// l is a robust angular mismatch: for one nearby reference direction at angle
// t it grows like t^2 / (2 sigma^2) and it is bounded by -log(w / 4 pi), so a
// real ommatidium far outside the reference field costs a constant and cannot
// pull the fit (a redescending loss, stronger than Cauchy). The kernels are
// truncated at 3.5 sigma with a C1 taper (the kernel minus its tangent at the
// cutoff); the candidate reference directions of every real direction are
// re-matched at the start of each outer iteration (with a margin of
// max(sigma, 1.5) degrees), and an outer iteration is repeated when the
// rotation moved by more than the margin. sigma is annealed (default 4, then
// 2 degrees): each level starts from the previous solution. Ceres'
// GradientProblemSolver (BFGS line search) minimises the mean of l.
//
// Why not hard ICP (nearest reference direction, Cauchy loss)? The scanned
// eyes lie inside the much larger reference field, so every real direction
// finds a reference direction within about half a lattice spacing at almost
// any pitch: over +-20 degrees the hard-ICP cost changes by only 7-12 % and,
// on a 1-degree scan over +-60 degrees, it has about 30 lattice-sized local
// minima for each of the three scanned eyes (alignment_profile() computes
// both curves). A kernel wider than the reference spacing (sigma >= 1.2 x
// the honeybee's median nearest-neighbour spacing of 1.64 degrees) makes the
// objective smooth; it then measures how well the real ommatidia sit in the
// dense parts of the reference eye. On the same scan it has exactly one
// minimum (at sigma 4 and 2) for all three eyes, and the fit converges to the
// same pitch (to 1e-4 degrees) from every start tried, -45 to +45 degrees;
// the kernel's C1 taper keeps the line search smooth. On a synthetic eye (the
// reference itself, rotated) the minimum lies within 0.02 degrees of the true
// pitch at sigma = 2 (the residual bias of a finite kernel at the eye's edge).
#pragma once

#include "beeview/core/direction_index.h"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "beeview/eyemodel/eye_file.h"
#include "beeview/eyemodel/ommatidia_csv.h"

namespace beeview::eye {

// Unit vector (camera frame, see above) of a model direction. Angles in
// degrees; any finite values (elevation outside [-90, 90] wraps over the pole
// as the formula does). Throws InputError(field "direction") if not finite.
std::array<double, 3> direction_to_vector(const Direction& direction);

// Model direction of a vector (need not be unit length). Elevation in
// [-90, 90] (atan2 of y and the horizontal length: no asin domain issue);
// azimuth wrapped into [azimuth_min_deg, azimuth_min_deg + 360): use -90 (the
// default) for a right eye, -270 for a left eye in the head frame. At the
// poles (x = z = 0) the azimuth is 0 wrapped into that range. Throws
// InputError(field "direction") for a zero-length or non-finite vector or a
// non-finite azimuth_min_deg.
Direction vector_to_direction(const std::array<double, 3>& v, double azimuth_min_deg = -90.0);

// Great-circle angle between two directions (degrees, [0, 180]); accurate for
// tiny and near-antipodal angles (atan2 form).
double angle_between_deg(const Direction& a, const Direction& b);
using beeview::angle_between_deg;  // of two vectors (core/direction_index.h)

// The mirror image of directions (a -> -a): a right eye's model directions
// become the left eye's head-frame directions and vice versa. Output azimuths
// are wrapped into [azimuth_min_deg, azimuth_min_deg + 360).
std::vector<Direction> mirror_directions(const std::vector<Direction>& directions,
                                         double azimuth_min_deg);

struct AlignmentOptions {
  double start_pitch_deg = 0.0;  // finite; where the pitch fit starts
  // Kernel widths of the annealing levels (degrees, each > 0, any order is
  // used as given; the last one defines the result).
  std::vector<double> sigma_schedule_deg = {4.0, 2.0};
  double outlier_weight = 0.1;  // w in (0, 1)
  double kernel_cutoff_sigmas = 3.5;  // truncation of the kernels, in [2, 10]
  int max_outer_iterations = 20;      // per annealing level, >= 1
  int max_solver_iterations = 100;    // Ceres line-search iterations per solve, >= 1
  bool fit_3dof_check = true;         // also fit the full rotation (both eyes)
};

struct AlignedEye {
  std::string label;
  // Model-frame (head-frame) directions in degrees, in file order within
  // each eye. Right eye: azimuth in [-90, 270). Left eye: the same formula,
  // so its lateral azimuths are negative, in [-270, 90); mirror_directions(
  // left_eye, -90) puts it in the right eye's convention.
  std::vector<Direction> right_eye, left_eye;
  std::vector<double> right_acceptance_deg, left_acceptance_deg;
  std::vector<std::size_t> right_record, left_record;  // 0-based index in the input
  // The fitted rotation about +x (right-handed) applied to the file frame:
  // model = R_x(pitch) * file. Positive pitch raises the file's forward (-z)
  // direction. In (-180, 180].
  double pitch_deg = 0;
  // How well the pitch is determined: the objective's curvature at the
  // solution (central differences, +-0.5 degrees; nats per direction per
  // rad^2) and the Laplace standard error 1 / sqrt(N f'') (degrees), N = the
  // number of distinct real directions (one eye if the file is mirror-
  // symmetric). The latter treats the real directions as independent samples
  // of the reference density: an indication of the spread, not a guarantee.
  // Infinite if the curvature is not positive.
  double pitch_curvature_per_rad2 = 0;
  double pitch_standard_error_deg = 0;
  // The full 3-DOF fit (angle-axis rotation vector, degrees: direction =
  // axis, length = angle; component 0 is the pitch part), from start
  // (start_pitch, +3, -3). Zeros if fit_3dof_check is false.
  std::array<double, 3> rotation_vector_3dof_deg{};
  double yaw_roll_3dof_deg = 0;  // |(rv_y, rv_z)| of the 3-DOF fit: ~0 for symmetric eyes
  // Angular distance from every aligned real direction (both eyes, the left
  // one mirrored) to its nearest reference direction: RMS and median.
  double rms_mismatch_deg = 0, median_mismatch_deg = 0;
  // Largest angle between a right-eye direction and the nearest mirrored
  // left-eye direction in the file (0 for exactly mirror-symmetric files).
  double mirror_asymmetry_deg = 0;
  double objective = 0;     // mean l(y) at the solution (last sigma), nats per direction
  double final_sigma_deg = 0;
  int iterations = 0;       // Ceres iterations of the pitch fit, summed over levels
  int outer_iterations = 0; // re-matchings of the pitch fit, summed over levels
  bool converged = false;   // every level of the pitch fit converged
  int iterations_3dof = 0;
  bool converged_3dof = false;
};

// Splits `eye` (both eyes of a .eye file) by lens x, fits the pitch (and the
// 3-DOF check) against `reference_right_eye` (model directions of a right
// eye, e.g. the zone-model honeybee), and returns both eyes in the model
// frame. label names the file in errors: InputError(label, 0, field, ...)
// with field "record N" (N = 1-based record) for a non-finite value, a zero
// axis or a lens at exactly x = 0; field "eye" for an eye with no ommatidia
// on one side; "reference" for an empty or non-finite reference; "options"
// for bad options.
AlignedEye align_eye_file(const std::vector<EyeFileOmmatidium>& eye,
                          const std::vector<Direction>& reference_right_eye, const std::string& label,
                          const AlignmentOptions& options = {});

// The objectives along a pitch scan, for reports: at each pitch, the mean
// soft objective l (at sigma_deg) and the mean hard-ICP cost (Cauchy loss of
// the nearest-reference angle, scale cauchy_scale_deg: s^2 log(1 + (t/s)^2),
// degrees^2), means over both eyes (the right eye alone when the file is
// mirror-symmetric: the same values). Same input checks as align_eye_file.
struct AlignmentProfile {
  std::vector<double> pitch_deg, soft_objective, hard_icp_cauchy_deg2;
};
AlignmentProfile alignment_profile(const std::vector<EyeFileOmmatidium>& eye,
                                   const std::vector<Direction>& reference_right_eye,
                                   const std::string& label, const std::vector<double>& pitches_deg,
                                   double sigma_deg = 2.0, double cauchy_scale_deg = 1.0,
                                   double outlier_weight = 0.1);

// Applies R_x(pitch_deg) (right-handed, about +x) to .eye records: lens
// positions and axes; acceptance and focal offset are kept. Aligning eye
// records rotated by -p recovers a pitch of +p (used to make test eyes).
// Throws InputError(field "pitch_deg") if pitch_deg is not finite.
std::vector<EyeFileOmmatidium> rotate_eye_records_about_x(const std::vector<EyeFileOmmatidium>& eye,
                                                          double pitch_deg);

}  // namespace beeview::eye
