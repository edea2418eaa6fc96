// libFuzzer harness: micro-CT .eye files, eye::parse_eye_file.
#include <cmath>

#include "beeview/eyemodel/eye_file.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace beeview;
  try {
    for (const eye::EyeFileOmmatidium& o : eye::parse_eye_file(fuzz::as_text(data, size), "fuzz.eye")) {
      for (double v : o.position_mm) fuzz::require_finite(v, "position");
      double n2 = 0;
      for (double v : o.direction) {
        fuzz::require_finite(v, "direction");
        n2 += v * v;
      }
      if (std::abs(n2 - 1) > 1e-9) std::abort();  // normalised on read
      if (!(o.acceptance_rad > 0 && o.acceptance_rad < M_PI)) std::abort();
      if (!(o.focal_offset_mm >= 0) || !std::isfinite(o.focal_offset_mm)) std::abort();
    }
  } catch (const InputError& e) {
    fuzz::require_labelled(e, "fuzz.eye");
  }
  return 0;
}
