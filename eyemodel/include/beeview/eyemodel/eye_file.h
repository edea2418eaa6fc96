// The `.eye` interchange format (CompoundRay's): one ommatidium per line,
// eight numbers separated by blanks: lens position x y z, axis direction x y z
// (unit, pointing outwards), acceptance angle (radians), focal-point offset
// (distance behind the lens along the axis where the rays start). Lengths in
// millimetres. Both eyes in one file.
//
// beeview writes .eye files in its camera frame: +x right, +y up, -z forward
// (the frame of the ommatidium directions in render/directions.h); the right
// eye has positive x.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "beeview/eyemodel/ommatidia_csv.h"

namespace beeview::eye {

struct EyeFileOmmatidium {
  std::array<double, 3> position_mm;
  std::array<double, 3> direction;  // unit length (normalised on read)
  double acceptance_rad;
  double focal_offset_mm;
  int line = 0;  // 1-based line of the record in its file (0: not read from a file)
};

// Parses a .eye file. Blank lines and '#' comments are skipped. Every line
// needs 8 finite numbers; the axis must not be zero-length (it is then
// normalised); acceptance in (0, pi); focal offset >= 0. Throws InputError
// naming file, line and field.
std::vector<EyeFileOmmatidium> parse_eye_file(const std::string& text, const std::string& label);
std::vector<EyeFileOmmatidium> load_eye_file(const std::string& path);
// One line per ommatidium, 17 significant digits.
std::string format_eye_file(const std::vector<EyeFileOmmatidium>& ommatidia);

// Both eyes of a zone-model eye as .eye records: the right eye's directions
// (azimuth/elevation in degrees, as in the ommatidia CSV) and the left eye's
// mirror images; lens positions on spheres of radius eye_radius_mm around the
// eye centres at (+-eye_separation_mm/2, 0, 0). Throws InputError for
// non-positive radius, negative offset/separation, bad acceptance.
std::vector<EyeFileOmmatidium> eye_file_from_directions(const std::vector<Direction>& right_eye,
                                                        double acceptance_deg, double eye_radius_mm,
                                                        double focal_offset_mm, double eye_separation_mm);

}  // namespace beeview::eye
