// libFuzzer harness: ommatidia CSV (azimuth, elevation per row), eye::parse_ommatidia_csv.
#include "beeview/eyemodel/ommatidia_csv.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace beeview;
  try {
    for (const eye::Direction& d : eye::parse_ommatidia_csv(fuzz::as_text(data, size), "fuzz.csv")) {
      fuzz::require_finite(d.azimuth_deg, "azimuth");
      fuzz::require_finite(d.elevation_deg, "elevation");
      if (d.elevation_deg < -90 || d.elevation_deg > 90) std::abort();
    }
  } catch (const InputError& e) {
    fuzz::require_labelled(e, "fuzz.csv");
  }
  return 0;
}
