// The acceptance-function sampler: weights, profile width, footprint shape.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <Eigen/Eigenvalues>

#include "beeview/core/input_error.h"
#include "beeview/render/sampler.h"

using namespace beeview::render;
using beeview::kPi;

namespace {
constexpr double kDeg = M_PI / 180;
const SamplerKind kKinds[] = {SamplerKind::Disk, SamplerKind::Square, SamplerKind::Vogel};
const double kElevations[] = {0.0, 60.0, 85.0, 89.9, 90.0};

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}
}  // namespace

namespace {
// The acceptance function g(r) = exp(-4 ln2 r²) (r in units of Δρ, FWHM 1).
double gaussian(double r) { return std::exp(-4 * std::log(2.0) * r * r); }
// Its integral over the plane, over the unit disk, and over the square of half-side 1.
const double kPlane = kPi / (4 * std::log(2.0));
const double kDisk = kPlane * (1 - 1.0 / 16);  // exp(-4 ln2) = 2^-4
const double kSquare = std::pow(std::sqrt(kPi / (4 * std::log(2.0))) * std::erf(2 * std::sqrt(std::log(2.0))), 2);
}  // namespace

// What an ommatidium's acceptance really is: each sample's weight times the
// sample density (samples per unit area of its pattern) is the Gaussian,
// normalised over the pattern, at the sample's distance from the axis. This
// fails if the weights are off, or if the samples are not spread evenly
// (a polar grid crowds the centre, and its weights would then need the density).
TEST(Sampler, WeightTimesDensityIsTheNormalisedGaussian) {
  for (SamplerKind k : kKinds)
    for (int n : {441, 2000}) {
      const Sampler s(k, n);
      const double area = k == SamplerKind::Square ? 4.0 : kPi;
      const double mass = k == SamplerKind::Square ? kSquare : kDisk;
      const double density = s.sample_count() / area;
      double worst = 0;
      for (int i = 0; i < s.sample_count(); ++i) {
        const double sensitivity = s.weights()[i] * density;
        const double expected = gaussian(s.offsets()[i].norm()) / mass;
        worst = std::max(worst, std::fabs(sensitivity / expected - 1));
      }
      EXPECT_LT(worst, 0.003) << to_string(k) << " " << n;
    }
}

// The disk and the spiral stop at Δρ: 6.25 % (2^-4) of the Gaussian lies
// beyond it and is not sampled. The square reaches sqrt(2) Δρ in its corners
// and misses 3.7 % (1 - erf(2 sqrt(ln 2))²). Measured as the pattern's
// Riemann sum of the Gaussian over its area, against the plane's integral.
TEST(Sampler, DiskMissesTheGaussiansOuterSixPointTwoFivePercentAndTheSquareReachesRootTwo) {
  for (SamplerKind k : kKinds) {
    const Sampler s(k, 2025);
    const double area = k == SamplerKind::Square ? 4.0 : kPi;
    double covered = 0, reach = 0;
    for (const auto& o : s.offsets()) {
      covered += gaussian(o.norm()) * area / s.sample_count();
      reach = std::max(reach, o.norm());
    }
    const double missed = 1 - covered / kPlane;
    if (k == SamplerKind::Square) {
      EXPECT_NEAR(missed, 1 - kSquare / kPlane, 0.002);
      EXPECT_NEAR(missed, 0.0368, 0.002);
      EXPECT_NEAR(reach, std::sqrt(2.0) * (1 - 1.0 / 45), 1e-9);  // the corner cell's centre of a 45 x 45 grid
      EXPECT_DOUBLE_EQ(s.design_radius(), std::sqrt(2.0));
    } else {
      EXPECT_NEAR(missed, 0.0625, 0.002) << to_string(k);
      EXPECT_LE(reach, 1.0);
      EXPECT_GT(reach, 0.97);
      EXPECT_DOUBLE_EQ(s.design_radius(), 1.0);
    }
  }
}

TEST(Sampler, CountsFollowTheDocumentedRule) {
  EXPECT_EQ(Sampler(SamplerKind::Disk, 462).sample_count(), 441);  // n = round(sqrt 462) = 21
  EXPECT_EQ(Sampler(SamplerKind::Square, 132).sample_count(), 121);
  EXPECT_EQ(Sampler(SamplerKind::Disk, 1).sample_count(), 1);
  EXPECT_EQ(Sampler(SamplerKind::Vogel, 462).sample_count(), 462);
  EXPECT_EQ(Sampler(SamplerKind::Vogel, 7).sample_count(), 7);
  EXPECT_THROW(Sampler(SamplerKind::Disk, 0), beeview::InputError);
}

TEST(Sampler, GridsHaveNoDuplicateSamples) {
  for (SamplerKind k : kKinds)
    for (int n : {9, 16, 441}) {
      const Sampler s(k, n);
      std::set<std::pair<double, double>> seen;
      for (const auto& o : s.offsets()) EXPECT_TRUE(seen.insert({o.x(), o.y()}).second);
    }
}

TEST(Sampler, OneSampleIsTheAxisWithWeightOne) {
  for (SamplerKind k : kKinds) {
    const Sampler s(k, 1);
    EXPECT_EQ(s.weights()[0], 1.0);
    const auto d = sample_directions(s, 30, 40, 2.6);
    Eigen::Vector3d axis, ea, ee;
    tangent_frame(30, 40, axis, ea, ee);
    EXPECT_LT((d[0] - axis).norm(), 1e-15);
  }
}

// The weights, as a function of each sample's true angle from the axis, are a
// Gaussian whose FWHM is the acceptance angle (least-squares fit of
// ln w = a - b θ², FWHM = 2 sqrt(ln 2 / b)), at every elevation.
TEST(Sampler, WeightedProfileHasFwhmEqualToAcceptanceAngle) {
  for (SamplerKind k : kKinds)
    for (double acceptance : {2.6, 1.0, 10.0})
      for (double e : kElevations) {
        const Sampler s(k, 441);
        const auto dirs = sample_directions(s, 20, e, acceptance);
        Eigen::Vector3d axis, ea, ee;
        tangent_frame(20, e, axis, ea, ee);
        double sx = 0, sy = 0, sxx = 0, sxy = 0;
        const double n = static_cast<double>(dirs.size());
        for (std::size_t i = 0; i < dirs.size(); ++i) {
          const double t2 = std::pow(angle_between(dirs[i], axis) / kDeg, 2), lw = std::log(s.weights()[i]);
          sx += t2, sy += lw, sxx += t2 * t2, sxy += t2 * lw;
        }
        const double b = -(n * sxy - sx * sy) / (n * sxx - sx * sx);
        const double fwhm = 2 * std::sqrt(std::log(2.0) / b);
        EXPECT_NEAR(fwhm / acceptance, 1.0, 0.005) << to_string(k) << " e=" << e << " acceptance " << acceptance;
      }
}

TEST(Sampler, SamplesLieWithinTheDesignRadiusAtEveryElevation) {
  for (SamplerKind k : kKinds)
    for (double e : kElevations) {
      const Sampler s(k, 462);
      const double acceptance = 2.6;
      Eigen::Vector3d axis, ea, ee;
      tangent_frame(-35, e, axis, ea, ee);
      double worst = 0;
      for (const auto& d : sample_directions(s, -35, e, acceptance)) worst = std::max(worst, angle_between(d, axis));
      EXPECT_LE(worst, s.design_radius() * acceptance * kDeg * (1 + 1e-9)) << to_string(k) << " e=" << e;
      EXPECT_GT(worst, 0.85 * s.design_radius() * acceptance * kDeg);  // the pattern does fill it
    }
}

// Anisotropy of the footprint: ratio of the largest to the smallest angular
// extent (over 180 directions in the tangent plane) and of the principal
// second moments; round (<= 1.01) at every elevation, the poles included.
TEST(Sampler, FootprintIsRoundAtEveryElevation) {
  for (SamplerKind k : {SamplerKind::Disk, SamplerKind::Vogel})
    for (double e : kElevations) {
      const Sampler s(k, 441);
      Eigen::Vector3d axis, ea, ee;
      tangent_frame(75, e, axis, ea, ee);
      const auto dirs = sample_directions(s, 75, e, 2.6);
      double max_extent = 0, min_extent = 1e9;
      for (int a = 0; a < 180; ++a) {
        const Eigen::Vector3d u = std::cos(a * kDeg) * ea + std::sin(a * kDeg) * ee;
        double ext = 0;
        for (const auto& d : dirs) ext = std::max(ext, std::fabs(d.dot(u)));
        max_extent = std::max(max_extent, ext);
        min_extent = std::min(min_extent, ext);
      }
      Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
      for (std::size_t i = 0; i < dirs.size(); ++i) {
        const Eigen::Vector2d p(dirs[i].dot(ea), dirs[i].dot(ee));
        m += s.weights()[i] * p * p.transpose();
      }
      const Eigen::Vector2d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(m).eigenvalues();
      // The disk's outline is a circle; the spiral's is ragged (one point per
      // turn), so for it only the second moments are a meaningful extent.
      if (k == SamplerKind::Disk) {
        EXPECT_LE(max_extent / min_extent, 1.01) << "e=" << e;
      }
      EXPECT_LE(std::sqrt(ev.maxCoeff() / ev.minCoeff()), 1.01) << to_string(k) << " e=" << e;
    }
}

TEST(Sampler, LeftEyePatternIsTheMirrorImage) {
  const Sampler s(SamplerKind::Vogel, 50);
  const auto right = sample_directions(s, 40, 10, 2.6, false);
  const auto left = sample_directions(s, -40, 10, 2.6, true);
  for (std::size_t i = 0; i < right.size(); ++i) {
    EXPECT_NEAR(left[i].x(), -right[i].x(), 1e-15);
    EXPECT_NEAR(left[i].y(), right[i].y(), 1e-15);
    EXPECT_NEAR(left[i].z(), right[i].z(), 1e-15);
  }
}
