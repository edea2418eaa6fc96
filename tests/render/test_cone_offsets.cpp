// The one builder of acceptance-cone sample directions (render/src/cone_offsets.h):
// sample_directions() in double and the kernels' float offset tables.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "beeview/render/sampler.h"
#include "cone_offsets.h"

using namespace beeview::render;
using beeview::kDegToRad;
using detail::ConeOffsets;
using detail::OffsetTable;

namespace {
std::vector<Sampler> samplers() {
  std::vector<Sampler> s;
  for (int n = 1; n <= 30; ++n) s.emplace_back(SamplerKind::Disk, n * n), s.emplace_back(SamplerKind::Square, n * n);
  for (int n : {1, 2, 3, 5, 7, 10, 16, 20, 32, 50, 64, 100, 128, 200, 256, 300, 441, 500, 700, 1000})
    s.emplace_back(SamplerKind::Vogel, n);
  return s;
}

// The table the kernels built with libm for an eye's first acceptance angle:
// cos ρ and sin ρ x / r, rounded to float (x mirrored for the left eye).
void libm_row(const Sampler& s, int i, double acceptance_deg, bool mirror_x, float& c, float& sx, float& sy) {
  const double x = mirror_x ? -s.offsets()[i].x() : s.offsets()[i].x(), y = s.offsets()[i].y();
  const double scale = acceptance_deg * kDegToRad;
  const double r = std::hypot(x, y), rho = r * scale;
  c = static_cast<float>(std::cos(rho));
  sx = r > 0 ? static_cast<float>(std::sin(rho) * x / r) : 0.0f;
  sy = r > 0 ? static_cast<float>(std::sin(rho) * y / r) : 0.0f;
}
}  // namespace

// fill() uses a Taylor series instead of libm for cones up to 0.8 rad and
// sin ρ (x / r) instead of sin ρ x / r; rounded to float, every value is
// libm's. Angles: 0.1° steps to 30° (the series), 1° steps beyond (libm).
TEST(ConeOffsets, FloatTableIsLibmRoundedToFloat) {
  long long differ = 0, values = 0;
  for (const Sampler& s : samplers()) {
    for (bool mirror : {false, true}) {
      const ConeOffsets cone(s, mirror);
      OffsetTable t = cone.make_table();
      for (double acc = 0.1; acc < 179.9; acc += acc < 30 ? 0.1 : 1.0) {
        cone.fill(t, acc);
        for (int i = 0; i < s.sample_count(); ++i) {
          float c, sx, sy;
          libm_row(s, i, acc, mirror, c, sx, sy);
          differ += (t.c[i] != c) + (t.sx[i] != sx) + (t.sy[i] != sy);
          values += 3;
        }
      }
    }
  }
  EXPECT_EQ(differ, 0) << "of " << values << " values";
  EXPECT_GT(values, 10'000'000);
}

TEST(ConeOffsets, TableIsPaddedToWholePacketsWithTheSamplersWeights) {
  for (const Sampler& s :
       {Sampler(SamplerKind::Disk, 441), Sampler(SamplerKind::Vogel, 50), Sampler(SamplerKind::Square, 1)}) {
    const ConeOffsets cone(s, false);
    OffsetTable t = cone.make_table();
    cone.fill(t, 2.6);
    const std::size_t n = static_cast<std::size_t>(s.sample_count());
    ASSERT_EQ(cone.size(), n);
    ASSERT_EQ(t.c.size() % 16, 0u);
    ASSERT_LT(t.c.size() - n, 16u);
    ASSERT_EQ(t.sx.size(), t.c.size());
    ASSERT_EQ(t.sy.size(), t.c.size());
    ASSERT_EQ(t.w.size(), t.c.size());
    for (std::size_t i = 0; i < t.c.size(); ++i) {
      if (i < n) {
        EXPECT_EQ(t.w[i], static_cast<float>(s.weights()[i]));
      } else {  // the axis direction, weight 0
        EXPECT_EQ(t.c[i], 1.0f);
        EXPECT_EQ(t.sx[i], 0.0f);
        EXPECT_EQ(t.sy[i], 0.0f);
        EXPECT_EQ(t.w[i], 0.0f);
      }
    }
  }
}

// sample_directions() is the same double arithmetic as before it used the
// builder (the reference below), bit for bit; the kernels' float rays from the
// table are those directions to float rounding.
TEST(ConeOffsets, SampleDirectionsAreTheTablesDirections) {
  for (const Sampler& s :
       {Sampler(SamplerKind::Disk, 441), Sampler(SamplerKind::Square, 100), Sampler(SamplerKind::Vogel, 50)}) {
    for (bool mirror : {false, true}) {
      for (double acc : {0.7, 2.6, 12.0, 60.0}) {
        const double az = mirror ? -40 : 40, el = 25;
        Eigen::Vector3d d, ea, ee;
        tangent_frame(az, el, d, ea, ee);
        const std::vector<Eigen::Vector3d> got = sample_directions(s, az, el, acc, mirror);
        const ConeOffsets cone(s, mirror);
        OffsetTable t = cone.make_table();
        cone.fill(t, acc);
        ASSERT_EQ(got.size(), static_cast<std::size_t>(s.sample_count()));
        for (int i = 0; i < s.sample_count(); ++i) {
          const double x = mirror ? -s.offsets()[i].x() : s.offsets()[i].x(), y = s.offsets()[i].y();
          const double scale = acc * kDegToRad;
          const double r = std::hypot(x, y), rho = r * scale;
          const Eigen::Vector3d want =
              r == 0 ? d
                     : Eigen::Vector3d((std::cos(rho) * d + std::sin(rho) * ((x / r) * ea + (y / r) * ee)).normalized());
          EXPECT_EQ(got[i], want) << i;
          const Eigen::Vector3d ray = t.c[i] * d + t.sx[i] * ea + t.sy[i] * ee;
          EXPECT_LT((ray - got[i]).norm(), 1e-6) << i;
        }
      }
    }
  }
}
