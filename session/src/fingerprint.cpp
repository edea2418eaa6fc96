#include "beeview/session/fingerprint.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "beeview/core/angles.h"
#include "beeview/session/pose.h"

namespace beeview::session {

std::string fnv1a64_hex(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string eye_checksum(const render::CompoundEye& eye) {
  std::string bytes;
  for (int side = 0; side < 2; ++side) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "offset %.17g %.17g %.17g\n", eye.offset_m(side).x(), eye.offset_m(side).y(),
                  eye.offset_m(side).z());
    bytes += buf;
    for (const auto& om : eye.ommatidia(side)) {
      std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g %.17g %.17g\n", om.azimuth_deg, om.elevation_deg,
                    om.acceptance_deg, om.origin_m.x(), om.origin_m.y(), om.origin_m.z());
      bytes += buf;
    }
  }
  return fnv1a64_hex(bytes);
}

// A changed panorama, sky image or gradient changes the sampled colours;
// comparing whole textures would need the file names, which the skydome does
// not keep.
std::string skydome_checksum(const render::Skydome& sky, const Eigen::Vector3d& up) {
  std::string bytes;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", sky.centre().x(), sky.centre().y(),
                sky.centre().z(), sky.radius_m(), sky.bottom_m(), sky.top_m(), sky.heading0_deg());
  bytes += buf;
  const Eigen::Vector3d a = up.unitOrthogonal(), b = up.cross(a);
  for (int i = 0; i < 13; ++i)
    for (int k = 0; k < 7; ++k) {
      const double az = 2 * kPi * i / 13, el = kPi * (k - 3) / 8;
      const Eigen::Vector3d d = std::cos(el) * (std::cos(az) * a + std::sin(az) * b) + std::sin(el) * up;
      const render::Rgb c = sky.colour(sky.centre(), d);
      std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n", c.r, c.g, c.b);
      bytes += buf;
    }
  return fnv1a64_hex(bytes);
}

std::string describe_setup(const ViewOptions& o, const LoadedScene& scene, const render::Pose& pose,
                           const render::CompoundEye& eye, bool textures, bool effects) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int side = 0; side < 2; ++side)
    for (const auto& om : eye.ommatidia(side)) lo = std::min(lo, om.acceptance_deg), hi = std::max(hi, om.acceptance_deg);
  // Rounded to the printed digits, so that -0.00001 prints as 0.0000.
  const auto r4 = [](const Eigen::Vector3d& v) -> Eigen::Vector3d {
    Eigen::Vector3d r = (v * 1e4).array().round() / 1e4;
    return r + Eigen::Vector3d::Zero();  // + 0: no -0
  };
  const Eigen::Vector3d f = r4(pose.forward()), u = r4(pose.up());
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "; forward %.4f,%.4f,%.4f, up %.4f,%.4f,%.4f; eye %zu ommatidia, acceptance %.4g..%.4g deg, checksum %.8s",
                f.x(), f.y(), f.z(), u.x(), u.y(), u.z(), eye.size(), lo, hi, eye_checksum(eye).c_str());
  std::string line = describe_pose(o, pose, scene.georef.get()) + buf;
  if (textures) line += "; " + render::to_string(scene.scene->filter()) + " textures";
  if (effects) line += "; effects: " + render::describe(scene.effects);
  // The skydome loaded (--skydome, the scene's sidecar; none with --no-skydome).
  line += scene.skydome ? "; skydome checksum " + skydome_checksum(*scene.skydome, scene_up(scene.georef.get())).substr(0, 8)
                        : "; no skydome";
  return line;
}

}  // namespace beeview::session
