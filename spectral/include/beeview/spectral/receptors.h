// beeview spectral: photoreceptor sensitivities and what they catch
// (docs/receptors.md).
//
// * The visual-pigment template of Govardovskii et al. (2000) ("In search of
//   the visual pigment template", Vis. Neurosci. 17:509-528), A1 pigments:
//   the alpha band (their eq. 1, with the lambda_max-dependent a of eq. 2)
//   plus the beta band (eq. 4), normalised to a maximum of 1 on the grid.
// * Quantum catches Q_i = sum R(l) S_i(l) I(l) (1 nm sums), von Kries
//   adaptation q_i = Q_i / Q_i,adapt, receptor excitation E = q / (q + 1)
//   (Naka-Rushton with the adapting catch as half-saturation: Chittka 1992)
//   and Chittka's colour hexagon (Chittka L (1992) The colour hexagon: a
//   chromaticity diagram based on photoreceptor excitations as a generalized
//   representation of colour opponency. J. Comp. Physiol. A 170:533-543).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "beeview/spectral/spectrum.h"

namespace beeview::spectral {

// The raw A1 template (alpha + beta band, not normalised) at lambda_nm > 0
// for a pigment with peak lambda_max_nm > 208 nm (where the beta band's
// width is positive; callers keep to [300, 700]). Its value at lambda_max is
// not 1 (about 1.0012 at 436 nm).
double govardovskii_a1_raw(double lambda_nm, double lambda_max_nm);

// The A1 template on the 1 nm grid, divided by its largest grid value: its
// maximum is 1, at lambda_max (to the nearest nanometre) for lambda_max >=
// 390 nm; below, the beta band moves it down (342 nm for 344 nm;
// docs/receptors.md). lambda_max_nm in [300, 700] (std::invalid_argument
// otherwise: callers validate).
Spectrum govardovskii_a1(double lambda_max_nm);

// One photoreceptor class.
struct Receptor {
  std::string name;                     // e.g. "uv", "blue", "green": column names in outputs
  Spectrum sensitivity;                 // relative, maximum 1
  std::optional<double> lambda_max_nm;  // given for template receptors
};

// How a species file describes a receptor: by lambda_max (template) or by a
// measured table.
struct ReceptorSpec {
  std::string name;
  std::optional<double> lambda_max_nm;    // [300, 700]; with the template
  std::optional<std::string> table_csv;   // `wavelength_nm,sensitivity` (the species reader resolves it against its file's folder)
  std::string field;                      // where it was declared ("receptors[1]"), for errors
};

// The receptors of specs: templates built, tables read (normalised to a
// maximum of 1). Throws InputError naming the table file and line, or
// `label` and the spec's field.
std::vector<Receptor> make_receptors(const std::vector<ReceptorSpec>& specs, const std::string& label);

// Q_i = sum R S_i I for each receptor (R: reflectance, I: illuminant).
std::vector<double> quantum_catches(const std::vector<Receptor>& receptors, const Spectrum& reflectance,
                                    const Spectrum& illuminant);

// Von Kries-adapted catches, excitations and (for three receptors) the
// colour hexagon of one stimulus.
struct ColourSignals {
  std::vector<double> q;  // Q_i / Q_i,adapt
  std::vector<double> e;  // q / (q + 1), in [0, 1)
  // Chittka's hexagon from the receptors in order of lambda_max (shortest =
  // "UV", middle = "blue", longest = "green"): x = (sqrt 3 / 2)(E_g - E_uv),
  // y = E_b - (E_uv + E_g) / 2. Only for three receptors.
  std::optional<double> hex_x, hex_y;
};

// The receptor order the hexagon uses: indices of receptors sorted by
// lambda_max (by the sensitivity's peak for table receptors).
std::vector<int> hexagon_order(const std::vector<Receptor>& receptors);

// Excitation q / (q + 1) for q >= 0 (0 for q = 0; q must be finite).
double excitation(double q);

// Signals of catches Q given the adapting catches Q_adapt (each > 0).
// `order` is hexagon_order(receptors) (ignored unless there are 3).
ColourSignals colour_signals(const std::vector<double>& Q, const std::vector<double>& Q_adapt,
                             const std::vector<int>& order);

}  // namespace beeview::spectral
