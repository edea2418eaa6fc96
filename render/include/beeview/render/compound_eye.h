// The two compound eyes of a bee: ommatidia (viewing directions, acceptance
// angles, ray origins) and their layout in the bee-eye image.
//
// Two kinds of eyes:
// * zone-model eyes (from the ommatidia CSV / the zone routine): the model
//   describes the RIGHT eye (azimuth positive to the right); the left eye is
//   its mirror image (azimuth -> -azimuth). All rays of an eye start at the
//   eye's offset_m (default: the head centre). Image layout: rows and columns.
// * `.eye` eyes (CompoundRay's format, eyemodel/eye_file.h; e.g. micro-CT eyes):
//   every ommatidium has its own direction, acceptance angle and ray origin
//   (the focal point behind its lens). Image layout: two azimuth/elevation panels.
//
// Eye index 0 = left, 1 = right. Directions and origins are in the camera
// frame (directions.h: +x right, +y up, -z forward); origins in metres.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "beeview/eyemodel/eye_file.h"
#include "beeview/eyemodel/ommatidia_csv.h"
#include "beeview/render/camera.h"
#include "beeview/render/image.h"
#include "beeview/render/texture.h"

namespace beeview::render {

struct EyeOmmatidium {
  double azimuth_deg;     // of the viewing direction, (-180, 180] for .eye eyes
  double elevation_deg;   // [-90, 90]
  double acceptance_deg;  // FWHM of the acceptance function, (0, 180)
  int row;                // zone-model eyes: elevation row index k (0 = the row nearest the equator, + up); .eye eyes: 0
  int column;             // zone-model eyes: index in the row outward from the front (a >= 0: 0, 1, ...; a < 0: -1, -2, ...); .eye eyes: 0
  // Ray origin relative to the eye's offset_m (camera frame, metres):
  // zone-model eyes 0; .eye eyes the focal point (lens - focal offset x axis), scaled.
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
};

// How paint() lays the ommatidia out.
enum class EyeLayout {
  // Zone-model eyes only: rows by elevation (top = highest), columns by index
  // in the row, s x s pixels per ommatidium, odd rows shifted by s/2 towards
  // the lateral side (hexagonal packing); left eye left, right eye right, 2s gap.
  Rows,
  // Any eye: per eye a panel in the sinusoidal (equal-area) projection about
  // the eye's central azimuth a_c (that of its mean direction):
  // x = (a - a_c) cos e, y = e (degrees; azimuth increasing to the right,
  // elevation up, one common elevation axis and the same scale for both
  // eyes); the left eye's panel on the left, the right eye's on the right, a
  // 2s gap. Equal-area, so every ommatidium gets about the same number of
  // pixels, as in the Rows layout, also near the poles. Scale: s pixels per
  // median interommatidial angle. Every pixel takes the colour of the
  // ommatidium whose direction is nearest to the pixel centre's direction,
  // if that angle is at most kPanelCutoff x the angle from that ommatidium
  // to the farthest of its 6 nearest neighbours (its local spacing, so that
  // anisotropic lattices leave no holes); black otherwise (outside the eye).
  // An eye reaching more than 180 degrees of azimuth from a_c is cut there.
  Panels,
};
EyeLayout parse_eye_layout(const std::string& name);  // "rows" / "panels"

class CompoundEye {
 public:
  // Panels layout: cut-off in units of the nearest ommatidium's local spacing
  // (angle to the farthest of its 6 nearest neighbours). A regular hexagonal
  // lattice needs 1/sqrt(3) = 0.58 to leave no holes; 0.75 also closes the
  // gaps of the irregular micro-CT lattices and keeps the border tight
  // (about 3/4 of a spacing beyond the outermost axes).
  static constexpr double kPanelCutoff = 0.75;
  // Panels layout: each panel is at most this many pixels wide and high (the
  // scale is reduced if needed).
  static constexpr int kMaxPanelPx = 4096;

  // Zone-model eye. right_eye: directions of the right eye (as in the
  // ommatidia CSV); acceptance_deg in (0, 180). Rows are elevations equal
  // within 1e-9 deg. Layout: Rows. Throws InputError on an empty list or a bad angle.
  CompoundEye(const std::vector<eye::Direction>& right_eye, double acceptance_deg);

  // `.eye` eye from parsed records (both eyes): lens x < 0 -> left eye, x > 0
  // -> right eye, each in file order; x == 0 is an error. Per ommatidium:
  // direction = the record's unit axis, acceptance = acceptance_rad, ray
  // origin = scale_m_per_mm x (position_mm - focal_offset_mm x axis).
  // scale_m_per_mm: metres per file unit, finite and > 0 (1e-3: millimetres).
  // label names the file in errors, with each record's line (records not read
  // from a file, line 0, are named by their number instead). Layout: Panels. Throws
  // InputError(label, line, field, ...) for x == 0, an empty eye, bad values.
  static CompoundEye from_eye_file(const std::vector<eye::EyeFileOmmatidium>& records, double scale_m_per_mm = 1e-3,
                                   const std::string& label = "");

  // eye: 0 = left, 1 = right.
  const std::vector<EyeOmmatidium>& ommatidia(int eye) const { return eyes_[eye]; }
  std::size_t size() const { return eyes_[0].size() + eyes_[1].size(); }
  // True for zone-model eyes (the Rows layout exists).
  bool has_rows() const { return has_rows_; }
  // True if any ommatidium has a non-zero origin_m (.eye eyes): the renderer
  // then sets the ray origin per ommatidium.
  bool has_ommatidium_origins() const { return has_origins_; }

  // Offset of each eye from the head centre (camera frame, metres); default 0.
  // Added to every ommatidium's origin_m.
  const Eigen::Vector3d& offset_m(int eye) const { return offsets_[eye]; }
  void set_offset_m(int eye, const Eigen::Vector3d& offset_m);

  // Unit viewing direction of an ommatidium in the camera frame.
  Eigen::Vector3d direction(int eye, std::size_t index) const;
  // World position (metres) where the ommatidium's rays start for a camera
  // pose: pose.position() + pose.rotation() (offset_m(eye) + origin_m).
  Eigen::Vector3d ray_origin_m(int eye, std::size_t index, const Pose& pose) const;

  // Sets one ommatidium's acceptance angle, in (0, 180) degrees (else InputError).
  void set_acceptance_deg(int eye, std::size_t index, double acceptance_deg);
  // Sets every ommatidium's acceptance angle (in (0, 180) degrees).
  void set_acceptance_deg(double acceptance_deg);

  // Mean great-circle angle (degrees) from each ommatidium of `eye` to its 6
  // nearest neighbours in the same eye (fewer if the eye has fewer than 7).
  // Computed once (k-d tree, DirectionIndex; no O(N²) pass) and cached. InputError for an
  // eye with fewer than 2 ommatidia.
  const std::vector<double>& interommatidial_angles_deg(int eye) const;
  // Indices (in ommatidia(eye)) of those 6 nearest neighbours; an eye with
  // fewer than 7 ommatidia pads with the ommatidium's own index. Cached with
  // the angles; InputError for an eye with fewer than 2 ommatidia.
  const std::vector<std::array<std::uint32_t, 6>>& neighbours(int eye) const;

  EyeLayout layout() const { return layout_; }
  // Rows needs a zone-model eye (InputError otherwise).
  void set_layout(EyeLayout layout);

  // Image size for ommatidium size s >= 1 pixels (the Rows square size; the
  // Panels scale, see EyeLayout).
  int image_width(int s) const;
  int image_height(int s) const;
  // Rows: top-left pixel of the ommatidium's square. Panels: the pixel that
  // contains the ommatidium's direction (painted in its colour unless another
  // ommatidium's direction is nearer to that pixel's centre).
  void pixel(int eye, std::size_t index, int s, int& x0, int& y0) const;
  // Paints the colours (left eye then right eye, in ommatidia() order) into an
  // image (black elsewhere). Throws InputError for s < 1 or a size mismatch.
  Image paint(const std::vector<Rgb>& colours, int s) const;

 private:
  struct Cache;
  struct Panels;
  CompoundEye() = default;
  const Panels& panels(int s) const;
  void finish_origins();

  std::array<std::vector<EyeOmmatidium>, 2> eyes_;
  std::array<Eigen::Vector3d, 2> offsets_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  int x_min_ = 0, x_max_ = 0, y_min_ = 0, y_max_ = 0;  // right-eye column / row ranges (Rows)
  bool has_rows_ = false, has_origins_ = false;
  EyeLayout layout_ = EyeLayout::Rows;
  // Interommatidial angles and panel layouts, computed on first use; shared
  // by copies (they depend only on the directions, which never change).
  std::shared_ptr<Cache> cache_;
};

// Reads a `.eye` file and builds both eyes (CompoundEye::from_eye_file);
// errors name the file and the line.
CompoundEye load_eye_file_eye(const std::string& path, double scale_m_per_mm = 1e-3);

// The local acceptance rule: Δρ_i = k Δφ_i, Δφ_i = interommatidial_angles_deg
// (mean angle to the 6 nearest neighbours in the same eye), with k chosen so
// that the right-eye ommatidium nearest the frontal equator (azimuth 0,
// elevation 0) gets exactly reference_acceptance_deg (in (0, 180); the
// species' value, 2.6 degrees for the honeybee). Sets every ommatidium's
// acceptance. Throws InputError if an eye has fewer than 2 ommatidia or a
// resulting angle is outside (0, 180).
struct LocalAcceptance {
  double k;                       // Δρ / Δφ
  std::size_t reference_index;    // in ommatidia(1)
  double reference_spacing_deg;   // Δφ of the reference ommatidium
  double min_acceptance_deg, max_acceptance_deg;
};
LocalAcceptance apply_local_acceptance(CompoundEye& eye, double reference_acceptance_deg);

// Agent output: one record per ommatidium, left eye then right eye.
// CSV: header `eye,index,azimuth_deg,elevation_deg,r,g,b,dir_x,dir_y,dir_z`
// (eye 0 = left, 1 = right, colours in [0, 1]; angles of the viewing
// direction in the head (camera) frame, directions.h convention; dir the
// same direction as a unit vector in the world frame for the pose rendered,
// agent_directions). NPY: float64 array of shape (N, 10) with the same columns.
// An azimuth (degrees, finite) as agent outputs give it: in (-180, 180],
// with +0 (never -0) for due ahead.
double agent_azimuth_deg(double azimuth_deg);
// Every ommatidium's unit viewing direction in the world frame for `pose`
// (pose.rotation() x direction(eye, index)): x, y, z per ommatidium, left eye
// then right eye.
std::vector<double> agent_directions(const CompoundEye& eye, const Pose& pose);
// Columns appended after dir_z (e.g. receptor signals, docs/receptors.md):
// their names and one row of values per ommatidium (CompoundEye order).
struct AgentColumns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
};
std::string agent_csv(const CompoundEye& eye, const std::vector<Rgb>& colours, const Pose& pose,
                      const AgentColumns& extra = {});
std::string agent_npy(const CompoundEye& eye, const std::vector<Rgb>& colours, const Pose& pose,
                      const AgentColumns& extra = {});

}  // namespace beeview::render
