// beeview spectral: illuminants (relative spectral power, any scale: the
// adapted catches q = Q / Q_adapt do not depend on it).
#pragma once

#include <string>

#include "beeview/spectral/spectrum.h"

namespace beeview::spectral {

// CIE standard illuminant D65 (ISO 11664-2:2007 / CIE S 014-2/E:2006; the
// 5 nm table of CIE 15:2004, Table T.1, normalised to 100 at 560 nm; data/spectra/cie_d65.csv),
// interpolated linearly onto the 1 nm grid, as CIE 15:2004 (7.2.1.1) allows.
const Spectrum& d65();

// The equal-energy illuminant (CIE illuminant E): 1 at every wavelength.
const Spectrum& equal_energy();

// "d65", "equal-energy" or a CSV file `wavelength_nm,power` (power >= 0, not
// all zero). Throws InputError naming the file and line, or OptionError
// naming `option` for an empty name.
Spectrum illuminant_by_name(const std::string& name_or_csv, const std::string& option = "--illuminant");

}  // namespace beeview::spectral
