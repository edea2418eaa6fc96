#include "beeview/spectral/receptors.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "beeview/core/input_error.h"

namespace beeview::spectral {

double govardovskii_a1_raw(double lambda_nm, double lambda_max_nm) {
  // Govardovskii et al. (2000), A1 pigments. Alpha band, eq. 1 with x = lambda_max / lambda:
  //   S = 1 / (exp(A (a - x)) + exp(B (b - x)) + exp(C (c - x)) + D),
  //   A = 69.7, a = 0.8795 + 0.0459 exp(-(lambda_max - 300)^2 / 11940) (eq. 2),
  //   B = 28, b = 0.922, C = -14.9, c = 1.104, D = 0.674.
  // Beta band, eq. 4: A_b exp(-((lambda - lambda_mb) / b_b)^2), A_b = 0.26,
  //   lambda_mb = 189 + 0.315 lambda_max, b_b = -40.5 + 0.195 lambda_max (> 8 nm for lambda_max >= 250).
  const double x = lambda_max_nm / lambda_nm;
  const double d = lambda_max_nm - 300.0;
  const double a = 0.8795 + 0.0459 * std::exp(-d * d / 11940.0);
  const double alpha =
      1.0 / (std::exp(69.7 * (a - x)) + std::exp(28.0 * (0.922 - x)) + std::exp(-14.9 * (1.104 - x)) + 0.674);
  const double lmb = 189.0 + 0.315 * lambda_max_nm, bb = -40.5 + 0.195 * lambda_max_nm;
  const double z = (lambda_nm - lmb) / bb;
  return alpha + 0.26 * std::exp(-z * z);
}

Spectrum govardovskii_a1(double lambda_max_nm) {
  if (!(lambda_max_nm >= 300 && lambda_max_nm <= 700))
    throw std::invalid_argument("govardovskii_a1: lambda_max must be in [300, 700] nm");
  Spectrum s = Spectrum::from_function([&](double l) { return govardovskii_a1_raw(l, lambda_max_nm); });
  return s * (1.0 / s.max());  // max > 0: the alpha band is positive everywhere
}

std::vector<Receptor> make_receptors(const std::vector<ReceptorSpec>& specs, const std::string& label) {
  std::vector<Receptor> out;
  for (const auto& spec : specs) {
    Receptor r;
    r.name = spec.name;
    if (spec.table_csv) {
      const std::string& path = *spec.table_csv;
      r.sensitivity = load_spectrum_csv(path, "sensitivity", ValueLimits{0.0, std::nullopt});
      const double m = r.sensitivity.max();
      if (!(m > 0)) throw InputError(path, 0, "sensitivity", "is zero at every wavelength in 300-700 nm");
      r.sensitivity = r.sensitivity * (1.0 / m);
    } else if (spec.lambda_max_nm) {
      if (!(*spec.lambda_max_nm >= 300 && *spec.lambda_max_nm <= 700))
        throw InputError(label, 0, spec.field + ".lambda_max_nm", "must be in [300, 700] nm (the grid)");
      r.sensitivity = govardovskii_a1(*spec.lambda_max_nm);
      r.lambda_max_nm = spec.lambda_max_nm;
    } else {
      throw InputError(label, 0, spec.field, "needs lambda_max_nm (template) or sensitivity (a CSV table)");
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<double> quantum_catches(const std::vector<Receptor>& receptors, const Spectrum& reflectance,
                                    const Spectrum& illuminant) {
  std::vector<double> q;
  q.reserve(receptors.size());
  for (const auto& r : receptors) q.push_back(sum_product(reflectance, r.sensitivity, illuminant));
  return q;
}

std::vector<int> hexagon_order(const std::vector<Receptor>& receptors) {
  std::vector<int> idx(receptors.size());
  std::iota(idx.begin(), idx.end(), 0);
  auto peak = [&](int i) {
    const auto& r = receptors[static_cast<std::size_t>(i)];
    return r.lambda_max_nm ? *r.lambda_max_nm : static_cast<double>(r.sensitivity.argmax_nm());
  };
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return peak(a) < peak(b); });
  return idx;
}

double excitation(double q) {
  if (!std::isfinite(q) || q < 0) throw std::invalid_argument("excitation: q must be finite and >= 0");
  return q / (q + 1.0);
}

ColourSignals colour_signals(const std::vector<double>& Q, const std::vector<double>& Q_adapt,
                             const std::vector<int>& order) {
  if (Q.size() != Q_adapt.size()) throw std::invalid_argument("colour_signals: Q and Q_adapt differ in size");
  ColourSignals s;
  for (std::size_t i = 0; i < Q.size(); ++i) {
    if (!(Q_adapt[i] > 0) || !std::isfinite(Q_adapt[i]))
      throw std::invalid_argument("colour_signals: an adapting catch is not > 0");
    s.q.push_back(Q[i] / Q_adapt[i]);
    s.e.push_back(excitation(s.q.back()));
  }
  if (Q.size() == 3 && order.size() == 3) {
    const double e_uv = s.e[order[0]], e_b = s.e[order[1]], e_g = s.e[order[2]];
    s.hex_x = std::sqrt(3.0) / 2.0 * (e_g - e_uv);
    s.hex_y = e_b - 0.5 * (e_uv + e_g);
  }
  return s;
}

}  // namespace beeview::spectral
