// Flight tracks: parsing track CSV files (radar, WGS84, UTM or scene
// coordinates) and turning the fixes into a smooth camera path.
//
// Path model (docs/flights.md): each scene coordinate is a C1 monotone cubic
// Hermite spline in time through the fixes (Fritsch–Carlson, the border
// interpolation of the eye model, with zero slopes at local extrema so that
// the path never overshoots a fix where the bee turns back), so a gap (no fix for several radar
// intervals) is bridged by a curve that keeps the flight's direction at both
// ends, and a bee that stops is not made to overshoot and fly back. The
// heading is the direction of the path's velocity, smoothed by a centred
// moving average of unit vectors over `heading_window_s`; below 0.05 m/s it
// is undefined and the last heading is kept. The thesis filled gaps
// linearly, which makes the heading jump at both ends of a gap.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "beeview/core/monotone_cubic.h"
#include "beeview/geo/georeference.h"

namespace beeview::geo {

enum class TrackFormat {
  Radar,  // time_s, x_m, y_m [, h_m]: metres east / north (/ up) of the radar
  Lla,    // time_s, lat, lon [, h]: degrees, ellipsoidal height in metres
  Utm,    // time_s, zone, easting_m, northing_m [, h]: zone like "32n"
  Scene,  // time_s, x_m, y_m, z_m: scene coordinates (metres)
};
std::string to_string(TrackFormat f);
TrackFormat parse_track_format(const std::string& name);  // radar | lla | utm | scene
// The track formats' names, in the order radar, lla, utm, scene.
std::vector<std::string> track_format_names();

struct TrackFix {
  double time_s;
  Eigen::Vector3d scene_m;  // scene position; the up component is only meaningful if has_height
  bool has_height;
  int line;                 // 1-based line in the file
};

// Parses a track CSV (header line required, one fix per line). Checks every
// value (finite, lat/lon range, strictly increasing time) and throws
// InputError naming file, line and column. georef is needed for radar, lla and utm.
std::vector<TrackFix> parse_track_csv(const std::string& text, const std::string& label, TrackFormat format,
                                      const GeoReference* georef);
std::vector<TrackFix> load_track_csv(const std::string& path, TrackFormat format, const GeoReference* georef);

// A camera pose along the track: horizontal position (scene metres; the up
// component is the fix height where the track has heights) and the heading.
struct PathPoint {
  double time_s;
  Eigen::Vector3d scene_m;
  double heading_deg;  // clockwise from north
  bool has_height;
};

class FlightPath {
 public:
  // At least one fix. `up` / `north`: scene unit vectors (from the georeference).
  FlightPath(std::vector<TrackFix> fixes, const Eigen::Vector3d& up, const Eigen::Vector3d& north,
             double heading_window_s = 0.5);
  double start_s() const { return fixes_.front().time_s; }
  double end_s() const { return fixes_.back().time_s; }
  // Position and velocity (m/s) at time t (clamped to the track's span).
  Eigen::Vector3d position(double t) const;
  Eigen::Vector3d velocity(double t) const;
  // The poses at increasing times: where the heading is undefined (standing
  // still, vertical flight) the last defined heading is kept, and before the
  // first defined one that one is used (north if there never is one).
  std::vector<PathPoint> poses(const std::vector<double>& times) const;
  PathPoint at(double t) const { return poses({t}).front(); }
  // Frame times: start + k / fps for k = 0 .. round(duration * fps) - 1 (at
  // least one). Throws InputError for more than 10 million frames.
  std::vector<double> frame_times(double fps) const;

 private:
  double raw_heading(double t, bool& defined) const;
  std::vector<TrackFix> fixes_;
  std::vector<MonotoneCubic> axis_;  // x, y, z over time (empty for one fix)
  Eigen::Vector3d up_, north_, east_;
  double window_s_;
};

// Heading changes (degrees, absolute, wrapped to [0, 180]) between consecutive frames.
std::vector<double> heading_steps_deg(const std::vector<PathPoint>& frames);

}  // namespace beeview::geo
