#include "beeview/eyemodel/eye_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "beeview/core/angles.h"
#include "beeview/core/input_error.h"

namespace beeview::eye {
namespace {
const char* const kFields[8] = {"position_x", "position_y", "position_z", "axis_x",
                                "axis_y",     "axis_z",     "acceptance_rad", "focal_offset"};
}  // namespace

std::vector<EyeFileOmmatidium> parse_eye_file(const std::string& text, const std::string& label) {
  std::vector<EyeFileOmmatidium> out;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ls(line);
    std::vector<std::string> tokens;
    for (std::string t; ls >> t;) tokens.push_back(t);
    if (tokens.size() != 8)
      throw InputError(label, n, "", "expected 8 numbers (position xyz, axis xyz, acceptance, focal offset), got " +
                                         std::to_string(tokens.size()));
    double v[8];
    for (int i = 0; i < 8; ++i) v[i] = parse_number(tokens[i], label, n, kFields[i]);
    // Scaled by the largest component first: squares of 1e200 overflow to inf.
    const double big = std::max({std::fabs(v[3]), std::fabs(v[4]), std::fabs(v[5])});
    const double len = big > 0 ? big * std::sqrt((v[3] / big) * (v[3] / big) + (v[4] / big) * (v[4] / big) +
                                                 (v[5] / big) * (v[5] / big))
                               : 0.0;
    if (!(len > 1e-9)) throw InputError(label, n, "axis", "zero-length axis direction");
    if (!(v[6] > 0 && v[6] < kPi)) throw InputError(label, n, "acceptance_rad", "must be in (0, pi) radians");
    if (v[7] < 0) throw InputError(label, n, "focal_offset", "must be >= 0");
    out.push_back({{v[0], v[1], v[2]}, {v[3] / len, v[4] / len, v[5] / len}, v[6], v[7], n});
  }
  if (out.empty()) throw InputError(label, 0, "", "no ommatidia in file");
  return out;
}

std::vector<EyeFileOmmatidium> load_eye_file(const std::string& path) {
  return parse_eye_file(read_text_file(path), path);
}

std::string format_eye_file(const std::vector<EyeFileOmmatidium>& ommatidia) {
  std::string out;
  char buf[512];
  for (const auto& o : ommatidia) {
    auto z = [](double v) { return v == 0 ? 0.0 : v; };  // never print "-0"
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", z(o.position_mm[0]),
                  z(o.position_mm[1]), z(o.position_mm[2]), z(o.direction[0]), z(o.direction[1]), z(o.direction[2]),
                  o.acceptance_rad, o.focal_offset_mm);
    out += buf;
  }
  return out;
}

std::vector<EyeFileOmmatidium> eye_file_from_directions(const std::vector<Direction>& right, double acceptance_deg,
                                                        double radius_mm, double focal_offset_mm,
                                                        double separation_mm) {
  if (!std::isfinite(acceptance_deg) || !(acceptance_deg > 0) || !(acceptance_deg < 180))
    throw InputError("", 0, "acceptance_deg", "must be in (0, 180) degrees");
  if (!std::isfinite(radius_mm) || !(radius_mm > 0)) throw InputError("", 0, "eye_radius_mm", "must be positive");
  if (!std::isfinite(focal_offset_mm) || focal_offset_mm < 0)
    throw InputError("", 0, "focal_offset_mm", "must be >= 0");
  if (!std::isfinite(separation_mm) || separation_mm < 0)
    throw InputError("", 0, "eye_separation_mm", "must be >= 0");
  std::vector<EyeFileOmmatidium> out;
  for (int side = 0; side < 2; ++side) {  // left eye first, then right (as beeview orders eyes)
    const double sign = side == 0 ? -1 : 1;
    for (const auto& d : right) {
      const double a = sign * d.azimuth_deg * kPi / 180, e = d.elevation_deg * kPi / 180;
      const std::array<double, 3> dir = {std::cos(e) * std::sin(a), std::sin(e), -std::cos(e) * std::cos(a)};
      out.push_back({{sign * separation_mm / 2 + radius_mm * dir[0], radius_mm * dir[1], radius_mm * dir[2]},
                     dir,
                     acceptance_deg * kPi / 180,
                     focal_offset_mm});
    }
  }
  return out;
}

}  // namespace beeview::eye
