// Numbers that say how well an eye matches measurements: outline vs border
// table, ommatidia per zone, field of view (one eye, both eyes, binocular
// overlap, blind sector), ommatidial density. Pure functions; angles in
// degrees, solid angles in steradians. Definitions: docs/validation.md.
//
// Directions are model directions (ommatidia_csv.h `Direction`, frame of
// eye_alignment.h): azimuth 0 ahead, positive towards the right eye's lateral
// side; elevation positive up. Right-eye azimuths are used as given (the zone
// routine writes [-90, 270)).
//
// Field of view (FOV) of a set of directions: the union of cones ("coverage
// cones") around the ommatidial axes. The half-angle of ommatidium i is
// spacing_factor x (median angle to its `neighbours` nearest neighbours);
// the default 0.75 x median of 6 covers hexagonal (needs 0.577), square
// (0.707) and the zone routine's stretched lattices (<= 0.6) without gaps,
// and puts the FOV edge about 3/4 of a spacing beyond the outermost axes (the
// conventional "half an interommatidial angle" plus the scallops between the
// cones). A fixed half-angle (e.g. half the acceptance angle) can be given
// instead.
//
// Solid angles are integrated in latitude bands (default 0.05 degrees): on
// each band's centre latitude the covered azimuths are computed exactly (each
// cone meets a latitude circle in one arc, whose half-width follows from the
// spherical law of cosines), and the band weighs (pi/180) x covered degrees x
// (sin e2 - sin e1), the exact solid angle per azimuth degree of the band.
// Error bound: a cone's half-width on the latitude circles of a band is
// unimodal in latitude (it has one maximum, at sin e* = sin e_c / cos r), so
// per band the covered set lies between the union of the cones' smallest arcs
// in the band (taken at a band edge) and the union of their largest arcs
// (at a band edge or at e*). Summing both gives a rigorous bracket
// [lower, upper] of the exact solid angle of the union (and, by monotonicity,
// of unions, intersections and complements of such sets).
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "beeview/core/direction_index.h"
#include "beeview/eyemodel/eye_alignment.h"
#include "beeview/eyemodel/ommatidia_csv.h"
#include "beeview/eyemodel/species.h"

namespace beeview::eye {

// ---------------------------------------------------------------------------
// The index of a right eye's ommatidium directions (unit vectors of
// (azimuth, elevation); core/direction_index.h).
DirectionIndex direction_index(const std::vector<Direction>& directions);

// ---------------------------------------------------------------------------
// Outline: the outermost ommatidia of a right eye.
struct EyeOutline {
  // Per elevation band (or row) the ommatidium with the largest azimuth
  // (lateral side) and the one with the smallest azimuth (frontal side), with
  // their own (azimuth, elevation), in increasing elevation.
  std::vector<Direction> lateral, frontal;
  double band_width_deg = 0;  // 0: rows (ommatidia of exactly equal elevation)
};

// band_width_deg = 0 groups ommatidia of exactly equal elevation (the rows of
// a zone-model eye); > 0 uses bands [k w, (k+1) w) (unstructured real eyes;
// docs use 2 degrees). Throws InputError(field "direction") for a non-finite
// direction or an empty eye, std::invalid_argument for a negative or
// non-finite width.
EyeOutline eye_outline(const std::vector<Direction>& right_eye, double band_width_deg = 0);

// Great-circle distance (degrees) from p to a polyline whose consecutive
// vertices are joined by great-circle arcs (the shorter arc). A single vertex
// is a point. Throws std::invalid_argument for an empty polyline.
double distance_to_polyline_deg(const Direction& p, const std::vector<Direction>& polyline);

struct SideDistances {
  std::vector<BorderPoint> points;   // the border table's points
  std::vector<double> distance_deg;  // per point, to the outline side
  double rms_deg = 0, max_deg = 0;
};
struct OutlineDistances {
  SideDistances lateral, frontal;
};
// For every border point (e_i, a_i) of the tables the distance to the outline
// side of the same name (lateral table -> lateral outline, frontal ->
// frontal), and RMS / max per side.
OutlineDistances border_to_outline_distances(const EyeOutline& outline, const BorderTable& lateral,
                                             const BorderTable& frontal);

// ---------------------------------------------------------------------------
// Zones (the quadrant rule of zone_routine.h, ties as the clean profile
// assigns them): a >= 0: zone 1 if e >= 0 else 2; a < 0: zone 4 if e >= 0
// else 3. Azimuth taken in [-90, 270) (wrapped first).
int zone_of(const Direction& d);
std::array<std::size_t, 4> count_per_zone(const std::vector<Direction>& right_eye);

// ---------------------------------------------------------------------------
// Field of view.
struct CoverageCone {
  Direction axis;
  double half_angle_deg;  // (0, 90]: the cap must be convex for the error bound
};

struct CoverageOptions {
  int neighbours = 6;            // >= 1: nearest neighbours for the spacing
  double spacing_factor = 0.75;  // > 0: half-angle = factor x median spacing
  double fixed_half_angle_deg = 0;  // > 0 overrides the spacing rule
};

// Coverage cones of an eye (>= neighbours + 1 ommatidia unless a fixed angle
// is given; half-angles capped at 90). Throws InputError(field "direction")
// for non-finite directions, std::invalid_argument for bad options or too
// few ommatidia.
std::vector<CoverageCone> coverage_cones(const std::vector<Direction>& eye, const CoverageOptions& options = {});
// The mirror image (a -> -a) of cones, e.g. a left eye from a right eye.
std::vector<CoverageCone> mirror_cones(const std::vector<CoverageCone>& cones);

// A solid angle with its rigorous bracket (see the top of this file).
struct SolidAngleSr {
  double value = 0, lower = 0, upper = 0;
  double error_bound() const { return value - lower > upper - value ? value - lower : upper - value; }
};

// A region of the sphere as covered azimuth arcs on latitude bands.
class Coverage {
 public:
  Coverage() = default;
  // The union of the cones on a latitude grid of step latitude_step_deg (in
  // (0, 1], dividing 180 into an integer number of bands to 1e-9). Throws
  // std::invalid_argument for a bad step or cone, InputError for non-finite cones.
  explicit Coverage(const std::vector<CoverageCone>& cones, double latitude_step_deg = 0.05);

  Coverage united(const Coverage& other) const;      // same step required
  Coverage intersected(const Coverage& other) const;
  Coverage complement() const;

  double latitude_step_deg() const { return step_deg_; }
  // Whole sphere, and the part between latitudes e1 < e2 (multiples of the
  // step within 1e-9, in [-90, 90]).
  SolidAngleSr solid_angle_sr() const;
  SolidAngleSr solid_angle_sr(double e1_deg, double e2_deg) const;
  // Covered azimuth (degrees, [0, 360]) on the latitude circle e (a multiple
  // of the step within 1e-9, exact there), optionally only the part with
  // azimuth in [az_from, az_to) (az_to - az_from in (0, 360]).
  double width_deg(double elevation_deg) const;
  double width_deg(double elevation_deg, double az_from_deg, double az_to_deg) const;

 private:
  using Arcs = std::vector<std::pair<double, double>>;  // disjoint sorted [a0, a1) in [0, 360]
  int bands_ = 0;
  double step_deg_ = 0;
  std::vector<Arcs> lower_, mid_, upper_;  // per band: inner set, at the centre, outer set
  std::vector<Arcs> edge_;                 // per band edge (bands_ + 1 latitudes)
  int edge_index(double elevation_deg) const;
};

// Both eyes: the FOV of each, the union, the binocular overlap (left and
// right), the blind region (neither); widths on latitude circles split into
// the frontal half (azimuth in [-90, 90)) and the caudal half ([90, 270)).
struct LatitudeWidths {
  double elevation_deg;
  double right_deg, left_deg, union_deg;
  double overlap_frontal_deg, overlap_caudal_deg;
  double blind_frontal_deg, blind_caudal_deg;
};
struct BandSolidAngles {
  double elevation_min_deg, elevation_max_deg;
  double right_sr, union_sr, overlap_sr, blind_sr;
};
struct BinocularField {
  SolidAngleSr right_sr, left_sr, union_sr, overlap_sr, blind_sr;
  LatitudeWidths equator;
  std::vector<LatitudeWidths> profile;  // every profile_step_deg from -90 to 90
  std::vector<BandSolidAngles> bands;   // band_deg wide, from -90 to 90
};
// band_deg and profile_step_deg: multiples of latitude_step_deg dividing 180.
BinocularField binocular_field(const std::vector<CoverageCone>& right, const std::vector<CoverageCone>& left,
                               double band_deg = 10, double profile_step_deg = 1,
                               double latitude_step_deg = 0.05);
// The same from coverages built already (same latitude step).
BinocularField binocular_field(const Coverage& right, const Coverage& left, double band_deg = 10,
                               double profile_step_deg = 1);

// ---------------------------------------------------------------------------
// Density.
struct DensityBin {
  double azimuth_min_deg, azimuth_max_deg, elevation_min_deg, elevation_max_deg;
  std::size_t count;
  double bin_sr;   // exact: (pi/180) (a2 - a1) (sin e2 - sin e1)
  double per_sr;   // count / bin_sr
};
// Ommatidia per steradian on an azimuth x elevation grid: azimuths from
// azimuth_min_deg over 360 degrees, elevations from -90 to 90; bin sizes must
// divide 360 / 180 (to 1e-9). Directions are wrapped into the azimuth range;
// a direction on a bin edge belongs to the bin above it (e = 90 to the top bin).
std::vector<DensityBin> density_map(const std::vector<Direction>& eye, double bin_azimuth_deg = 10,
                                    double bin_elevation_deg = 10, double azimuth_min_deg = -90);

struct DensityBand {
  double elevation_min_deg, elevation_max_deg;
  std::size_t count;
  double band_sr;     // whole latitude band: 2 pi (sin e2 - sin e1)
  double fov_sr;      // the part of the band inside `fov`
  double per_fov_sr;  // count / fov_sr (0 if fov_sr is 0)
};
// Ommatidia per steradian of the eye's own FOV in elevation bands (band_deg a
// multiple of fov's latitude step dividing 180).
std::vector<DensityBand> density_by_elevation(const std::vector<Direction>& eye, const Coverage& fov,
                                              double band_deg = 10);

}  // namespace beeview::eye
