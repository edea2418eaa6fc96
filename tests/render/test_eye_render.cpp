// Eyes from `.eye` files: ray origins and directions, eye assignment, the
// agreement with the zone-model path, per-ommatidium acceptance angles, the
// local acceptance rule and the panel image layout. Every expected value is
// computed in the test from the records, the geometry or the sampler.
#include <gtest/gtest.h>
#include <xmmintrin.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <set>

#include "beeview/eyemodel/eye_file.h"
#include "beeview/core/angles.h"
#include "beeview/core/input_error.h"
#include "beeview/render/compound_eye.h"
#include "beeview/render/directions.h"
#include "beeview/render/renderer.h"
#include "agent_util.h"
#include "test_util.h"
#include "scene_util.h"
#include "texture_builder.h"

using namespace beeview;
using namespace beeview::render;
using beeview::eye::EyeFileOmmatidium;

namespace {
using beeview::kPi;
constexpr double kDeg = kPi / 180;

EyeFileOmmatidium record(Eigen::Vector3d p_mm, Eigen::Vector3d axis, double acceptance_deg, double focal_mm) {
  axis.normalize();
  return {{p_mm.x(), p_mm.y(), p_mm.z()}, {axis.x(), axis.y(), axis.z()}, acceptance_deg * kDeg, focal_mm};
}

Eigen::Vector3d dir(double azimuth_deg, double elevation_deg) { return direction_from_angles(azimuth_deg, elevation_deg); }

// A smooth colour function, periodic in u and v (continuous across texture seams).
Rgb smooth(double u, double v) { return beeview::test::smooth_rgb(u, v); }

// The inside of a textured UV sphere of radius r around c (scene_util.h),
// with the smooth texture: the colour is a continuous function of the direction.
Scene inside_sphere(const Eigen::Vector3d& c, double r) {
  return test::inside_sphere(c, r, test::texture_from(256, 256, smooth), TextureFilter::Bilinear);
}

// The plane z = z0, x, y in [-h, h]: black for x < 0, white for x > 0 (untextured).
Scene edge_plane(double z0, double h) {
  SceneBuilder sb;
  const int black = sb.add_material({"black", {0, 0, 0}, -1, TextureWrap::Repeat});
  const int white = sb.add_material({"white", {1, 1, 1}, -1, TextureWrap::Repeat});
  sb.add_mesh({-h, -h, z0, 0, -h, z0, 0, h, z0, -h, h, z0}, {}, {0, 1, 2, 0, 2, 3}, {}, black);
  sb.add_mesh({0, -h, z0, h, -h, z0, h, h, z0, 0, h, z0}, {}, {0, 1, 2, 0, 2, 3}, {}, white);
  return std::move(sb).build(TextureFilter::Bilinear);
}

// A textured plane z = z0 over [-h, h]², uv = ((x + h)/2h, (y + h)/2h), clamped.
Scene textured_plane(double z0, double h) {
  SceneBuilder sb;
  const int t = sb.add_texture(test::texture_from(512, 512, smooth));
  const int m = sb.add_material({"plane", {1, 0, 1}, t, TextureWrap::Clamp});
  sb.add_mesh({-h, -h, z0, h, -h, z0, h, h, z0, -h, h, z0}, {0, 0, 1, 0, 1, 1, 0, 1}, {0, 1, 2, 0, 2, 3},
              {0, 1, 2, 0, 2, 3}, m);
  return std::move(sb).build(TextureFilter::Bilinear);
}

// Directions of a hexagonal lattice of spacing `spacing_rad` around `centre`
// (rings 0..rings), mapped onto the sphere by the exponential map, which keeps
// every distance from the centre exact (other distances change by O(r²)).
std::vector<Eigen::Vector3d> hex_patch(const Eigen::Vector3d& centre, double spacing_rad, int rings) {
  Eigen::Vector3d ex = Eigen::Vector3d::UnitY().cross(centre).normalized();
  if (ex.x() < 0) ex = -ex;  // ex points to +x for the frontal patch
  const Eigen::Vector3d ey = centre.cross(ex).normalized();
  std::vector<Eigen::Vector3d> out;
  for (int q = -rings; q <= rings; ++q)
    for (int r = std::max(-rings, -q - rings); r <= std::min(rings, -q + rings); ++r) {
      const double u = spacing_rad * (q + r / 2.0), v = spacing_rad * r * std::sqrt(3.0) / 2;
      const double rho = std::hypot(u, v);
      out.push_back(rho == 0 ? centre : Eigen::Vector3d(std::cos(rho) * centre + std::sin(rho) * (u / rho * ex + v / rho * ey)));
    }
  return out;
}

// Records of both eyes from right-eye directions (left eye: mirrored), lenses
// 1 mm from the eye centres at x = +-1.3 mm, given acceptance and focal offset.
std::vector<EyeFileOmmatidium> both_eyes(const std::vector<Eigen::Vector3d>& right, double acceptance_deg, double focal_mm) {
  std::vector<EyeFileOmmatidium> out;
  for (int side = 0; side < 2; ++side)
    for (const auto& d : right) {
      const Eigen::Vector3d m = side == 0 ? Eigen::Vector3d(-d.x(), d.y(), d.z()) : d;
      out.push_back(record(Eigen::Vector3d(side == 0 ? -1.3 : 1.3, 0, 0) + 0.5 * m, m, acceptance_deg, focal_mm));
    }
  return out;
}

Pose turned_pose() {
  Pose pose;
  pose.set_position({12.5, -3.25, 7.0});
  pose.set_direction({0.3, 0.2, -1}, {0.1, 1, 0});
  pose.roll(17);
  return pose;
}
}  // namespace

// Every ommatidium's rays start at its focal point, lens - focal_offset x
// axis, scaled to metres and moved and turned with the pose (1e-9 relative,
// double precision); bee_rays (float, relative to the BVH origin) starts
// there too and looks along the posed axis.
TEST(EyeFile, RaysStartAtTheScaledPosedFocalPointsAndFollowTheAxes) {
  const std::vector<EyeFileOmmatidium> records = {
      record({1.6, 0.08, -0.25}, {0.55, 0.07, -0.83}, 2.6, 0.27),
      record({-1.5, -0.3, 0.1}, {-0.9, -0.2, 0.1}, 2.6, 0.2),
      record({0.9, 1.1, -1.2}, {0.1, 0.8, -0.4}, 2.6, 0.0),
      record({-0.4, 0.2, -1.6}, {-0.1, 0.05, -1}, 2.6, 0.31),
  };
  const Pose pose = turned_pose();
  const Scene scene = textured_plane(-2, 1);
  const Renderer renderer(scene);
  for (double scale : {1e-3, 2.5e-3}) {
    const CompoundEye eye = CompoundEye::from_eye_file(records, scale);
    ASSERT_EQ(eye.ommatidia(0).size(), 2u);
    ASSERT_EQ(eye.ommatidia(1).size(), 2u);
    EXPECT_TRUE(eye.has_ommatidium_origins());
    const auto rays = renderer.bee_rays(eye, Sampler(SamplerKind::Disk, 1), pose);
    ASSERT_EQ(rays.ox.size(), 4u);
    // Records in eye order: left (x < 0) then right, each in file order.
    const int order[4] = {1, 3, 0, 2};
    for (int k = 0; k < 4; ++k) {
      const EyeFileOmmatidium& r = records[order[k]];
      const int e = k < 2 ? 0 : 1;
      const std::size_t i = k % 2;
      const Eigen::Vector3d lens(r.position_mm[0], r.position_mm[1], r.position_mm[2]);
      const Eigen::Vector3d axis(r.direction[0], r.direction[1], r.direction[2]);
      const Eigen::Vector3d expected = pose.position() + pose.rotation() * (scale * (lens - r.focal_offset_mm * axis));
      const Eigen::Vector3d got = eye.ray_origin_m(e, i, pose);
      EXPECT_LE((got - expected).norm(), 1e-9 * expected.norm()) << k;
      const Eigen::Vector3d ray_origin = Eigen::Vector3d(rays.ox[k], rays.oy[k], rays.oz[k]) + scene.origin();
      EXPECT_LE((ray_origin - expected).norm(), 1e-6 * (expected - scene.origin()).norm() + 1e-9) << k;
      const Eigen::Vector3d d(rays.dx[k], rays.dy[k], rays.dz[k]);
      EXPECT_LE((d - pose.rotation() * axis).norm(), 1e-6) << k;
      EXPECT_NEAR(eye.ommatidia(e)[i].acceptance_deg, 2.6, 1e-12);
    }
  }
}

// The renderer really starts the rays there: one ray per ommatidium, the
// same direction, lenses 0.5 m apart (scale 1 m per unit) see the texture at
// their own hit points.
TEST(EyeFile, OmmatidiaWithTheSameAxisSeeFromTheirOwnOrigins) {
  const Scene scene = textured_plane(-2, 3);
  Renderer renderer(scene);
  const Eigen::Vector3d axis(0.1, -0.05, -1);
  const std::vector<EyeFileOmmatidium> records = {record({-0.5, 0.2, 0}, axis, 2, 0.25), record({0.7, -0.4, 0}, axis, 2, 0.1)};
  const CompoundEye eye = CompoundEye::from_eye_file(records, 1.0);
  const auto colours = renderer.render(eye, Sampler(SamplerKind::Disk, 1), Pose());
  const Texture tex = test::texture_from(512, 512, smooth);
  for (int e = 0; e < 2; ++e) {
    const Eigen::Vector3d o = eye.ray_origin_m(e, 0, Pose()), d = axis.normalized();
    const Eigen::Vector3d hit = o + (-2 - o.z()) / d.z() * d;
    const Rgb want = tex.sample(static_cast<float>((hit.x() + 3) / 6), static_cast<float>((hit.y() + 3) / 6),
                                TextureFilter::Bilinear, TextureWrap::Clamp);
    EXPECT_NEAR(colours[e].r, want.r, 1e-4) << e;
    EXPECT_NEAR(colours[e].g, want.g, 1e-4) << e;
    EXPECT_NEAR(colours[e].b, want.b, 1e-4) << e;
  }
  EXPECT_GT(std::fabs(colours[0].r - colours[1].r) + std::fabs(colours[0].g - colours[1].g), 0.02);
}

// Lens x < 0: left eye (0), x > 0: right eye (1), file order kept; x == 0
// and a missing eye are errors naming the file, the line and the field.
TEST(EyeFile, LensXSignChoosesTheEyeAndZeroNamesTheLine) {
  test::TempDir dir;
  const std::string path = dir.file("e.eye");
  test::write_text(path, "# two eyes\n\n"
                         "0.5 0 0 1 0 0 0.05 0.1\n"
                         "-0.5 0 0 -1 0 0 0.05 0.1\n"
                         "0.25 0.1 0 0 0 -1 0.05 0.1\n");
  const CompoundEye eye = load_eye_file_eye(path);
  ASSERT_EQ(eye.ommatidia(0).size(), 1u);
  ASSERT_EQ(eye.ommatidia(1).size(), 2u);
  EXPECT_NEAR(eye.ommatidia(0)[0].azimuth_deg, -90, 1e-12);
  EXPECT_NEAR(eye.ommatidia(1)[0].azimuth_deg, 90, 1e-12);
  EXPECT_NEAR(eye.ommatidia(1)[1].azimuth_deg, 0, 1e-12);
  EXPECT_NEAR(eye.ommatidia(1)[1].origin_m.x(), 0.25e-3, 1e-18);
  EXPECT_NEAR(eye.ommatidia(1)[1].origin_m.z(), 0.1e-3, 1e-18);  // focal point 0.1 mm behind the lens (+z)
  EXPECT_FALSE(eye.has_rows());
  EXPECT_EQ(eye.layout(), EyeLayout::Panels);
  EXPECT_THROW(CompoundEye(eye).set_layout(EyeLayout::Rows), InputError);

  test::write_text(path, "# c\n0.5 0 0 1 0 0 0.05 0.1\n\n0 0.3 0 0 0 -1 0.05 0.1\n-0.5 0 0 -1 0 0 0.05 0.1\n");
  try {
    load_eye_file_eye(path);
    ADD_FAILURE() << "x == 0 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.field(), "position_x");
  }
  test::write_text(path, "0.5 0 0 1 0 0 0.05 0.1\n0.6 0 0 1 0 0 0.05 0.1\n");
  try {
    load_eye_file_eye(path);
    ADD_FAILURE() << "one-eyed file accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("left eye"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CompoundEye::from_eye_file({record({1, 0, 0}, {1, 0, 0}, 2, 0), record({-1, 0, 0}, {-1, 0, 0}, 2, 0)}, 0.0),
               InputError);
  EXPECT_THROW(
      CompoundEye::from_eye_file({record({1, 0, 0}, {1, 0, 0}, 2, 0), record({-1, 0, 0}, {-1, 0, 0}, 2, 0)}, NAN),
      InputError);
}

// A .eye export of a zone-model eye (focal points at the eye centres) renders
// the same colours as the zone-model path with the same eye offsets: the two
// paths agree (inside a textured sphere, where colour is continuous in the ray).
TEST(EyeFile, ExportOfTheZoneModelEyeRendersLikeTheZoneModel) {
  std::vector<eye::Direction> dirs;
  for (double a = -30; a <= 170; a += 6.7)
    for (double e = -70; e <= 75; e += 8.3) dirs.push_back({a, e});
  CompoundEye zone(dirs, 2.6);
  zone.set_offset_m(1, {1.3e-3, 0, 0});
  zone.set_offset_m(0, {-1.3e-3, 0, 0});
  // Lenses 1 mm from the eye centres at x = +-1.3 mm, focal offset 1 mm: the rays start at the centres.
  const auto records = eye::eye_file_from_directions(dirs, 2.6, 1.0, 1.0, 2.6);
  const CompoundEye file = CompoundEye::from_eye_file(records, 1e-3);
  ASSERT_EQ(file.ommatidia(0).size(), dirs.size());
  ASSERT_EQ(file.ommatidia(1).size(), dirs.size());
  const Pose pose = turned_pose();
  const Scene scene = inside_sphere(pose.position() + Eigen::Vector3d(0.2, -0.1, 0.3), 5);
  const Renderer renderer(scene);
  const Sampler sampler(SamplerKind::Disk, 53);
  const auto a = renderer.render(zone, sampler, pose), b = renderer.render(file, sampler, pose);
  ASSERT_EQ(a.size(), b.size());
  double worst = 0, spread = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    worst = std::max({worst, static_cast<double>(std::fabs(a[i].r - b[i].r)), static_cast<double>(std::fabs(a[i].g - b[i].g)),
                      static_cast<double>(std::fabs(a[i].b - b[i].b))});
    spread = std::max(spread, static_cast<double>(std::fabs(a[i].r - a[0].r)));
  }
  EXPECT_LE(worst, 1e-5);
  EXPECT_GT(spread, 0.1);  // the ommatidia do see different colours
  // Directions agree too.
  for (int e = 0; e < 2; ++e)
    for (std::size_t i = 0; i < dirs.size(); ++i)
      ASSERT_LE((zone.direction(e, i) - file.direction(e, i)).norm(), 1e-12) << e << " " << i;
}

// Each ommatidium integrates with its own acceptance angle: ommatidia aimed
// 1.5 deg beside a black/white edge see the weighted fraction of their own
// sample rays that land on the white side (computed here from
// sample_directions); wider acceptance = more blur (greyer). Covers the
// eye's shared table (2.6 deg), own tables, and the wide-angle fallback.
TEST(EyeFile, PerOmmatidiumAcceptanceBlursAnEdgeAsPredicted) {
  const Scene scene = edge_plane(-1, 4);  // small: Embree's float hit test is exact to ~1e-6 m here
  Renderer renderer(scene);
  renderer.set_background({1, 0, 0});
  const double acceptances[] = {2.6, 1.0, 4.0, 2.6, 8.0, 60.0};
  std::vector<EyeFileOmmatidium> records;
  for (int side = 0; side < 2; ++side)
    for (double acc : acceptances) {
      // Right eye looks at the white side (+1.5 deg), the left eye at the black side (-1.5 deg).
      const double a = side == 0 ? -1.5 : 1.5;
      records.push_back(record({side == 0 ? -1e-6 : 1e-6, 0, 0}, dir(a, 0), acc, 0));
    }
  const CompoundEye eye = CompoundEye::from_eye_file(records, 1e-3);
  for (SamplerKind kind : {SamplerKind::Disk, SamplerKind::Vogel}) {
    const Sampler sampler(kind, 400);
    const auto colours = renderer.render(eye, sampler, Pose());
    std::vector<double> seen;
    for (int e = 0; e < 2; ++e)
      for (std::size_t i = 0; i < eye.ommatidia(e).size(); ++i) {
        const auto& o = eye.ommatidia(e)[i];
        ASSERT_NEAR(o.acceptance_deg, acceptances[i], 1e-12);
        const Eigen::Vector3d origin = eye.ray_origin_m(e, i, Pose());
        const auto sd = sample_directions(sampler, o.azimuth_deg, o.elevation_deg, o.acceptance_deg, e == 0);
        double white = 0, miss = 0;
        for (std::size_t k = 0; k < sd.size(); ++k) {
          if (!(sd[k].z() < 0)) {
            miss += sampler.weights()[k];
            continue;
          }
          const Eigen::Vector3d hit = origin + (-1 - origin.z()) / sd[k].z() * sd[k];
          if (std::fabs(hit.x()) > 4 || std::fabs(hit.y()) > 4) miss += sampler.weights()[k];
          else if (hit.x() > 0) white += sampler.weights()[k];
        }
        const Rgb c = colours[(e == 0 ? 0 : eye.ommatidia(0).size()) + i];
        EXPECT_NEAR(c.g, white, 2e-5) << to_string(kind) << " eye " << e << " acc " << o.acceptance_deg;
        EXPECT_NEAR(c.r, white + miss, 2e-5) << to_string(kind) << " eye " << e << " acc " << o.acceptance_deg;
        seen.push_back(c.g);
      }
    // Right eye (white side): 1 deg sharper (whiter) than 2.6, than 4, than 8; left eye mirrored.
    const std::size_t r = std::size(acceptances);
    EXPECT_GT(seen[r + 1], seen[r + 0] + 0.01);
    EXPECT_GT(seen[r + 0], seen[r + 2] + 0.01);
    EXPECT_GT(seen[r + 2], seen[r + 4] + 0.01);
    EXPECT_LT(seen[1], seen[0] - 0.01);
    EXPECT_NEAR(seen[0] + seen[r], 1.0, 1e-5);  // mirror images of each other
    // The continuous acceptance function: a Gaussian of FWHM Δρ truncated at
    // r = Δρ; an edge 1.5 deg beside the axis leaves the fraction of its mass
    // with x > -1.5 deg on the white side (tangent-plane integral, 0.01 deg grid).
    for (std::size_t i = 0; i < 3; ++i) {
      const double fwhm = acceptances[i], step = 0.01;
      double in = 0, all = 0;
      for (double x = -fwhm + step / 2; x < fwhm; x += step)
        for (double y = -fwhm + step / 2; y < fwhm; y += step) {
          const double rr = x * x + y * y;
          if (rr > fwhm * fwhm) continue;
          const double w = std::exp(-4 * std::log(2.0) * rr / (fwhm * fwhm));
          all += w;
          if (x > -1.5) in += w;
        }
      EXPECT_NEAR(seen[r + i], in / all, 0.01) << to_string(kind) << " " << fwhm;
    }
  }
  // An ommatidium whose angle is not the eye's first gets its own table: the
  // same colour as with the eye's shared table.
  std::vector<EyeFileOmmatidium> swapped = records;
  std::swap(swapped[6], swapped[7]), std::swap(swapped[0], swapped[1]);  // 1.0 deg first in both eyes
  const CompoundEye other = CompoundEye::from_eye_file(swapped, 1e-3);
  const Sampler sampler(SamplerKind::Disk, 441);
  const auto a = renderer.render(eye, sampler, Pose()), b = renderer.render(other, sampler, Pose());
  EXPECT_NEAR(a[6].g, b[7].g, 1e-6);  // right eye, 2.6 deg: shared table in `eye`, own table in `other`
  EXPECT_NEAR(a[7].g, b[6].g, 1e-6);  // right eye, 1.0 deg: own table in `eye`, shared in `other`
  EXPECT_NEAR(a[0].g, b[1].g, 1e-6);
}

// The local rule on a regular hexagonal lattice of spacing Δφ = 2 deg around
// the front: interior ommatidia have Δφ_i = Δφ (the centre exactly), every
// ommatidium gets k Δφ_i, and the frontal one exactly the reference value.
TEST(LocalAcceptance, RegularLatticeGivesKTimesSpacingAndExactlyTheReferenceInFront) {
  const double spacing = 2 * kDeg;
  const auto right = hex_patch(Eigen::Vector3d(0, 0, -1), spacing, 6);
  CompoundEye eye = CompoundEye::from_eye_file(both_eyes(right, 2.6, 0.25), 1e-3);
  const LocalAcceptance la = apply_local_acceptance(eye, 2.6);
  EXPECT_LE(angle_between_rad(eye.direction(1, la.reference_index), {0, 0, -1}), 1e-12);
  EXPECT_NEAR(la.reference_spacing_deg, 2.0, 1e-9);  // exponential map: distances from the centre are exact
  EXPECT_NEAR(la.k, 1.3, 1e-9);
  EXPECT_EQ(eye.ommatidia(1)[la.reference_index].acceptance_deg, 2.6);
  const auto& phi = eye.interommatidial_angles_deg(1);
  int interior = 0;
  for (int e = 0; e < 2; ++e)
    for (std::size_t i = 0; i < right.size(); ++i) {
      const double acc = eye.ommatidia(e)[i].acceptance_deg;
      EXPECT_NEAR(acc, la.k * eye.interommatidial_angles_deg(e)[i], 1e-12);
      if (angle_between_rad(right[i], {0, 0, -1}) < 3.5 * spacing) {  // all 6 neighbours inside, little map distortion
        EXPECT_NEAR(phi[i], 2.0, 0.01) << i;
        EXPECT_NEAR(acc, 2.6, 0.013) << i;
        ++interior;
      }
    }
  EXPECT_GE(interior, 2 * 37);
  // Border ommatidia have neighbours on one side only: larger Δφ_i, larger Δρ_i.
  EXPECT_GT(la.max_acceptance_deg, 2.6 * 1.1);
  // Mirror image: the left eye's frontal ommatidium gets the same value.
  EXPECT_NEAR(eye.ommatidia(0)[la.reference_index].acceptance_deg, 2.6, 1e-12);
  EXPECT_THROW(apply_local_acceptance(eye, 0), InputError);
  EXPECT_THROW(apply_local_acceptance(eye, 180), InputError);
}

// The same rule on the zone-model eye: its (0, 0) ommatidium is the reference
// (exactly the species' 2.6 deg), and the renderer traces k Δφ_i cones.
TEST(LocalAcceptance, ZoneModelEyeIsCalibratedAtItsFrontalOmmatidium) {
  const auto dirs = eye::load_ommatidia_csv(std::string(BEEVIEW_TEST_DATA_DIR) + "/ommatidia_reference_linear.csv");
  CompoundEye eye(dirs, 2.6);
  const LocalAcceptance la = apply_local_acceptance(eye, 2.6);
  const auto& ref = eye.ommatidia(1)[la.reference_index];
  EXPECT_EQ(ref.azimuth_deg, dirs[la.reference_index].azimuth_deg);
  EXPECT_LE(std::hypot(ref.azimuth_deg, ref.elevation_deg), 1e-6);
  EXPECT_EQ(ref.acceptance_deg, 2.6);
  EXPECT_EQ(eye.ommatidia(0)[la.reference_index].acceptance_deg, 2.6);
  std::set<double> distinct;
  for (const auto& o : eye.ommatidia(1)) distinct.insert(o.acceptance_deg);
  EXPECT_GT(distinct.size(), 100u);
  // The renderer's sample rays of an ommatidium span its own cone (disk: radius Δρ_i).
  const Scene scene = textured_plane(-2, 1);
  const Renderer renderer(scene);
  const Sampler sampler(SamplerKind::Disk, 441);
  const auto rays = renderer.bee_rays(eye, sampler, Pose());
  const std::size_t n = sampler.sample_count();
  for (std::size_t i : {std::size_t{0}, la.reference_index, eye.ommatidia(1).size() - 1}) {
    const std::size_t at = (eye.ommatidia(0).size() + i) * n;
    double widest = 0;
    for (std::size_t k = 0; k < n; ++k)
      widest = std::max(widest, angle_between_rad(Eigen::Vector3d(rays.dx[at + k], rays.dy[at + k], rays.dz[at + k]),
                                                  eye.direction(1, i)));
    const double expected = eye.ommatidia(1)[i].acceptance_deg * (1 - 1.0 / 21) * kDeg;  // outermost ring of the 21 x 21 disk grid
    EXPECT_NEAR(widest, expected, 2e-3 * expected + 1e-6) << i;
  }
}

// The neighbour search agrees with brute force on 13 000 ommatidia (both
// eyes). (Its speed belongs in a benchmark, not in a unit test: a 0.2 s bound
// here failed under the sanitizers, at 2.7 s.)
TEST(LocalAcceptance, NeighbourSearchMatchesBruteForceFor13000Ommatidia) {
  // A Fibonacci sphere of 13 000 points, jittered; the halves x < 0 and x > 0 are the eyes.
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 0.3);
  const int n = 13000;
  std::vector<EyeFileOmmatidium> records;
  for (int i = 0; i < n; ++i) {
    const double y = 1 - 2 * (i + 0.5) / n, rr = std::sqrt(1 - y * y), phi = i * kPi * (3 - std::sqrt(5.0));
    const double jitter = 2 * kPi / std::sqrt(n) * 0.1;
    Eigen::Vector3d d(rr * std::cos(phi + g(rng) * jitter), y, rr * std::sin(phi + g(rng) * jitter));
    if (d.x() == 0) d.x() = 1e-9;
    records.push_back(record(d, d, 2.6, 0));
  }
  const CompoundEye eye = CompoundEye::from_eye_file(records, 1e-3);
  const auto& left = eye.interommatidial_angles_deg(0);
  const auto& right = eye.interommatidial_angles_deg(1);
  EXPECT_EQ(left.size() + right.size(), static_cast<std::size_t>(n));
  // Brute force for 300 ommatidia of the right eye.
  const std::size_t m = eye.ommatidia(1).size();
  for (std::size_t i = 0; i < m; i += m / 300) {
    std::vector<double> a;
    for (std::size_t j = 0; j < m; ++j)
      if (j != i) a.push_back(angle_between_rad(eye.direction(1, i), eye.direction(1, j)));
    std::partial_sort(a.begin(), a.begin() + 6, a.end());
    const double mean = (a[0] + a[1] + a[2] + a[3] + a[4] + a[5]) / 6 / kDeg;
    ASSERT_NEAR(right[i], mean, 1e-12) << i;
  }
  // (The nearest-neighbour index itself is tested against brute force in
  // EyeMetrics.DirectionIndexMatchesBruteForce.)
}

// Panels layout: every ommatidium's own colour is at the pixel of its own
// direction; the left eye's panel is left of the right eye's; the gap and the
// corners (outside both eyes) are black; equal-area: the pixels per
// ommatidium of an evenly spaced eye vary little (also near the poles).
TEST(EyeLayout, PanelsPaintEveryOmmatidiumAtItsOwnDirection) {
  const CompoundEye eye = load_eye_file_eye(test::data_path("data/eyes/1000-equidistant.eye"));
  ASSERT_EQ(eye.size(), 1000u);
  std::vector<Rgb> colours;
  for (std::size_t k = 0; k < eye.size(); ++k)
    colours.push_back({static_cast<float>((k % 10 + 1) / 11.0), static_cast<float>((k / 10 % 10 + 1) / 11.0),
                       static_cast<float>((k / 100 + 1) / 11.0)});
  for (int s : {4, 7}) {
    const Image img = eye.paint(colours, s);
    EXPECT_EQ(img.width(), eye.image_width(s));
    EXPECT_EQ(img.height(), eye.image_height(s));
    std::size_t k = 0;
    int max_left_x = 0, min_right_x = 1 << 30;
    for (int e = 0; e < 2; ++e)
      for (std::size_t i = 0; i < eye.ommatidia(e).size(); ++i, ++k) {
        int x, y;
        eye.pixel(e, i, s, x, y);
        ASSERT_EQ(img.at(x, y, 0), colours[k].r) << e << " " << i;
        ASSERT_EQ(img.at(x, y, 1), colours[k].g) << e << " " << i;
        ASSERT_EQ(img.at(x, y, 2), colours[k].b) << e << " " << i;
        if (e == 0) max_left_x = std::max(max_left_x, x);
        else min_right_x = std::min(min_right_x, x);
      }
    EXPECT_GE(min_right_x - max_left_x, 2 * s);
    int black_columns = 0;  // the gap between the panels
    for (int x = max_left_x + 1; x < min_right_x; ++x) {
      bool black = true;
      for (int y = 0; y < img.height(); ++y) black = black && img.at(x, y, 0) + img.at(x, y, 1) + img.at(x, y, 2) == 0;
      black_columns += black;
    }
    EXPECT_GE(black_columns, 2 * s);
    for (auto [x, y] : {std::pair{0, 0}, {img.width() - 1, 0}, {0, img.height() - 1}, {img.width() - 1, img.height() - 1}})
      EXPECT_EQ(img.at(x, y, 0) + img.at(x, y, 1) + img.at(x, y, 2), 0.0f);
    // Scale: s pixels per median interommatidial angle (about 6.4 deg for 1000 axes on a sphere).
    std::vector<double> phi = eye.interommatidial_angles_deg(1);
    std::nth_element(phi.begin(), phi.begin() + phi.size() / 2, phi.end());
    EXPECT_NEAR(img.height(), 180 / phi[phi.size() / 2] * s, 0.12 * img.height());
    // Pixels per ommatidium (by colour): within a factor 2.2 of the median everywhere.
    std::vector<int> count(eye.size(), 0);
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) {
        const int a = static_cast<int>(std::lround(img.at(x, y, 0) * 11)) - 1;
        const int b = static_cast<int>(std::lround(img.at(x, y, 1) * 11)) - 1;
        const int c = static_cast<int>(std::lround(img.at(x, y, 2) * 11)) - 1;
        if (a >= 0) ++count[a + 10 * b + 100 * c];
      }
    // Interior ommatidia (more than 2 spacings from the eyes' border, the
    // plane x = 0): equirectangular panels would give them 1/cos(e), up to 4x.
    std::vector<int> interior;
    std::size_t k2 = 0;
    for (int e = 0; e < 2; ++e)
      for (std::size_t i = 0; i < eye.ommatidia(e).size(); ++i, ++k2)
        if (std::fabs(eye.direction(e, i).x()) > std::sin(2 * phi[phi.size() / 2] * kDeg)) interior.push_back(count[k2]);
    ASSERT_GT(interior.size(), 400u);
    std::sort(interior.begin(), interior.end());
    const double med = interior[interior.size() / 2];
    RecordProperty("pixels_min_median_max", std::to_string(interior.front()) + " " + std::to_string(med) + " " +
                                                std::to_string(interior.back()));
    EXPECT_GT(interior.front(), med / 1.6) << s;
    EXPECT_LT(interior.back(), med * 1.6) << s;
  }
}

// Agent output of a .eye eye: one record per ommatidium, azimuth/elevation
// from the axes with dir = (cos e sin a, sin e, -cos e cos a), and the axes
// in the world frame: for the default pose (looking along -z) the file's
// axes, for a turned pose those turned by it.
TEST(EyeFile, AgentOutputGivesTheAxesAnglesPerOmmatidium) {
  const Eigen::Vector3d axes[3] = {dir(33.5, 4.25), dir(-120.75, -60.5), dir(170, 80)};
  const std::vector<EyeFileOmmatidium> records = {record({1, 0, 0}, axes[0], 2.6, 0.2),
                                                  record({-1, 0, 0}, axes[1], 2.6, 0.2),
                                                  record({2, 0, 0}, axes[2], 2.6, 0.2)};
  const CompoundEye eye = CompoundEye::from_eye_file(records);
  const std::vector<Rgb> colours = {{0.25f, 0.5f, 0.75f}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<test::AgentRecord> rows = test::parse_agent_csv(agent_csv(eye, colours, Pose()));
  ASSERT_EQ(rows.size(), 3u);
  const double expected[3][4] = {{0, 0, -120.75, -60.5}, {1, 0, 33.5, 4.25}, {1, 1, 170, 80}};
  const int axis_of_row[3] = {1, 0, 2};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(rows[k][0], expected[k][0]);
    EXPECT_EQ(rows[k][1], expected[k][1]);
    EXPECT_NEAR(rows[k][2], expected[k][2], 1e-9);
    EXPECT_NEAR(rows[k][3], expected[k][3], 1e-9);
    const Eigen::Vector3d a = axes[axis_of_row[k]].normalized();
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(rows[k][7 + c], a[c], 1e-6) << k;
  }
  Pose turned;
  const Eigen::Vector3d forward(-0.2, 0.9, 0.4);
  turned.set_direction(forward);
  const std::vector<test::AgentRecord> t = test::parse_agent_csv(agent_csv(eye, colours, turned));
  const Eigen::Vector3d first = test::look_rotation(forward) * axes[1].normalized();
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(t[0][7 + c], first[c], 1e-6);
  EXPECT_EQ(test::expect_agent_directions(t, test::look_rotation(forward)), 3u);
  EXPECT_EQ(agent_npy(eye, colours, turned).size() % 8, 0u);
}

// The kernels trace with flush-to-zero and denormals-are-zero on, and give the
// calling thread its floating-point mode back: a Python interpreter or an
// agent's own arithmetic after a render still sees denormals.
TEST(Render, RenderingLeavesTheCallersFloatingPointModeAsItWas) {
  const Scene scene = textured_plane(-2, 3);
  const Renderer renderer(scene);
  // Enough ommatidia that the calling thread takes part in the parallel work.
  std::vector<beeview::eye::Direction> dirs;
  for (int a = -80; a <= 80; a += 2)
    for (int e = -60; e <= 60; e += 2) dirs.push_back({static_cast<double>(a), static_cast<double>(e)});
  const CompoundEye eye(dirs, 2.6);
  constexpr unsigned int kModeBits = ~0x3Fu;  // the low six bits are sticky exception flags, not the mode
  const unsigned int before = _mm_getcsr() & kModeBits;
  ASSERT_EQ(before & (_MM_FLUSH_ZERO_ON | 0x0040u), 0u) << "the test starts with denormals on";
  renderer.render(eye, Sampler(SamplerKind::Disk, 1), Pose());
  renderer.bee_rays(eye, Sampler(SamplerKind::Disk, 1), Pose());  // what the benchmarks trace
  PinholeCamera camera;
  camera.width = camera.height = 8;
  renderer.render(camera, Pose());
  EXPECT_EQ(_mm_getcsr() & kModeBits, before);
  volatile double tiny = 1e-310;  // a denormal double
  EXPECT_GT(tiny * 1.0, 0.0) << "denormals flushed to zero after a render";
}
