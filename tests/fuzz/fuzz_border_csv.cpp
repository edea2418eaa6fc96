// libFuzzer harness: border table CSV (Seidl's layout), eye::parse_border_csv.
#include "beeview/eyemodel/species.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace beeview;
  try {
    const eye::BorderTables t = eye::parse_border_csv(fuzz::as_text(data, size), "fuzz.csv");
    for (const auto* table : {&t.lateral, &t.frontal}) {
      if (table->points.size() < 2) std::abort();
      for (std::size_t i = 0; i < table->points.size(); ++i) {
        const auto& p = table->points[i];
        fuzz::require_finite(p.elevation_deg, "elevation");
        fuzz::require_finite(p.azimuth_deg, "azimuth");
        if (p.elevation_deg < -90 || p.elevation_deg > 90) std::abort();
        if (i > 0 && !(table->points[i - 1].elevation_deg < p.elevation_deg)) std::abort();
      }
    }
  } catch (const InputError& e) {
    fuzz::require_labelled(e, "fuzz.csv");
  }
  return 0;
}
