// Eye metrics and eye alignment on synthetic eyes with analytic answers.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>
#include <stdexcept>

#include "beeview/eyemodel/eye_alignment.h"
#include "beeview/core/angles.h"
#include "beeview/eyemodel/eye_file.h"
#include "beeview/eyemodel/eye_metrics.h"
#include "beeview/eyemodel/zone_routine.h"
#include "beeview/core/input_error.h"
#include "test_util.h"

using namespace beeview::eye;
using beeview::DirectionIndex;
using beeview::InputError;

namespace {

using beeview::kPi;

std::vector<Direction> directions_of(const Eye& eye) {
  std::vector<Direction> d;
  for (const auto& o : eye.ommatidia) d.push_back({o.azimuth_deg, o.elevation_deg});
  return d;
}

const std::vector<Direction>& honeybee_clean_linear() {
  static const std::vector<Direction> d =
      directions_of(generate_eye(honeybee(), BorderMethod::Linear, clean_profile()));
  return d;
}

// n directions spread evenly over the sphere (golden-angle spiral).
std::vector<Direction> fibonacci_sphere(int n) {
  std::vector<Direction> out;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double y = 1.0 - 2.0 * (i + 0.5) / n;
    const double lon = golden * i;
    const double r = std::sqrt(std::max(0.0, 1.0 - y * y));
    out.push_back(vector_to_direction({r * std::sin(lon), y, -r * std::cos(lon)}));
  }
  return out;
}

std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// ---------------------------------------------------------------------------
// Conversions

TEST(EyeAlignment, VectorDirectionRoundTrip) {
  for (double a : {-89.5, -30.0, 0.0, 45.0, 90.0, 179.9, 200.0, 269.9})
    for (double e : {-89.0, -45.0, 0.0, 10.0, 88.0}) {
      const auto v = direction_to_vector({a, e});
      EXPECT_NEAR(v[0] * v[0] + v[1] * v[1] + v[2] * v[2], 1.0, 1e-15);
      const Direction d = vector_to_direction(v);
      EXPECT_NEAR(d.azimuth_deg, a, 1e-10) << a << " " << e;
      EXPECT_NEAR(d.elevation_deg, e, 1e-10);
    }
  // The convention: ahead = -z, a = 90 = +x, up = +y.
  auto ahead = direction_to_vector({0, 0});
  EXPECT_NEAR(ahead[2], -1.0, 1e-15);
  auto right = direction_to_vector({90, 0});
  EXPECT_NEAR(right[0], 1.0, 1e-15);
  EXPECT_NEAR(vector_to_direction({0, 2, 0}).elevation_deg, 90.0, 1e-15);
  EXPECT_EQ(vector_to_direction({0, 2, 0}).azimuth_deg, 0.0);
  EXPECT_NEAR(vector_to_direction({-1, 0, 0}, -270).azimuth_deg, -90.0, 1e-12);
  EXPECT_NEAR(vector_to_direction({-1, 0, 0}).azimuth_deg, -90.0, 1e-12);
  EXPECT_NEAR(vector_to_direction({-1, 0, 1}).azimuth_deg, 225.0, 1e-12);
  EXPECT_NEAR(angle_between_deg(Direction{10, 0}, Direction{13, 0}), 3.0, 1e-12);
  EXPECT_NEAR(angle_between_deg(Direction{0, 0}, Direction{1e-7, 0}), 1e-7, 1e-15);
  EXPECT_THROW(vector_to_direction({0, 0, 0}), InputError);
  EXPECT_THROW(vector_to_direction({NAN, 0, 1}), InputError);
  EXPECT_THROW(direction_to_vector({0, INFINITY}), InputError);
  const auto m = mirror_directions({{30, 5}, {-10, -3}}, -90);
  EXPECT_DOUBLE_EQ(m[0].azimuth_deg, -30);
  EXPECT_DOUBLE_EQ(m[1].azimuth_deg, 10);
}

// ---------------------------------------------------------------------------
// Alignment

namespace {
// A coarser honeybee (all angles x 1.5, 2.4 k ommatidia) keeps the synthetic
// alignments fast; it is both the reference and, rotated, the "real" eye.
const std::vector<Direction>& coarse_bee() {
  static const std::vector<Direction> d = [] {
    Species s = honeybee();
    auto& g = s.angles;
    for (double* x : {&g.h_min_deg, &g.h_mid_deg, &g.h_max_deg, &g.v_min_deg, &g.v_max_deg}) *x *= 1.5;
    return directions_of(generate_eye(s, BorderMethod::Linear, clean_profile()));
  }();
  return d;
}
std::vector<EyeFileOmmatidium> synthetic_eye_rotated(double pitch_deg) {
  const auto recs = eye_file_from_directions(coarse_bee(), 2.6, 1.0, 0.0, 2.0);
  return rotate_eye_records_about_x(recs, pitch_deg);
}
}  // namespace

// Acceptance: a zone-model eye rotated by -17 degrees about x is aligned back
// to +17 within 0.1 degrees from several starts; the mismatch after
// alignment is ~0.
TEST(EyeAlignment, RecoversKnownPitchFromSeveralStarts) {
  const auto eye = synthetic_eye_rotated(-17.0);
  for (double start : {0.0, -10.0, 45.0}) {
    AlignmentOptions o;
    o.start_pitch_deg = start;
    o.fit_3dof_check = false;
    const AlignedEye a = align_eye_file(eye, coarse_bee(), "synthetic.eye", o);
    EXPECT_NEAR(a.pitch_deg, 17.0, 0.1) << "start " << start;
    EXPECT_TRUE(a.converged) << "start " << start;
    EXPECT_LT(a.median_mismatch_deg, 0.05) << "start " << start;
    EXPECT_LT(a.mirror_asymmetry_deg, 1e-9);
    EXPECT_GT(a.pitch_curvature_per_rad2, 0.0);
    EXPECT_EQ(a.right_eye.size(), coarse_bee().size());
    EXPECT_EQ(a.left_eye.size(), coarse_bee().size());
    std::printf("start %+.0f: pitch %.4f deg, %d iterations, %d re-matchings, rms %.3g deg\n", start, a.pitch_deg,
                a.iterations, a.outer_iterations, a.rms_mismatch_deg);
  }
  // Another angle, the other way.
  AlignmentOptions o;
  o.fit_3dof_check = false;
  const AlignedEye b = align_eye_file(synthetic_eye_rotated(9.5), coarse_bee(), "synthetic.eye", o);
  EXPECT_NEAR(b.pitch_deg, -9.5, 0.1);
  // The honeybee eye itself (5464 ommatidia a side).
  const auto bee = rotate_eye_records_about_x(eye_file_from_directions(honeybee_clean_linear(), 2.6, 1.0, 0.0, 2.0),
                                              -17.0);
  const AlignedEye c = align_eye_file(bee, honeybee_clean_linear(), "synthetic.eye", o);
  EXPECT_NEAR(c.pitch_deg, 17.0, 0.1);
  std::printf("honeybee: pitch %.4f deg\n", c.pitch_deg);
}

// The 3-DOF check, from the same start with yaw/roll off by 3 degrees, comes
// back to the pitch with no yaw/roll (the eyes are mirror images).
TEST(EyeAlignment, ThreeDofCheckFindsNoYawOrRoll) {
  const AlignedEye a = align_eye_file(synthetic_eye_rotated(-17.0), coarse_bee(), "synthetic.eye");
  EXPECT_NEAR(a.rotation_vector_3dof_deg[0], 17.0, 0.1);
  EXPECT_NEAR(a.rotation_vector_3dof_deg[0], a.pitch_deg, 0.01);
  EXPECT_LT(a.yaw_roll_3dof_deg, 0.01);
  EXPECT_TRUE(a.converged_3dof);
  std::printf("3dof (%.4f, %.4f, %.4f) deg, %d iterations\n", a.rotation_vector_3dof_deg[0],
              a.rotation_vector_3dof_deg[1], a.rotation_vector_3dof_deg[2], a.iterations_3dof);
}

// An asymmetric file (one eye rotated by a further 2 degrees about x): both
// eyes enter the fit, and the pitch lands between the two eyes' pitches.
TEST(EyeAlignment, AsymmetricEyesUseBothSides) {
  auto eye = synthetic_eye_rotated(-17.0);
  std::vector<EyeFileOmmatidium> left, right;
  for (const auto& r : eye) (r.position_mm[0] < 0 ? left : right).push_back(r);
  right = rotate_eye_records_about_x(right, -2.0);
  left.insert(left.end(), right.begin(), right.end());
  AlignmentOptions o;
  o.fit_3dof_check = false;
  const AlignedEye a = align_eye_file(left, coarse_bee(), "asym.eye", o);
  EXPECT_GT(a.mirror_asymmetry_deg, 1.0);
  EXPECT_GT(a.pitch_deg, 17.2);
  EXPECT_LT(a.pitch_deg, 18.8);
}

// The aligned directions are the generating directions (right eye: as given;
// left eye: mirrored, lateral azimuths negative).
TEST(EyeAlignment, AlignedDirectionsMatchTheModelEye) {
  const auto& ref = coarse_bee();
  const auto eye = synthetic_eye_rotated(-17.0);
  AlignmentOptions o;
  o.fit_3dof_check = false;
  const AlignedEye a = align_eye_file(eye, ref, "synthetic.eye", o);
  // eye_file_from_directions writes the left eye first, then the right.
  ASSERT_EQ(a.right_record.front(), ref.size());
  double worst = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    worst = std::max(worst, angle_between_deg(a.right_eye[i], ref[i]));
    worst = std::max(worst, angle_between_deg(a.left_eye[i], Direction{-ref[i].azimuth_deg, ref[i].elevation_deg}));
    ASSERT_GE(a.right_eye[i].azimuth_deg, -90.0);
    ASSERT_LT(a.right_eye[i].azimuth_deg, 270.0);
    ASSERT_GE(a.left_eye[i].azimuth_deg, -270.0);
    ASSERT_LT(a.left_eye[i].azimuth_deg, 90.0);
  }
  EXPECT_LT(worst, 0.1);
  EXPECT_NEAR(a.right_acceptance_deg.front(), 2.6, 1e-12);
}

// The soft objective of the profile has its minimum at the true pitch; the
// hard-ICP curve is zero there too (identical eyes).
TEST(EyeAlignment, ProfileMinimumAtTruePitch) {
  const auto eye = synthetic_eye_rotated(-17.0);
  std::vector<double> p;
  for (double x = -13; x <= 47; x += 5) p.push_back(x);
  const auto prof = alignment_profile(eye, coarse_bee(), "synthetic.eye", p);
  ASSERT_EQ(prof.soft_objective.size(), p.size());
  std::size_t best = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (prof.soft_objective[i] < prof.soft_objective[best]) best = i;
  EXPECT_DOUBLE_EQ(p[best], 17.0);
  EXPECT_NEAR(prof.hard_icp_cauchy_deg2[best], 0.0, 1e-12);
  // Unimodal along the scan (one descent, one ascent).
  for (std::size_t i = 1; i <= best; ++i) EXPECT_LT(prof.soft_objective[i], prof.soft_objective[i - 1]);
  for (std::size_t i = best + 1; i < p.size(); ++i) EXPECT_GT(prof.soft_objective[i], prof.soft_objective[i - 1]);
}

TEST(EyeAlignment, BadInputNamesTheFile) {
  auto eye = synthetic_eye_rotated(0.0);
  const auto& ref = coarse_bee();
  AlignmentOptions o;
  o.fit_3dof_check = false;
  o.sigma_schedule_deg = {3.0};

  auto nan_eye = eye;
  nan_eye[5].direction[1] = NAN;
  std::string m = what_of([&] { align_eye_file(nan_eye, ref, "bad.eye", o); });
  EXPECT_NE(m.find("bad.eye"), std::string::npos) << m;
  EXPECT_NE(m.find("record 6"), std::string::npos) << m;

  auto zero_x = eye;
  zero_x[7].position_mm[0] = 0.0;
  m = what_of([&] { align_eye_file(zero_x, ref, "zero.eye", o); });
  EXPECT_NE(m.find("zero.eye"), std::string::npos) << m;
  EXPECT_NE(m.find("x = 0"), std::string::npos) << m;

  std::vector<EyeFileOmmatidium> right_only;
  for (const auto& r : eye)
    if (r.position_mm[0] > 0) right_only.push_back(r);
  m = what_of([&] { align_eye_file(right_only, ref, "half.eye", o); });
  EXPECT_NE(m.find("half.eye"), std::string::npos) << m;
  EXPECT_NE(m.find("left eye is missing"), std::string::npos) << m;

  std::vector<EyeFileOmmatidium> left_only;
  for (const auto& r : eye)
    if (r.position_mm[0] < 0) left_only.push_back(r);
  m = what_of([&] { align_eye_file(left_only, ref, "half.eye", o); });
  EXPECT_NE(m.find("right eye is missing"), std::string::npos) << m;

  auto nan_pos = eye;
  nan_pos[0].position_mm[2] = INFINITY;
  EXPECT_THROW(align_eye_file(nan_pos, ref, "x.eye", o), InputError);
  EXPECT_THROW(align_eye_file(eye, {}, "x.eye", o), InputError);
  EXPECT_THROW(align_eye_file(eye, {{NAN, 0}}, "x.eye", o), InputError);
  AlignmentOptions bad = o;
  bad.sigma_schedule_deg = {0.0};
  EXPECT_THROW(align_eye_file(eye, ref, "x.eye", bad), InputError);
  bad = o;
  bad.outlier_weight = 1.0;
  EXPECT_THROW(align_eye_file(eye, ref, "x.eye", bad), InputError);
  bad = o;
  bad.start_pitch_deg = NAN;
  EXPECT_THROW(align_eye_file(eye, ref, "x.eye", bad), InputError);
  EXPECT_THROW(rotate_eye_records_about_x(eye, NAN), InputError);
}

// The scanned honeybee: the pitch fit converges to the same value from
// several starts, the 3-DOF check finds no yaw/roll (the file is mirror-
// symmetric), and the aligned eye looks ahead.
TEST(EyeAlignment, RealHoneybeeConvergesFromSeveralStarts) {
  const auto eye = load_eye_file(beeview::test::data_path("data/eyes/AM_60185-real.eye"));
  std::vector<double> pitches;
  for (double start : {-20.0, 0.0, 20.0}) {
    AlignmentOptions o;
    o.start_pitch_deg = start;
    o.fit_3dof_check = start == 0.0;
    const AlignedEye a = align_eye_file(eye, honeybee_clean_linear(), "AM_60185-real.eye", o);
    EXPECT_TRUE(a.converged);
    pitches.push_back(a.pitch_deg);
    EXPECT_LT(a.mirror_asymmetry_deg, 1e-9);
    EXPECT_EQ(a.right_eye.size(), 3187u);
    EXPECT_EQ(a.left_eye.size(), 3187u);
    if (o.fit_3dof_check) {
      EXPECT_LT(a.yaw_roll_3dof_deg, 0.05);
      EXPECT_NEAR(a.rotation_vector_3dof_deg[0], a.pitch_deg, 0.05);
    }
    std::printf("AM_60185 start %+.0f: pitch %.4f deg, rms %.3f, median %.3f deg, %d it, 3dof (%.4f, %.4f, %.4f)\n",
                start, a.pitch_deg, a.rms_mismatch_deg, a.median_mismatch_deg, a.iterations,
                a.rotation_vector_3dof_deg[0], a.rotation_vector_3dof_deg[1], a.rotation_vector_3dof_deg[2]);
  }
  EXPECT_NEAR(pitches[0], pitches[1], 0.02);
  EXPECT_NEAR(pitches[2], pitches[1], 0.02);
  EXPECT_LT(std::fabs(pitches[1]), 10.0);
}

// ---------------------------------------------------------------------------
// Metrics

// The k-d tree agrees with brute force.
TEST(EyeMetrics, DirectionIndexMatchesBruteForce) {
  const auto dirs = fibonacci_sphere(3000);
  const auto index = direction_index(dirs);
  std::vector<std::array<double, 3>> v;
  for (const auto& d : dirs) v.push_back(direction_to_vector(d));
  for (int q = 0; q < 200; ++q) {
    const Direction qd{-90.0 + 1.7 * q, -89.0 + 0.89 * q};
    const auto x = direction_to_vector(qd);
    std::size_t best = 0;
    std::vector<double> all;
    for (std::size_t i = 0; i < v.size(); ++i) {
      all.push_back(angle_between_deg(v[i], x));
      if (all[i] < all[best]) best = i;
    }
    const auto nn = index.nearest(x);
    EXPECT_EQ(nn.first, best);
    EXPECT_NEAR(nn.second, all[best], 1e-12);
    std::vector<double> sorted = all;
    std::sort(sorted.begin(), sorted.end());
    const auto k = index.k_nearest(x, 7);
    ASSERT_EQ(k.size(), 7u);
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(k[i].second, sorted[i], 1e-12);
    std::vector<std::size_t> in;
    index.within(x, 9.0, in);
    std::size_t expected = 0;
    for (double a : all) expected += a <= 9.0;
    EXPECT_EQ(in.size(), expected);
  }
  EXPECT_EQ(index.nearest(v[5], 5).second > 0, true);
}

// Acceptance: a full-sphere eye (Fibonacci sphere) has a field of view of 4 pi
// within the stated (rigorous) bound, and the bound is small.
TEST(EyeMetrics, FullSphereEyeHasSolidAngleFourPi) {
  const auto eye = fibonacci_sphere(20000);
  const Coverage fov(coverage_cones(eye));
  const SolidAngleSr s = fov.solid_angle_sr();
  std::printf("full sphere: %.9f sr (4 pi = %.9f), bracket [%.9f, %.9f]\n", s.value, 4 * kPi, s.lower, s.upper);
  EXPECT_LE(s.lower, 4 * kPi + 1e-9);
  EXPECT_GE(s.upper, 4 * kPi - 1e-9);
  EXPECT_NEAR(s.value, 4 * kPi, std::max(s.error_bound(), 1e-9));
  EXPECT_LT(s.error_bound(), 1e-3 * 4 * kPi);
  EXPECT_NEAR(fov.width_deg(0.0), 360.0, 1e-9);
  EXPECT_NEAR(fov.complement().solid_angle_sr().value, 0.0, 1e-9);
}

// Acceptance: a half-sphere eye (the Fibonacci directions with x >= 0) covers
// the half sphere (2 pi) and reaches at most one cone radius beyond it:
// 2 pi <= FOV <= area of {x >= -sin r_max} = 2 pi (1 + sin r_max).
TEST(EyeMetrics, HalfSphereEyeHasSolidAngleTwoPi) {
  std::vector<Direction> eye;
  for (const auto& d : fibonacci_sphere(40000))
    if (direction_to_vector(d)[0] >= 0) eye.push_back(d);
  const auto cones = coverage_cones(eye);
  double r_max = 0;
  for (const auto& c : cones) r_max = std::max(r_max, c.half_angle_deg);
  const SolidAngleSr s = Coverage(cones).solid_angle_sr();
  const double upper = 2 * kPi * (1 + std::sin(r_max * kPi / 180));
  std::printf("half sphere: %.6f sr, bracket [%.6f, %.6f], analytic [%.6f, %.6f] (r_max %.3f deg)\n", s.value,
              s.lower, s.upper, 2 * kPi, upper, r_max);
  EXPECT_GE(s.upper, 2 * kPi);
  EXPECT_LE(s.lower, upper);
  EXPECT_GT(s.value, 2 * kPi);
  EXPECT_LT(s.value, upper);
  EXPECT_LT(r_max, 1.5);
  // With the cones' reach removed (a fixed radius exactly at the points), a
  // densely sampled half sphere [0, 180] x [-90, 90] converges to 2 pi.
}

// Single cones: 2 pi (1 - cos r) exactly (within the bracket), anywhere,
// also across the azimuth seam and at a pole.
TEST(EyeMetrics, SingleConeSolidAngleIsAnalytic) {
  for (const Direction axis : {Direction{30, 10}, Direction{269.9, -45}, Direction{0, 90}, Direction{-89, 88.5}})
    for (double r : {0.3, 2.0, 25.0, 90.0}) {
      const SolidAngleSr s = Coverage({{axis, r}}).solid_angle_sr();
      const double exact = 2 * kPi * (1 - std::cos(r * kPi / 180));
      EXPECT_LE(s.lower, exact + 1e-12) << axis.azimuth_deg << " " << axis.elevation_deg << " " << r;
      EXPECT_GE(s.upper, exact - 1e-12) << axis.azimuth_deg << " " << axis.elevation_deg << " " << r;
      EXPECT_NEAR(s.value, exact, std::max(2 * s.error_bound(), 1e-12));
      // The bracket is the band of latitude steps along the cone's edge: about
      // 2 step / r of the cone's solid angle (loose only for tiny cones).
      EXPECT_LT(s.error_bound(), 2.5 * (0.05 / r) * exact);
      EXPECT_LT(std::fabs(s.value - exact), 0.01 * exact);
    }
}

// Acceptance: an eye whose outline lies exactly on the border points gives
// distance 0; points off a meridian outline give the analytic distance.
TEST(EyeMetrics, OutlineDistanceZeroOnTheBorderPoints) {
  // The honeybee's tables without the lateral 270-degree end rows (azimuth
  // 270 is the direction of -90: the point would belong to the frontal side).
  Species bee = honeybee();
  std::vector<BorderPoint> lateral;
  for (const auto& p : bee.lateral.points)
    if (p.azimuth_deg < 270) lateral.push_back(p);
  bee.lateral = make_border_table(lateral, "test", "lateral");
  std::vector<Direction> eye;
  for (const auto& p : bee.lateral.points)
    for (double a = 0; a <= p.azimuth_deg; a += 1.0) eye.push_back({std::min(a, p.azimuth_deg), p.elevation_deg});
  for (const auto& p : bee.lateral.points) eye.push_back({p.azimuth_deg, p.elevation_deg});
  for (const auto& p : bee.frontal.points) {
    eye.push_back({p.azimuth_deg, p.elevation_deg});
    eye.push_back({p.azimuth_deg + 5, p.elevation_deg});
  }
  const EyeOutline outline = eye_outline(eye);
  const OutlineDistances d = border_to_outline_distances(outline, bee.lateral, bee.frontal);
  ASSERT_EQ(d.lateral.distance_deg.size(), bee.lateral.points.size());
  EXPECT_LT(d.lateral.max_deg, 1e-9);
  EXPECT_LT(d.frontal.max_deg, 1e-9);
  EXPECT_LT(d.lateral.rms_deg, 1e-9);

  // A meridian outline at a = 100 (great-circle arcs): a point delta off it at
  // elevation e is asin(cos e sin delta) away; points on it are 0 away.
  std::vector<Direction> meridian;
  for (double e = -60; e <= 60; e += 7.5) meridian.push_back({100, e});
  for (double e : {-50.0, -3.3, 0.0, 21.7, 44.0}) {
    EXPECT_LT(distance_to_polyline_deg({100, e}, meridian), 1e-9);
    for (double delta : {0.5, 3.0, -7.0}) {
      const double expected = std::asin(std::cos(e * kPi / 180) * std::sin(std::fabs(delta) * kPi / 180)) * 180 / kPi;
      EXPECT_NEAR(distance_to_polyline_deg({100 + delta, e}, meridian), expected, 1e-9);
    }
  }
  // Beyond the ends: the distance to the end vertex.
  EXPECT_NEAR(distance_to_polyline_deg({100, 70}, meridian), 10.0, 1e-9);
  EXPECT_NEAR(distance_to_polyline_deg({100, 5}, {{100, 10}}), 5.0, 1e-9);
  EXPECT_THROW(distance_to_polyline_deg({0, 0}, {}), std::invalid_argument);
}

// The outline of the zone-model eye: one point per row and side, lateral
// extremes within one step of the linear border.
TEST(EyeMetrics, OutlineOfTheHoneybeeEye) {
  const auto& eye = honeybee_clean_linear();
  const EyeOutline o = eye_outline(eye);
  std::set<double> rows;
  for (const auto& d : eye) rows.insert(d.elevation_deg);
  EXPECT_EQ(o.lateral.size(), rows.size());
  EXPECT_EQ(o.frontal.size(), rows.size());
  for (std::size_t i = 1; i < o.lateral.size(); ++i) EXPECT_GT(o.lateral[i].elevation_deg, o.lateral[i - 1].elevation_deg);
  const auto d = border_to_outline_distances(o, honeybee().lateral, honeybee().frontal);
  std::printf("honeybee linear: lateral rms %.3f max %.3f, frontal rms %.3f max %.3f deg\n", d.lateral.rms_deg,
              d.lateral.max_deg, d.frontal.rms_deg, d.frontal.max_deg);
  EXPECT_GT(d.lateral.rms_deg, 0.0);
  EXPECT_LT(d.lateral.max_deg, 5.0);  // a row ends within one step (<= 4.6 deg) inside the border
  EXPECT_LT(d.frontal.max_deg, 5.0);
  // Bands: the 10-degree outline has 18 bands at most.
  EXPECT_LE(eye_outline(eye, 10.0).lateral.size(), 18u);
  EXPECT_THROW(eye_outline({}), InputError);
  EXPECT_THROW(eye_outline(eye, -1.0), std::invalid_argument);
  EXPECT_THROW(eye_outline({{NAN, 0}}), InputError);
}

// The quadrant rule reproduces the zone routine's own zones (clean profile).
TEST(EyeMetrics, CountPerZoneMatchesTheZoneRoutine) {
  for (BorderMethod m : {BorderMethod::Linear, BorderMethod::FritschCarlson}) {
    const Eye eye = generate_eye(honeybee(), m, clean_profile());
    const auto n = count_per_zone(directions_of(eye));
    EXPECT_EQ(n, eye.count_per_zone());
    if (m == BorderMethod::Linear) {
      EXPECT_EQ(n[0] + n[1] + n[2] + n[3], 5464u);
      EXPECT_EQ(n, (std::array<std::size_t, 4>{2494, 2338, 350, 282}));
    }
  }
  EXPECT_EQ(zone_of({0, 0}), 1);
  EXPECT_EQ(zone_of({0, -1}), 2);
  EXPECT_EQ(zone_of({-1, -1}), 3);
  EXPECT_EQ(zone_of({-1, 0}), 4);
  EXPECT_EQ(zone_of({359, 5}), 4);  // wrapped to -1
  EXPECT_EQ(zone_of({200, 5}), 1);
  EXPECT_THROW(zone_of({NAN, 0}), InputError);
}

// Acceptance: a band of known density gives that density.
TEST(EyeMetrics, DensityOfAKnownBand) {
  // 10 x 10 points in the bin [20, 30) x [10, 20) and 7 in [-90, -80) x [-90, -80).
  std::vector<Direction> eye;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) eye.push_back({20.5 + i, 10.5 + j});
  for (int i = 0; i < 7; ++i) eye.push_back({-89.5 + i, -85});
  const auto bins = density_map(eye, 10, 10);
  ASSERT_EQ(bins.size(), 36u * 18u);
  double total_sr = 0;
  std::size_t total = 0;
  for (const auto& b : bins) {
    total_sr += b.bin_sr;
    total += b.count;
    if (b.azimuth_min_deg == 20 && b.elevation_min_deg == 10) {
      EXPECT_EQ(b.count, 100u);
      const double sr = 10 * kPi / 180 * (std::sin(20 * kPi / 180) - std::sin(10 * kPi / 180));
      EXPECT_NEAR(b.bin_sr, sr, 1e-15);
      EXPECT_NEAR(b.per_sr, 100 / sr, 1e-9);
    } else if (b.azimuth_min_deg == -90 && b.elevation_min_deg == -90) {
      EXPECT_EQ(b.count, 7u);
    } else {
      EXPECT_EQ(b.count, 0u);
    }
  }
  EXPECT_NEAR(total_sr, 4 * kPi, 1e-12);
  EXPECT_EQ(total, eye.size());

  // A uniform eye: N directions over the sphere have N / 4 pi per steradian in
  // every bin (Fibonacci points: within 6 % in 10 x 10-degree bins away from the poles).
  const int n = 100000;
  for (const auto& b : density_map(fibonacci_sphere(n), 10, 10)) {
    if (b.elevation_min_deg >= -60 && b.elevation_max_deg <= 60) {
      EXPECT_NEAR(b.per_sr, n / (4 * kPi), 0.06 * n / (4 * kPi)) << b.azimuth_min_deg << " " << b.elevation_min_deg;
    }
  }
  // Per FOV solid angle in elevation bands: the full-sphere eye's FOV is the band.
  const auto sphere = fibonacci_sphere(20000);
  const Coverage fov(coverage_cones(sphere));
  for (const auto& b : density_by_elevation(sphere, fov, 30)) {
    EXPECT_NEAR(b.fov_sr, b.band_sr, 1e-6);
    EXPECT_NEAR(b.per_fov_sr, 20000 / (4 * kPi), 0.01 * 20000 / (4 * kPi));
  }
  EXPECT_THROW(density_map(eye, 7, 10), std::invalid_argument);
  EXPECT_THROW(density_by_elevation(eye, fov, 7), std::invalid_argument);
  EXPECT_THROW(density_map({{0, NAN}}), InputError);
}

// Acceptance: two mirror eyes of known extent overlap by the known width.
// Right eye: a 1-degree grid over azimuth [-20, 150] x elevation [-60, 60],
// cones of 1 degree; the left eye is its mirror image.
TEST(EyeMetrics, OverlapOfMirrorEyesHasTheKnownWidth) {
  std::vector<Direction> right;
  for (int i = 0; i <= 120; ++i)
    for (int j = 0; j <= 170; ++j) right.push_back({-20.0 + j, -60.0 + i});
  CoverageOptions o;
  o.fixed_half_angle_deg = 1.0;
  const auto rc = coverage_cones(right, o);
  const auto f = binocular_field(rc, mirror_cones(rc), 10, 1);
  // Equator: the cones of the edge columns reach 1 degree beyond them.
  EXPECT_NEAR(f.equator.overlap_frontal_deg, 42.0, 1e-9);
  EXPECT_NEAR(f.equator.overlap_caudal_deg, 0.0, 1e-9);
  EXPECT_NEAR(f.equator.blind_caudal_deg, 360.0 - 2 * 151.0, 1e-9);
  EXPECT_NEAR(f.equator.blind_frontal_deg, 0.0, 1e-9);
  EXPECT_NEAR(f.equator.right_deg, 170.0 + 2.0, 1e-9);
  // Elevation 30: the edge cone cuts the latitude circle over acos((cos r - sin^2 e) / cos^2 e).
  const double e = 30 * kPi / 180, r = 1.0 * kPi / 180;
  const double w = std::acos((std::cos(r) - std::sin(e) * std::sin(e)) / (std::cos(e) * std::cos(e))) * 180 / kPi;
  const LatitudeWidths& at30 = f.profile[120];
  ASSERT_DOUBLE_EQ(at30.elevation_deg, 30.0);
  EXPECT_NEAR(at30.overlap_frontal_deg, 2 * (20 + w), 1e-9);
  EXPECT_NEAR(at30.blind_caudal_deg, 360 - 2 * (150 + w), 1e-9);
  // Above the eyes: nothing seen.
  EXPECT_NEAR(f.profile[90 + 62].union_deg, 0.0, 1e-12);
  EXPECT_NEAR(f.profile[90 + 62].blind_frontal_deg + f.profile[90 + 62].blind_caudal_deg, 360.0, 1e-9);
  // Solid angles: overlap + union = right + left (inclusion-exclusion), and
  // union + blind = 4 pi, within the brackets.
  EXPECT_NEAR(f.union_sr.value + f.overlap_sr.value, f.right_sr.value + f.left_sr.value, 1e-9);
  EXPECT_NEAR(f.union_sr.value + f.blind_sr.value, 4 * kPi, 1e-9);
  // The right eye is the region [-21, 151] x [-61, 61] up to the cones'
  // rounded corners and scalloped edges: within 0.5 % of the analytic box.
  const double box = (172.0 * kPi / 180) * 2 * std::sin(61.0 * kPi / 180);
  EXPECT_NEAR(f.right_sr.value, box, 0.005 * box);
  ASSERT_EQ(f.bands.size(), 18u);
  double band_sum = 0;
  for (const auto& b : f.bands) band_sum += b.overlap_sr;
  EXPECT_NEAR(band_sum, f.overlap_sr.value, 1e-9);
}

// The coverage rule leaves no holes in the honeybee eye: on every row the
// whole azimuth range between the row's extremes is covered.
TEST(EyeMetrics, HoneybeeCoverageHasNoHoles) {
  const auto& eye = honeybee_clean_linear();
  const auto cones = coverage_cones(eye);
  const Coverage fov(cones, 0.05);
  const EyeOutline o = eye_outline(eye);
  int checked = 0;
  for (std::size_t i = 0; i < o.lateral.size(); ++i) {
    const double e = o.lateral[i].elevation_deg;
    const double eg = std::round(e / 0.05) * 0.05;  // the nearest grid latitude
    if (std::fabs(e - eg) > 1e-9 || std::fabs(e) > 80) continue;
    const double a0 = o.frontal[i].azimuth_deg, a1 = o.lateral[i].azimuth_deg;
    EXPECT_NEAR(fov.width_deg(eg, a0, a1), a1 - a0, 1e-9) << "row " << e;
    ++checked;
  }
  EXPECT_GE(checked, 1);  // the equator at least
  const SolidAngleSr s = fov.solid_angle_sr();
  std::printf("honeybee right eye FOV %.4f sr, bracket [%.4f, %.4f]\n", s.value, s.lower, s.upper);
  EXPECT_GT(s.value, 2 * kPi);
  EXPECT_LT(s.value, 4 * kPi);
  EXPECT_LT(s.error_bound(), 0.01 * s.value);
}

TEST(EyeMetrics, BadInputIsRejected) {
  EXPECT_THROW(coverage_cones({{0, 0}, {1, 0}}), std::invalid_argument);  // fewer than 7 ommatidia
  EXPECT_THROW(coverage_cones({{NAN, 0}}), InputError);
  CoverageOptions o;
  o.fixed_half_angle_deg = 95;
  EXPECT_THROW(coverage_cones({{0, 0}}, o), std::invalid_argument);
  EXPECT_THROW(Coverage({{{0, 0}, 1.0}}, 0.07), std::invalid_argument);
  EXPECT_THROW(Coverage({{{0, 0}, 0.0}}), std::invalid_argument);
  EXPECT_THROW(Coverage({{{0, 0}, 100.0}}), std::invalid_argument);
  EXPECT_THROW(Coverage({{{0, NAN}, 1.0}}), InputError);
  const Coverage c({{{0, 0}, 1.0}});
  EXPECT_THROW(c.width_deg(0.013), std::invalid_argument);
  EXPECT_THROW(c.width_deg(91), std::invalid_argument);
  EXPECT_THROW(c.solid_angle_sr(10, 5), std::invalid_argument);
  EXPECT_THROW(c.width_deg(0, 10, 5), std::invalid_argument);
  EXPECT_THROW(c.united(Coverage({{{0, 0}, 1.0}}, 0.1)), std::invalid_argument);
  EXPECT_THROW(binocular_field({{{0, 0}, 1.0}}, {{{0, 0}, 1.0}}, 7, 1), std::invalid_argument);
}
