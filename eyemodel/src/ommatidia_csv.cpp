#include "beeview/eyemodel/ommatidia_csv.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "beeview/core/input_error.h"

namespace beeview::eye {

std::string format_ommatidia_csv(const std::vector<Ommatidium>& ommatidia) {
  std::string out;
  out.reserve(ommatidia.size() * 40);
  char buf[64];
  for (const auto& o : ommatidia) {
    // +0.0 for -0.0 so that the file never shows "-0".
    const double a = o.azimuth_deg == 0 ? 0.0 : o.azimuth_deg;
    const double e = o.elevation_deg == 0 ? 0.0 : o.elevation_deg;
    std::snprintf(buf, sizeof buf, "%.17g,%.17g\n", a, e);
    out += buf;
  }
  return out;
}

namespace {
double parse_value(const std::string& cell, const std::string& label, int line, const char* field, double lo,
                   double hi) {
  const double x = parse_number(cell, label, line, field);
  if (x < lo || x > hi) {
    std::ostringstream s;
    // The value as written (a rounded x could read as in range: 90.000001 -> "90").
    const auto b = cell.find_first_not_of(" \t"), e = cell.find_last_not_of(" \t");
    s << "out of range [" << lo << ", " << hi << "]: " << cell.substr(b, e - b + 1);
    throw InputError(label, line, field, s.str());
  }
  return x;
}
}  // namespace

std::vector<Direction> parse_ommatidia_csv(const std::string& text, const std::string& label) {
  std::vector<Direction> out;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto comma = line.find(',');
    if (comma == std::string::npos)
      throw InputError(label, n, "", "expected 'azimuth,elevation', got '" + line + "'");
    if (line.find(',', comma + 1) != std::string::npos)
      throw InputError(label, n, "", "expected 2 values 'azimuth,elevation', got more");
    Direction d;
    d.azimuth_deg = parse_value(line.substr(0, comma), label, n, "azimuth", -180, 360);
    d.elevation_deg = parse_value(line.substr(comma + 1), label, n, "elevation", -90, 90);
    out.push_back(d);
  }
  if (out.empty()) throw InputError(label, 0, "", "no ommatidia in file");
  return out;
}

std::vector<Direction> load_ommatidia_csv(const std::string& path) {
  return parse_ommatidia_csv(read_text_file(path), path);
}

}  // namespace beeview::eye
