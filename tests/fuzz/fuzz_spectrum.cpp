// libFuzzer harness: spectrum CSV tables (spectral::parse_spectrum_csv) and
// ISO 8601 times (geo::parse_utc_time) with the sun's position at them. The
// first byte picks the parser.
#include <cmath>

#include "beeview/geo/solar_position.h"
#include "beeview/spectral/spectrum.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace beeview;
  if (size == 0) return 0;
  const std::string text = fuzz::as_text(data + 1, size - 1);
  if (data[0] % 2 == 0) {
    try {
      const spectral::Spectrum s = spectral::parse_spectrum_csv(text, "fuzz.csv", "reflectance", {0.0, 1.0});
      for (int i = 0; i < spectral::kSamples; ++i)
        if (!(s[i] >= 0 && s[i] <= 1)) std::abort();  // interpolated values stay within the table's limits
    } catch (const InputError& e) {
      fuzz::require_labelled(e, "fuzz.csv");
    }
    return 0;
  }
  geo::UtcTime t;
  try {
    t = geo::parse_utc_time(text, "fuzz.csv", 3, "utc");
  } catch (const InputError& e) {
    fuzz::require_labelled(e, "fuzz.csv");
    return 0;
  }
  {
    if (t.month < 1 || t.month > 12 || t.day < 1 || t.day > 31 || t.hour < 0 || t.hour > 23 || t.minute < 0 ||
        t.minute > 59 || !(t.second >= 0 && t.second < 61))
      std::abort();
    const double jd = geo::julian_day(t);
    fuzz::require_finite(jd, "julian day");
    const geo::SolarPosition p = geo::solar_position(jd, 50.8, 8.8, 250);
    fuzz::require_finite(p.zenith_deg, "zenith");
    if (!(p.azimuth_deg >= 0 && p.azimuth_deg < 360) || !(p.zenith_deg >= 0 && p.zenith_deg <= 180)) std::abort();
  }
  return 0;
}
