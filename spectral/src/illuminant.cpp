#include "beeview/spectral/illuminant.h"

#include "beeview/core/input_error.h"

namespace beeview::spectral {

// Generated from data/spectra/cie_d65.csv (cmake/BeeviewEmbed.cmake).
extern const char* const kD65Csv;

const Spectrum& d65() {
  static const Spectrum s = parse_spectrum_csv(kD65Csv, "<built-in D65: data/spectra/cie_d65.csv>", "power", {});
  return s;
}

const Spectrum& equal_energy() {
  static const Spectrum s = Spectrum::constant(1.0);
  return s;
}

Spectrum illuminant_by_name(const std::string& name_or_csv, const std::string& option) {
  if (name_or_csv.empty()) throw OptionError(option, "is empty: d65, equal-energy or a CSV file (wavelength_nm,power)");
  if (name_or_csv == "d65") return d65();
  if (name_or_csv == "equal-energy") return equal_energy();
  Spectrum s = load_spectrum_csv(name_or_csv, "power", ValueLimits{0.0, std::nullopt});
  if (!(s.max() > 0)) throw InputError(name_or_csv, 0, "power", "is zero at every wavelength in 300-700 nm");
  return s;
}

}  // namespace beeview::spectral
