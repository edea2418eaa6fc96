#include "beeview/geo/track.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "beeview/core/angles.h"
#include "beeview/core/csv.h"
#include "beeview/core/input_error.h"

namespace beeview::geo {

std::string to_string(TrackFormat f) {
  switch (f) {
    case TrackFormat::Radar: return "radar";
    case TrackFormat::Lla: return "lla";
    case TrackFormat::Utm: return "utm";
    case TrackFormat::Scene: return "scene";
  }
  return "?";
}

namespace {
constexpr std::pair<const char*, TrackFormat> kTrackFormats[] = {
    {"radar", TrackFormat::Radar}, {"lla", TrackFormat::Lla}, {"utm", TrackFormat::Utm}, {"scene", TrackFormat::Scene}};
}  // namespace

std::vector<std::string> track_format_names() {
  std::vector<std::string> names;
  for (const auto& [name, format] : kTrackFormats) names.push_back(name);
  return names;
}

TrackFormat parse_track_format(const std::string& name) {
  for (const auto& [n, format] : kTrackFormats)
    if (name == n) return format;
  throw InputError("", 0, "track-format", "unknown track format '" + name + "' (radar, lla, utm or scene)");
}

std::vector<TrackFix> parse_track_csv(const std::string& text, const std::string& label, TrackFormat format,
                                      const GeoReference* georef) {
  std::vector<std::string> required, optional;
  switch (format) {
    case TrackFormat::Radar: required = {"time_s", "x_m", "y_m"}, optional = {"h_m"}; break;
    case TrackFormat::Lla: required = {"time_s", "lat", "lon"}, optional = {"h"}; break;
    case TrackFormat::Utm: required = {"time_s", "zone", "easting_m", "northing_m"}, optional = {"h"}; break;
    case TrackFormat::Scene: required = {"time_s", "x_m", "y_m", "z_m"}; break;
  }
  if (format != TrackFormat::Scene && !georef)
    throw InputError(label, 0, "", "a " + to_string(format) + " track needs a georeferenced scene (a <scene>.georef.json beside it)");

  std::istringstream in(text);
  std::string line;
  int n = 0;
  std::map<std::string, std::size_t> col;
  std::vector<TrackFix> fixes;
  while (std::getline(in, line)) {
    ++n;
    if (trim_blanks(line).empty() || trim_blanks(line)[0] == '#') continue;
    const auto cells = csv_cells(line);
    if (col.empty()) {  // the header
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const std::string& c = cells[i];
        if (std::find(required.begin(), required.end(), c) == required.end() &&
            std::find(optional.begin(), optional.end(), c) == optional.end()) {
          std::string expected;
          for (const auto& r : required) expected += r + ",";
          for (const auto& o : optional) expected += "[" + o + "],";
          expected.pop_back();
          throw InputError(label, n, c.empty() ? "(empty column name)" : c,
                           "unknown column for a " + to_string(format) + " track (expected " + expected + ")");
        }
        if (col.count(c)) throw InputError(label, n, c, "column appears twice");
        col[c] = i;
      }
      for (const auto& r : required)
        if (!col.count(r)) throw InputError(label, n, r, "missing column");
      continue;
    }
    if (cells.size() != col.size())
      throw InputError(label, n, "", "expected " + std::to_string(col.size()) + " values, got " + std::to_string(cells.size()));
    auto get = [&](const std::string& c) { return parse_number(cells[col.at(c)], label, n, c); };
    TrackFix f{get("time_s"), Eigen::Vector3d::Zero(), false, n};
    try {
      switch (format) {
        case TrackFormat::Radar: {
          f.has_height = col.count("h_m") > 0;
          f.scene_m = georef->scene_from_radar(get("x_m"), get("y_m"), f.has_height ? get("h_m") : 0.0);
          break;
        }
        case TrackFormat::Lla: {
          const double lat = get("lat"), lon = get("lon");
          if (lat < -90 || lat > 90) throw InputError(label, n, "lat", "latitude out of range [-90, 90]");
          if (lon < -180 || lon > 360) throw InputError(label, n, "lon", "longitude out of range [-180, 360]");
          f.has_height = col.count("h") > 0;
          f.scene_m = georef->scene_from_lla({lat, lon, f.has_height ? get("h") : georef->origin().height_m});
          break;
        }
        case TrackFormat::Utm: {
          UtmPosition u{};
          try {
            parse_utm_zone(cells[col.at("zone")], u.zone, u.north);
          } catch (const InputError& e) {
            throw InputError(label, n, "zone", e.reason());
          }
          u.easting_m = get("easting_m");
          u.northing_m = get("northing_m");
          f.has_height = col.count("h") > 0;
          f.scene_m = georef->scene_from_lla(lla_from_utm(u, f.has_height ? get("h") : georef->origin().height_m));
          break;
        }
        case TrackFormat::Scene: {
          f.has_height = true;
          f.scene_m = {get("x_m"), get("y_m"), get("z_m")};
          break;
        }
      }
    } catch (const InputError& e) {
      if (e.line() > 0) throw;
      throw InputError(label, n, e.field(), e.reason());
    }
    if (!fixes.empty() && !(f.time_s > fixes.back().time_s))
      throw InputError(label, n, "time_s", "times must increase strictly (line " + std::to_string(fixes.back().line) +
                                               " has " + std::to_string(fixes.back().time_s) + ")");
    fixes.push_back(f);
  }
  if (col.empty()) throw InputError(label, 0, "", "empty track file (no header line)");
  if (fixes.empty()) throw InputError(label, 0, "", "the track has no fixes");
  return fixes;
}

std::vector<TrackFix> load_track_csv(const std::string& path, TrackFormat format, const GeoReference* georef) {
  return parse_track_csv(read_text_file(path), path, format, georef);
}

FlightPath::FlightPath(std::vector<TrackFix> fixes, const Eigen::Vector3d& up, const Eigen::Vector3d& north,
                       double window_s)
    : fixes_(std::move(fixes)), window_s_(window_s) {
  if (fixes_.empty()) throw InputError("", 0, "track", "the track has no fixes");
  up_ = up.normalized();
  north_ = (north - north.dot(up_) * up_).normalized();
  east_ = north_.cross(up_);
  if (fixes_.size() > 1) {
    std::vector<double> t;
    for (const auto& f : fixes_) t.push_back(f.time_s);
    for (int c = 0; c < 3; ++c) {
      std::vector<double> v;
      for (const auto& f : fixes_) v.push_back(f.scene_m[c]);
      axis_.emplace_back(t, v, MonotoneCubic::Extrema::Flat);
    }
  }
}

Eigen::Vector3d FlightPath::position(double t) const {
  if (axis_.empty()) return fixes_[0].scene_m;
  t = std::clamp(t, start_s(), end_s());
  return {axis_[0].evaluate(t), axis_[1].evaluate(t), axis_[2].evaluate(t)};
}

Eigen::Vector3d FlightPath::velocity(double t) const {
  if (axis_.empty()) return Eigen::Vector3d::Zero();
  t = std::clamp(t, start_s(), end_s());
  return {axis_[0].derivative(t), axis_[1].derivative(t), axis_[2].derivative(t)};
}

double FlightPath::raw_heading(double t, bool& defined) const {
  // Centred moving average of the unit horizontal velocity over the window.
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();  // (east, north)
  const int steps = 10;
  for (int k = -steps; k <= steps; ++k) {
    const Eigen::Vector3d v = velocity(t + window_s_ / 2 * k / steps);
    const Eigen::Vector2d h(v.dot(east_), v.dot(north_));
    if (h.norm() > 0.05) sum += h.normalized();  // slower than 5 cm/s: standing, no heading
  }
  defined = sum.norm() > 1e-6;
  if (!defined) return 0;
  double deg = std::atan2(sum.x(), sum.y()) * 180 / kPi;
  if (deg < 0) deg += 360;
  return deg >= 360 ? 0.0 : deg;  // -1e-15 + 360 rounds to 360
}

std::vector<PathPoint> FlightPath::poses(const std::vector<double>& times) const {
  const bool has_height = std::all_of(fixes_.begin(), fixes_.end(), [](const TrackFix& f) { return f.has_height; });
  std::vector<PathPoint> out;
  std::vector<char> defined(times.size(), 0);
  double last = 0;
  bool any = false;
  for (std::size_t k = 0; k < times.size(); ++k) {
    bool d = false;
    const double h = raw_heading(times[k], d);
    if (d) last = h, any = true;
    defined[k] = d;
    out.push_back({times[k], position(times[k]), d ? h : last, has_height});
  }
  // Frames before the first defined heading take that heading.
  if (any) {
    std::size_t first = 0;
    while (!defined[first]) ++first;
    for (std::size_t k = 0; k < first; ++k) out[k].heading_deg = out[first].heading_deg;
  }
  return out;
}

std::vector<double> FlightPath::frame_times(double fps) const {
  if (!std::isfinite(fps) || !(fps > 0) || fps > 1000) throw InputError("", 0, "fps", "must be in (0, 1000]");
  const double frames = (end_s() - start_s()) * fps;
  if (!std::isfinite(frames) || frames > 1e7) throw InputError("", 0, "fps", "the track would give more than 10 million frames");
  const long n = std::max(1L, std::lround(frames));
  std::vector<double> t(static_cast<std::size_t>(n));
  for (long k = 0; k < n; ++k) t[static_cast<std::size_t>(k)] = start_s() + k / fps;
  return t;
}

std::vector<double> heading_steps_deg(const std::vector<PathPoint>& frames) {
  std::vector<double> out;
  for (std::size_t i = 1; i < frames.size(); ++i)
    out.push_back(std::fabs(std::remainder(frames[i].heading_deg - frames[i - 1].heading_deg, 360.0)));
  return out;
}

}  // namespace beeview::geo
