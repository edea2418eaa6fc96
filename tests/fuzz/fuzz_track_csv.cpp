// libFuzzer harness: flight track CSV in all four formats, geo::parse_track_csv,
// then the flight path through the fixes. The first byte picks the format.
#include <cmath>
#include <optional>

#include "beeview/geo/georeference.h"
#include "beeview/geo/track.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace beeview;
  if (size == 0) return 0;
  static const geo::GeoReference georef(geo::LatLonHeight{50.8153, 8.8782, 200}, geo::GeoReference::default_axes(),
                                        geo::LatLonHeight{50.816, 8.879, 210});
  static const geo::TrackFormat formats[] = {geo::TrackFormat::Radar, geo::TrackFormat::Lla, geo::TrackFormat::Utm,
                                             geo::TrackFormat::Scene};
  const geo::TrackFormat format = formats[data[0] % 4];
  std::optional<std::vector<geo::TrackFix>> fixes;
  try {
    fixes = geo::parse_track_csv(fuzz::as_text(data + 1, size - 1), "fuzz.csv", format, &georef);
  } catch (const InputError& e) {
    fuzz::require_labelled(e, "fuzz.csv");
    return 0;
  }
  for (std::size_t i = 0; i < fixes->size(); ++i) {
    const geo::TrackFix& f = (*fixes)[i];
    fuzz::require_finite(f.time_s, "time");
    for (int k = 0; k < 3; ++k) fuzz::require_finite(f.scene_m[k], "scene position");
    if (i > 0 && !((*fixes)[i - 1].time_s < f.time_s)) std::abort();  // strictly increasing
  }
  if (fixes->empty()) return 0;
  try {
    const geo::FlightPath path(*fixes, georef.up(), georef.direction_from_heading(0));
    const double t0 = path.start_s(), t1 = path.end_s();
    std::vector<double> times;
    for (int k = 0; k <= 16; ++k) times.push_back(t0 + (t1 - t0) * k / 16.0);
    for (const geo::PathPoint& p : path.poses(times)) {
      for (int k = 0; k < 3; ++k) fuzz::require_finite(p.scene_m[k], "path position");
      fuzz::require_finite(p.heading_deg, "path heading");
      if (!(p.heading_deg >= 0 && p.heading_deg < 360)) std::abort();
    }
    if ((t1 - t0) * 25 < 1e5) {
      const std::vector<double> frames = path.frame_times(25);
      if (frames.empty()) std::abort();
      for (double t : frames) fuzz::require_finite(t, "frame time");
    }
  } catch (const InputError& e) {
    if (e.reason().empty()) std::abort();
  }
  return 0;
}
