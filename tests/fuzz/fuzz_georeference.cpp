// libFuzzer harness: georeference sidecar JSON, geo::GeoReference::parse_json.
// A georeference that parses must convert its own origin both ways.
#include "beeview/geo/georeference.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace beeview;
  try {
    const geo::GeoReference g = geo::GeoReference::parse_json(fuzz::as_text(data, size), "fuzz.json");
    const geo::LatLonHeight o = g.origin();
    fuzz::require_finite(o.lat_deg, "origin latitude");
    fuzz::require_finite(o.lon_deg, "origin longitude");
    fuzz::require_finite(o.height_m, "origin height");
    const Eigen::Vector3d at_origin = g.scene_from_lla(o);
    if (!(at_origin.norm() < 1e-3)) std::abort();  // the origin is the scene's (0, 0, 0)
    for (int i = 0; i < 3; ++i) fuzz::require_finite(g.up()[i], "up");
    if (g.radar()) {
      const Eigen::Vector3d r = g.scene_from_radar(10, 20, 3);
      for (int i = 0; i < 3; ++i) fuzz::require_finite(r[i], "radar position");
    }
    (void)g.to_json();
  } catch (const InputError& e) {
    fuzz::require_labelled(e, "fuzz.json");
  }
  return 0;
}
