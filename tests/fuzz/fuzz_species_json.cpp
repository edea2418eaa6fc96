// libFuzzer harness: species JSON, eye::parse_species_json, then the zone
// routine on every species that parses.
#include <cmath>
#include <optional>

#include "beeview/eyemodel/species.h"
#include "beeview/eyemodel/zone_routine.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace beeview;
  std::optional<eye::Species> parsed;
  try {
    parsed = eye::parse_species_json(fuzz::as_text(data, size), "fuzz.json");
  } catch (const InputError& e) {
    fuzz::require_labelled(e, "fuzz.json");
    return 0;
  }
  const eye::Species& s = *parsed;
  fuzz::require_finite(s.acceptance_deg, "acceptance_deg");
  fuzz::require_finite(s.pole_guard_deg, "pole_guard_deg");
  if (!(s.acceptance_deg > 0 && s.acceptance_deg < 180)) std::abort();
  for (const auto* t : {&s.lateral, &s.frontal})
    for (const auto& p : t->points) {
      fuzz::require_finite(p.elevation_deg, "border elevation");
      fuzz::require_finite(p.azimuth_deg, "border azimuth");
    }
  // A valid species lays out an eye (or says why not) with every point finite,
  // inside the frame and the pole guard. Capped to keep one input fast.
  eye::ZoneRoutineOptions opt = eye::clean_profile();
  opt.max_ommatidia = 50'000;
  const auto method = size % 2 ? eye::BorderMethod::Linear : eye::BorderMethod::FritschCarlson;
  try {
    for (const eye::Ommatidium& o : eye::generate_eye(s, method, opt).ommatidia) {
      fuzz::require_finite(o.azimuth_deg, "ommatidium azimuth");
      fuzz::require_finite(o.elevation_deg, "ommatidium elevation");
      if (!(o.azimuth_deg > -90 && o.azimuth_deg < 270)) std::abort();
      if (std::abs(o.elevation_deg) > s.pole_guard_deg) std::abort();
    }
  } catch (const InputError& e) {
    if (e.reason().empty()) std::abort();
  }
  return 0;
}
