#include "beeview/spectral/spectrum.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "beeview/core/csv.h"
#include "beeview/core/input_error.h"

namespace beeview::spectral {

Spectrum Spectrum::constant(double value) {
  Spectrum s;
  s.values_.fill(value);
  return s;
}

Spectrum Spectrum::from_function(const std::function<double(double)>& f) {
  Spectrum s;
  for (int i = 0; i < kSamples; ++i) s.values_[i] = f(kMinWavelength_nm + i);
  return s;
}

double Spectrum::at_nm(int lambda_nm) const {
  if (lambda_nm < kMinWavelength_nm || lambda_nm > kMaxWavelength_nm)
    throw std::out_of_range("Spectrum::at_nm: " + std::to_string(lambda_nm) + " nm is outside 300-700 nm");
  return values_[static_cast<std::size_t>(lambda_nm - kMinWavelength_nm)];
}

double Spectrum::max() const { return *std::max_element(values_.begin(), values_.end()); }

int Spectrum::argmax_nm() const {
  return kMinWavelength_nm + static_cast<int>(std::max_element(values_.begin(), values_.end()) - values_.begin());
}

Spectrum Spectrum::operator*(double k) const {
  Spectrum s;
  for (int i = 0; i < kSamples; ++i) s.values_[i] = values_[i] * k;
  return s;
}

Spectrum Spectrum::operator+(const Spectrum& o) const {
  Spectrum s;
  for (int i = 0; i < kSamples; ++i) s.values_[i] = values_[i] + o.values_[i];
  return s;
}

double sum_product(const Spectrum& a, const Spectrum& b) {
  double s = 0;
  for (int i = 0; i < kSamples; ++i) s += a[i] * b[i];
  return s;
}

double sum_product(const Spectrum& a, const Spectrum& b, const Spectrum& c) {
  double s = 0;
  for (int i = 0; i < kSamples; ++i) s += a[i] * b[i] * c[i];
  return s;
}

namespace {

std::string number_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

}  // namespace

Spectrum parse_spectrum_csv(const std::string& text, const std::string& label, const std::string& value_column,
                            const ValueLimits& limits) {
  std::istringstream in(text);
  std::string line;
  int n = 0;
  bool header = false;
  std::vector<double> nm, value;
  while (std::getline(in, line)) {
    ++n;
    const std::string t = trim_blanks(line);
    if (t.empty() || t[0] == '#') continue;
    const auto cells = csv_cells(t);
    if (!header) {
      if (cells.size() != 2 || cells[0] != "wavelength_nm" || cells[1] != value_column)
        throw InputError(label, n, cells.empty() ? "" : cells[0],
                         "expected the header 'wavelength_nm," + value_column + "', got '" + t + "'");
      header = true;
      continue;
    }
    if (cells.size() != 2)
      throw InputError(label, n, "", "expected 2 values (wavelength_nm," + value_column + "), got " +
                                         std::to_string(cells.size()));
    const double w = parse_number(cells[0], label, n, "wavelength_nm");
    const double v = parse_number(cells[1], label, n, value_column);
    if (w <= 0) throw InputError(label, n, "wavelength_nm", "must be > 0 nm, got " + cells[0]);
    if (!nm.empty() && w <= nm.back())
      throw InputError(label, n, "wavelength_nm",
                       "not increasing (" + cells[0] + " after " + number_text(nm.back()) + "): wavelengths must be strictly increasing");
    if (v < limits.min_value)
      throw InputError(label, n, value_column, "must be >= " + number_text(limits.min_value) + ", got " + cells[1]);
    if (limits.max_value && v > *limits.max_value)
      throw InputError(label, n, value_column, "must be <= " + number_text(*limits.max_value) + ", got " + cells[1]);
    nm.push_back(w);
    value.push_back(v);
  }
  if (!header) throw InputError(label, 0, "", "empty: expected the header 'wavelength_nm," + value_column + "' and rows");
  if (nm.empty()) throw InputError(label, 0, "", "no rows after the header");
  if (nm.front() > kMinWavelength_nm || nm.back() < kMaxWavelength_nm)
    throw InputError(label, 0, "wavelength_nm",
                     "the table covers " + number_text(nm.front()) + "-" + number_text(nm.back()) +
                         " nm; it must cover 300-700 nm (beeview does not extrapolate)");
  // Linear interpolation onto the grid.
  Spectrum s;
  std::size_t k = 0;
  for (int i = 0; i < kSamples; ++i) {
    const double w = kMinWavelength_nm + i;
    while (k + 1 < nm.size() && nm[k + 1] < w) ++k;
    if (nm[k] == w) {
      s[i] = value[k];
    } else if (k + 1 < nm.size() && nm[k + 1] == w) {
      s[i] = value[k + 1];
    } else {
      const double f = (w - nm[k]) / (nm[k + 1] - nm[k]);  // nm[k] < w < nm[k+1]: the gap is > 0
      s[i] = value[k] + f * (value[k + 1] - value[k]);
    }
  }
  return s;
}

Spectrum load_spectrum_csv(const std::string& path, const std::string& value_column, const ValueLimits& limits) {
  return parse_spectrum_csv(read_text_file(path), path, value_column, limits);
}

std::string format_spectra_csv(const std::vector<std::string>& names, const std::vector<Spectrum>& spectra) {
  if (names.size() != spectra.size()) throw std::invalid_argument("format_spectra_csv: names and spectra differ in number");
  std::string out = "wavelength_nm";
  for (const auto& nm : names) out += "," + nm;
  out += "\n";
  for (int i = 0; i < kSamples; ++i) {
    out += std::to_string(kMinWavelength_nm + i);
    for (const auto& s : spectra) out += "," + number_text(s[i]);
    out += "\n";
  }
  return out;
}

}  // namespace beeview::spectral
