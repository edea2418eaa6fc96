// The two compound eyes of a bee: ommatidia (viewing directions, acceptance
// angles) and their layout in the bee-eye image.
//
// The eye model describes the RIGHT eye (azimuth positive to the right); the
// left eye is its mirror image (azimuth -> -azimuth). Eye index 0 = left,
// 1 = right. Directions are in the camera frame (directions.h).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "beeview/eyemodel/ommatidia_csv.h"
#include "beeview/render/image.h"
#include "beeview/render/texture.h"

namespace beeview::render {

struct EyeOmmatidium {
  double azimuth_deg;
  double elevation_deg;
  double acceptance_deg;  // FWHM of the acceptance function
  int row;                // elevation row index k (0 = the row nearest the equator, + up)
  int column;             // index in the row outward from the front (a >= 0: 0, 1, ...; a < 0: -1, -2, ...)
};

class CompoundEye {
 public:
  // right_eye: directions of the right eye (as in the ommatidia CSV);
  // acceptance_deg in (0, 180). Rows are elevations equal within 1e-9 deg.
  // Throws InputError on an empty list or a bad angle.
  CompoundEye(const std::vector<eye::Direction>& right_eye, double acceptance_deg);

  // eye: 0 = left, 1 = right.
  const std::vector<EyeOmmatidium>& ommatidia(int eye) const { return eyes_[eye]; }
  std::size_t size() const { return eyes_[0].size() + eyes_[1].size(); }
  // Offset of each eye from the head centre (camera frame, metres); default 0.
  const Eigen::Vector3d& offset_m(int eye) const { return offsets_[eye]; }
  void set_offset_m(int eye, const Eigen::Vector3d& offset_m);

  // Bee-eye image layout for ommatidia of s x s pixels (s >= 1): rows by
  // elevation (top = highest), columns by index in the row, left eye on the
  // left, right eye on the right, a 2s gap between them; rows with an odd row
  // index are shifted by s/2 towards the lateral side (hexagonal packing).
  int image_width(int s) const;
  int image_height(int s) const;
  // Top-left pixel of an ommatidium's square.
  void pixel(int eye, std::size_t index, int s, int& x0, int& y0) const;
  // Paints the colours (left eye then right eye, in ommatidia() order) into an
  // image (black elsewhere). Throws InputError for s < 1 or a size mismatch.
  Image paint(const std::vector<Rgb>& colours, int s) const;

 private:
  std::array<std::vector<EyeOmmatidium>, 2> eyes_;
  std::array<Eigen::Vector3d, 2> offsets_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  int x_min_ = 0, x_max_ = 0, y_min_ = 0, y_max_ = 0;  // right-eye column / row ranges
};

// Agent output: one record per ommatidium, left eye then right eye.
// CSV: header `eye,index,azimuth_deg,elevation_deg,r,g,b` (eye 0 = left, 1 = right,
// colours in [0, 1]). NPY: float64 array of shape (N, 7) with the same columns.
std::string agent_csv(const CompoundEye& eye, const std::vector<Rgb>& colours);
std::string agent_npy(const CompoundEye& eye, const std::vector<Rgb>& colours);

}  // namespace beeview::render
