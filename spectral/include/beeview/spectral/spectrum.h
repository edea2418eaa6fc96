// beeview spectral: spectra on one wavelength grid, 300-700 nm in 1 nm steps
// (the range of bee colour-vision studies, pavo's default; a UV pigment's
// beta band reaches below 300 nm and is cut there, where daylight at the
// ground is nearly nil), and the CSV tables they are read from (docs/receptors.md).
//
// Every spectrum here is a list of 401 values at the integer wavelengths
// 300, 301, ..., 700 nm. Sums over the grid (sum_product) are the 1 nm sums of
// quantum catches (Q = sum R S I; the step of 1 nm is left out, as pavo
// does). Nothing here prints; bad input is an InputError naming the file,
// the line and the column.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace beeview::spectral {

inline constexpr int kMinWavelength_nm = 300;
inline constexpr int kMaxWavelength_nm = 700;
inline constexpr int kSamples = kMaxWavelength_nm - kMinWavelength_nm + 1;  // 401

class Spectrum {
 public:
  // All zero.
  Spectrum() { values_.fill(0.0); }
  // The same value at every wavelength.
  static Spectrum constant(double value);
  // f(lambda_nm) at every grid wavelength.
  static Spectrum from_function(const std::function<double(double)>& f);

  // The value at the grid wavelength lambda_nm in [300, 700] (std::out_of_range otherwise).
  double at_nm(int lambda_nm) const;
  // The value at grid index i in [0, 401): wavelength 300 + i nm.
  double operator[](int i) const { return values_[static_cast<std::size_t>(i)]; }
  double& operator[](int i) { return values_[static_cast<std::size_t>(i)]; }
  const std::array<double, kSamples>& values() const { return values_; }

  // The largest value and the (first) grid wavelength where it is.
  double max() const;
  int argmax_nm() const;

  Spectrum operator*(double k) const;
  Spectrum operator+(const Spectrum& o) const;

 private:
  std::array<double, kSamples> values_;
};

// sum over the grid of a(l) b(l): 1 nm sums.
double sum_product(const Spectrum& a, const Spectrum& b);
// sum over the grid of a(l) b(l) c(l).
double sum_product(const Spectrum& a, const Spectrum& b, const Spectrum& c);

// What a tabulated spectrum may hold: values in [min_value, max_value]
// (max_value empty: no upper bound).
struct ValueLimits {
  double min_value = 0.0;
  std::optional<double> max_value;
};

// A spectrum from a CSV table with the header `wavelength_nm,<column>` (both
// columns required, in that order; '#' lines and blank lines are skipped):
// wavelengths strictly increasing, finite, covering 300-700 nm; values
// finite and within `limits`. Interpolated linearly onto the 1 nm grid
// (a table on the grid is taken as it is). `label` names the text in errors
// (a path); every error names the column, and the line where there is one:
//   reflectance.csv:7: wavelength_nm: not increasing (412 after 415)
//   reflectance.csv:0: wavelength_nm: the table covers 320-700 nm; it must cover 300-700 nm
Spectrum parse_spectrum_csv(const std::string& text, const std::string& label, const std::string& value_column,
                            const ValueLimits& limits);
// Reads the file at `path` and parses it as above (the label is the path).
Spectrum load_spectrum_csv(const std::string& path, const std::string& value_column, const ValueLimits& limits);

// The CSV text of spectra on the grid: `wavelength_nm,<names...>`, one row
// per nanometre, values with 10 significant digits.
std::string format_spectra_csv(const std::vector<std::string>& names, const std::vector<Spectrum>& spectra);

}  // namespace beeview::spectral
