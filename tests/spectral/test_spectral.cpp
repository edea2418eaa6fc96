// The spectral library: the Govardovskii et al. (2000) template, spectrum
// tables, D65, quantum catches, von Kries adaptation and the colour hexagon.
#include <gtest/gtest.h>

#include <cmath>

#include "beeview/core/input_error.h"
#include "beeview/spectral/illuminant.h"
#include "beeview/spectral/receptors.h"
#include "beeview/spectral/spectrum.h"
#include "test_util.h"

using namespace beeview;
using namespace beeview::spectral;

namespace {

// The A1 template written out a second time, term by term as Govardovskii et
// al. (2000) print it (eqs. 1, 2 and 4), to check the library's against.
double template_by_hand(double l, double lmax) {
  const double x = lmax / l;
  const double a = 0.8795 + 0.0459 * std::exp(-std::pow(lmax - 300.0, 2) / 11940.0);
  const double alpha = 1.0 / (std::exp(69.7 * (a - x)) + std::exp(28.0 * (0.922 - x)) +
                              std::exp(-14.9 * (1.104 - x)) + 0.674);
  const double beta = 0.26 * std::exp(-std::pow((l - (189.0 + 0.315 * lmax)) / (-40.5 + 0.195 * lmax), 2));
  return alpha + beta;
}

std::string table(const std::string& column, const std::string& rows) { return "wavelength_nm," + column + "\n" + rows; }

}  // namespace

TEST(Template, RawValueAtLambdaMaxMatchesTheFormula) {
  // The raw alpha + beta value at lambda_max = 436 nm is not 1: about 1.0012.
  const double raw = govardovskii_a1_raw(436.0, 436.0);
  EXPECT_NEAR(raw, template_by_hand(436.0, 436.0), 1e-6);
  EXPECT_NEAR(raw, 1.0012, 3e-4);
  EXPECT_GT(raw, 1.0005);
  for (double l : {300.0, 350.0, 480.0, 620.0, 700.0})
    EXPECT_NEAR(govardovskii_a1_raw(l, 544.0), template_by_hand(l, 544.0), 1e-12) << l;
}

TEST(Template, NormalisedMaximumIsOneAtLambdaMax) {
  for (double lmax : {436.0, 544.0, 390.0, 480.5, 600.0}) {
    const Spectrum s = govardovskii_a1(lmax);
    EXPECT_DOUBLE_EQ(s.max(), 1.0) << lmax;
    EXPECT_LE(std::abs(s.argmax_nm() - lmax), 0.5) << lmax;
  }
  // The normalisation is by the grid maximum, so the value at 436 nm is exactly 1.
  EXPECT_DOUBLE_EQ(govardovskii_a1(436.0).at_nm(436), 1.0);
  // Half-width of an alpha band: a green receptor is well below 0.5 at 450 nm and 650 nm.
  EXPECT_LT(govardovskii_a1(544.0).at_nm(450), 0.5);
  EXPECT_LT(govardovskii_a1(544.0).at_nm(650), 0.5);
}

TEST(Template, TheBetaBandMovesTheMaximumOfUvPigmentsBelowLambdaMax) {
  // Below about 390 nm the beta band (peak at 189 + 0.315 lambda_max, 297 nm
  // for 344 nm) rises under the alpha band's short-wave flank: the sum peaks
  // 2 nm below lambda_max for the honeybee's UV receptor, 0.25 % above the
  // raw value at lambda_max (docs/receptors.md). The alpha band alone peaks at lambda_max.
  const Spectrum uv = govardovskii_a1(344.0);
  EXPECT_EQ(uv.argmax_nm(), 342);
  EXPECT_DOUBLE_EQ(uv.max(), 1.0);
  EXPECT_NEAR(1.0 / uv.at_nm(344), 1.0025, 2e-4);
  EXPECT_NEAR(govardovskii_a1_raw(342, 344) / govardovskii_a1_raw(344, 344), 1.0 / uv.at_nm(344), 1e-12);
}

TEST(SpectrumCsv, InterpolatesLinearlyOntoTheGrid) {
  const Spectrum s =
      parse_spectrum_csv(table("reflectance", "290,0.0\n500,0.5\n710,1.0\n"), "r.csv", "reflectance", {0.0, 1.0});
  EXPECT_NEAR(s.at_nm(300), 10.0 / 210 * 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(s.at_nm(500), 0.5);
  EXPECT_NEAR(s.at_nm(600), 0.5 + 100.0 / 210 * 0.5, 1e-15);
  EXPECT_NEAR(s.at_nm(700), 0.5 + 200.0 / 210 * 0.5, 1e-15);
}

TEST(SpectrumCsv, BadTablesNameTheFileLineAndColumn) {
  const ValueLimits refl{0.0, 1.0};
  auto err = [&](const std::string& text) {
    try {
      parse_spectrum_csv(text, "r.csv", "reflectance", refl);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(err(table("reflectance", "300,0.1\n310,0.2\n")),
            "r.csv: wavelength_nm: the table covers 300-310 nm; it must cover 300-700 nm (beeview does not extrapolate)");
  EXPECT_EQ(err(table("reflectance", "300,0.1\n500,-0.2\n700,0.3\n")), "r.csv:3: reflectance: must be >= 0, got -0.2");
  EXPECT_EQ(err(table("reflectance", "300,0.1\n500,1.2\n700,0.3\n")), "r.csv:3: reflectance: must be <= 1, got 1.2");
  EXPECT_EQ(err(table("reflectance", "300,0.1\n500,0.2\n450,0.3\n700,0.3\n")),
            "r.csv:4: wavelength_nm: not increasing (450 after 500): wavelengths must be strictly increasing");
  EXPECT_EQ(err(table("reflectance", "300,0.1\n500,0.2\n500,0.3\n700,0.3\n")),
            "r.csv:4: wavelength_nm: not increasing (500 after 500): wavelengths must be strictly increasing");
  EXPECT_EQ(err(table("reflectance", "300,0.1\n500,nan\n700,0.3\n")), "r.csv:3: reflectance: not a finite number: 'nan'");
  EXPECT_EQ(err("nm,reflectance\n300,0\n"),
            "r.csv:1: nm: expected the header 'wavelength_nm,reflectance', got 'nm,reflectance'");
  EXPECT_EQ(err(table("reflectance", "300,0.1,7\n")), "r.csv:2: expected 2 values (wavelength_nm,reflectance), got 3");
  EXPECT_EQ(err(""), "r.csv: empty: expected the header 'wavelength_nm,reflectance' and rows");
  try {
    load_spectrum_csv("/nonexistent/r.csv", "reflectance", refl);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/r.csv");
  }
}

TEST(Illuminant, D65IsTheCieTable) {
  const Spectrum& d = d65();
  EXPECT_DOUBLE_EQ(d.at_nm(560), 100.0);
  EXPECT_DOUBLE_EQ(d.at_nm(300), 0.0341);
  EXPECT_DOUBLE_EQ(d.at_nm(460), 117.812);
  EXPECT_DOUBLE_EQ(d.at_nm(700), 71.6091);
  EXPECT_NEAR(d.at_nm(302), 0.0341 + 0.4 * (1.6643 - 0.0341), 1e-12);  // linear between 300 and 305
  EXPECT_DOUBLE_EQ(equal_energy().at_nm(333), 1.0);
  EXPECT_THROW(illuminant_by_name(""), OptionError);
  EXPECT_THROW(illuminant_by_name("/nonexistent/light.csv"), InputError);
}

TEST(Catches, AdaptingSpectrumMapsToTheHexagonCentre) {
  const std::vector<Receptor> bee = make_receptors(
      {{"uv", 344.0, {}, "r[0]"}, {"blue", 436.0, {}, "r[1]"}, {"green", 544.0, {}, "r[2]"}}, "bee.json");
  const auto order = hexagon_order(bee);
  ASSERT_EQ(order, (std::vector<int>{0, 1, 2}));
  for (const Spectrum* light : {&d65(), &equal_energy()}) {
    const auto q_white = quantum_catches(bee, Spectrum::constant(1.0), *light);
    const ColourSignals s = colour_signals(q_white, q_white, order);
    for (double e : s.e) EXPECT_DOUBLE_EQ(e, 0.5);
    EXPECT_NEAR(*s.hex_x, 0.0, 1e-12);
    EXPECT_NEAR(*s.hex_y, 0.0, 1e-12);
    // A grey (half white) is achromatic too: on the centre, not on an axis.
    const ColourSignals g = colour_signals(quantum_catches(bee, Spectrum::constant(0.5), *light), q_white, order);
    EXPECT_NEAR(*g.hex_x, 0.0, 1e-12);
    EXPECT_NEAR(*g.hex_y, 0.0, 1e-12);
  }
}

TEST(Catches, AStimulusExcitingOneReceptorLiesOnItsAxis) {
  // Catches exciting one receptor only (E = q/(q+1) > 0 for it, 0 for the others).
  const std::vector<double> adapt{1.0, 1.0, 1.0};
  const std::vector<int> order{0, 1, 2};
  const double s3 = std::sqrt(3.0) / 2.0;
  // The hexagon's UV axis points to (-sqrt3/2, -1/2) E, blue to (0, 1) E, green to (sqrt3/2, -1/2) E.
  const ColourSignals uv = colour_signals({3.0, 0.0, 0.0}, adapt, order);
  EXPECT_NEAR(*uv.hex_x, -s3 * 0.75, 1e-15);
  EXPECT_NEAR(*uv.hex_y, -0.5 * 0.75, 1e-15);
  const ColourSignals blue = colour_signals({0.0, 3.0, 0.0}, adapt, order);
  EXPECT_NEAR(*blue.hex_x, 0.0, 1e-15);
  EXPECT_NEAR(*blue.hex_y, 0.75, 1e-15);
  const ColourSignals green = colour_signals({0.0, 0.0, 3.0}, adapt, order);
  EXPECT_NEAR(*green.hex_x, s3 * 0.75, 1e-15);
  EXPECT_NEAR(*green.hex_y, -0.5 * 0.75, 1e-15);
  // The order is by lambda_max, not by position: listed green, uv, blue.
  const std::vector<Receptor> shuffled = make_receptors(
      {{"green", 544.0, {}, "r[0]"}, {"uv", 344.0, {}, "r[1]"}, {"blue", 436.0, {}, "r[2]"}}, "bee.json");
  EXPECT_EQ(hexagon_order(shuffled), (std::vector<int>{1, 2, 0}));
}

TEST(Catches, QuantumCatchIsTheOneNanometreSum) {
  const std::vector<Receptor> r = make_receptors({{"green", 544.0, {}, "r[0]"}}, "x.json");
  const Spectrum refl = Spectrum::from_function([](double l) { return (l - 300.0) / 400.0; });
  double by_hand = 0;
  for (int l = 300; l <= 700; ++l) by_hand += (l - 300.0) / 400.0 * r[0].sensitivity.at_nm(l) * d65().at_nm(l);
  EXPECT_NEAR(quantum_catches(r, refl, d65())[0], by_hand, 1e-12 * by_hand);
}

TEST(Receptors, BadSpecsAreErrors) {
  EXPECT_THROW(make_receptors({{"uv", 200.0, {}, "receptors[0]"}}, "s.json"), InputError);
  EXPECT_THROW(make_receptors({{"uv", {}, {}, "receptors[0]"}}, "s.json"), InputError);
  EXPECT_THROW(make_receptors({{"uv", {}, std::string("/nonexistent/missing.csv"), "receptors[0]"}}, "s.json"),
               InputError);
}
