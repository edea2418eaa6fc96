// An analytic skydome: a 360° panorama in cylindrical projection on a vertical
// cylinder around a centre, with a sky above it. Evaluated only for rays that
// miss the scene geometry (no triangles, no BVH cost), by intersecting the ray
// with the cylinder, so parallax is physical: walking towards one side of the
// cylinder makes the features there appear larger.
//
// Frame: scene coordinates (metres). `up` and `north` are unit scene vectors
// (from the georeference); headings are degrees clockwise from north.
// Panorama: column 0 is at `heading0_deg`, columns advance clockwise (to the
// east) over the full 360°, row 0 is the top (height top_m above the centre),
// the last row the bottom (bottom_m, negative = below the centre).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>

#include "beeview/render/texture.h"

namespace beeview::render {

struct SkyColours {
  Rgb horizon{0.80f, 0.86f, 0.95f};  // colour of the sky at the horizon
  Rgb zenith{0.35f, 0.55f, 0.90f};   // straight up; linear blend in sin(elevation)
  Rgb ground{0.30f, 0.33f, 0.22f};   // rays below the panorama's bottom edge
};

class Skydome {
 public:
  // radius_m > 0; top_m > bottom_m; panorama at least 2 x 2. `sky_image`
  // (optional) is an equirectangular image of the whole sky (row 0 = zenith,
  // column 0 = heading0_deg) used above the cylinder instead of the gradient.
  // Throws InputError for invalid values.
  Skydome(Texture panorama, const Eigen::Vector3d& centre_m, double radius_m, double bottom_m, double top_m,
          double heading0_deg, const Eigen::Vector3d& up, const Eigen::Vector3d& north, SkyColours sky = {},
          std::optional<Texture> sky_image = std::nullopt);

  // A sky without a wall: rays above the horizon of `up` see `sky_image`
  // (equirectangular, row 0 = zenith, column 0 = north, as above), the others
  // `below_horizon`. (The wall is put far below any viewer, where no ray
  // reaches it, so the renderer's skydome paths serve it unchanged.)
  static Skydome sky_only(Texture sky_image, Rgb below_horizon, const Eigen::Vector3d& up,
                          const Eigen::Vector3d& north);

  // Colour seen along `direction` (scene frame, any length > 0) from `origin_m`.
  Rgb colour(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction) const;

  // Fast path for the renderer: origin relative to the centre (float, scene
  // axes) and a direction; same result as colour().
  Rgb colour_from(const float o_rel[3], float dx, float dy, float dz) const;

  // The fast packet form: the parameters for one ray origin (relative to the
  // centre, scene axes) are made once (packet_params), then shade16 adds, for
  // the 16 lanes with w > 0, w x the colour seen (wall, sky or ground) to
  // acc_r/g/b. Vectorised (AVX-512 / AVX2 where the CPU has them); same
  // colours as colour_from() to float rounding.
  struct PacketParams {
    alignas(16) float data[32];
  };
  // lod > 0: the wall is read with a filtered (trilinear, mip-mapped) lookup
  // 2^lod panorama texels wide. Returns the mask of lanes that saw the wall
  // (bits 0-15) and of those that saw the ground below it (bits 16-31).
  PacketParams packet_params(const float o_rel[3]) const;
  // The wall's mip levels for a lookup lod (as shade16 reads them): level0
  // weighted 1 - fraction, level1 weighted fraction (lod <= 0: level 0 alone).
  void wall_levels(float lod, int& level0, int& level1, float& fraction) const;
  bool has_sky_image() const { return sky_image_.has_value(); }
  unsigned shade16(const PacketParams& params, const float* dx, const float* dy, const float* dz, const float* w,
                   float* acc_r, float* acc_g, float* acc_b, float lod = 0) const;

  const Eigen::Vector3d& centre() const { return centre_; }
  double radius_m() const { return radius_; }
  double bottom_m() const { return bottom_; }
  double top_m() const { return top_; }
  double heading0_deg() const { return heading0_; }
  const Texture& panorama() const { return panorama_; }

 private:
  Rgb sky(float dot_up, float dot_north, float dot_east) const;
  Texture panorama_;
  Eigen::Vector3d centre_;
  double radius_, bottom_, top_, heading0_;
  float up_[3], north_[3], east_[3];
  SkyColours sky_;
  std::optional<Texture> sky_image_;
};

// Loads a skydome sidecar JSON: {"panorama": "file (relative to the JSON)",
// "centre_m": [x, y, z], "radius_m": R, "bottom_m": b, "top_m": t,
// "heading_deg": column-0 heading, "sky_image": "optional equirectangular
// sky"}. up / north: scene vectors (from the georeference). Errors name the
// file and field.
Skydome load_skydome(const std::string& path, const Eigen::Vector3d& up, const Eigen::Vector3d& north);

}  // namespace beeview::render
