// Terrain scenes from GeoTIFFs the tests write with GDAL: heights, places,
// holes and the orthophoto checked against analytic surfaces and patterns.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "beeview/core/input_error.h"
#include "beeview/render/renderer.h"
#include "beeview/terrain/crs.h"
#include "beeview/terrain/demo_site.h"
#include "beeview/terrain/terrain.h"
#include "test_util.h"

using namespace beeview;
using namespace beeview::terrain;

namespace {

// A site in EPSG:25832 (UTM 32N) near Marburg: n x n posts of `post_m`.
constexpr double kE0 = 491000, kN0 = 5629000;

// z = a + b dx + c dy over the map offsets from (kE0, kN0).
double tilted(double x, double y) { return 210 + 0.05 * (x - kE0) - 0.03 * (y - kN0); }

RasterSpec dem_spec(int n, double post_m, std::optional<double> nodata = std::nullopt) {
  RasterSpec s;
  s.width = s.height = n;
  s.geotransform = {kE0 - n * post_m / 2, post_m, 0, kN0 + n * post_m / 2, 0, -post_m};
  s.crs = "EPSG:25832";
  s.nodata = nodata;
  return s;
}

void write_dem(const std::string& path, const RasterSpec& s, double (*f)(double, double)) {
  write_geotiff(path, s, [&](int r, double* v) {
    for (int c = 0; c < s.width; ++c) {
      const auto& g = s.geotransform;
      const double x = g[0] + (c + 0.5) * g[1] + (r + 0.5) * g[2], y = g[3] + (c + 0.5) * g[4] + (r + 0.5) * g[5];
      v[c] = f(x, y);
    }
  });
}

// Scene point -> map coordinates (EPSG:25832) and ellipsoidal height.
struct MapPoint {
  double x, y, h;
};
MapPoint to_map(const geo::GeoReference& g, const Eigen::Vector3d& p) {
  const geo::LatLonHeight lla = g.lla_from_scene(p);
  double x = lla.lon_deg, y = lla.lat_deg, h = lla.height_m;
  const CrsTransform t(Crs::wgs84_3d(), Crs::from_user_input("EPSG:25832", "", ""), "", "");
  EXPECT_TRUE(t.transform(1, &x, &y, &h));
  return {x, y, h};
}

// The hit point straight below scene point (x, z), from 1 km up.
std::optional<Eigen::Vector3d> ground_below(const render::Scene& s, double x, double z) {
  const Eigen::Vector3d top(x, 1000, z);
  const auto d = s.distance(top, {0, -1, 0});
  if (!d) return std::nullopt;
  return top - *d * Eigen::Vector3d::UnitY();
}

}  // namespace

TEST(Terrain, HitHeightsFollowATiltedPlaneInUtm) {
  // 121 x 121 posts of 2 m in EPSG:25832, heights of a tilted plane. Cells
  // are planar in map coordinates, so a vertical ray's hit, taken back to
  // map coordinates, lies on the plane to float rounding and the map's
  // curvature at this scale (well under 1 mm). The scene frame is ENU at
  // the centre: the centre post is at the origin.
  test::TempDir dir;
  write_dem(dir.file("dem.tif"), dem_spec(121, 2.0), tilted);
  const Terrain t = load_terrain({dir.file("dem.tif"), std::nullopt, 257});
  EXPECT_EQ(t.info.valid_posts, 121u * 121u);
  EXPECT_EQ(t.info.grid_patches, 1u);
  EXPECT_EQ(t.info.mesh_patches, 0u);
  EXPECT_NEAR(t.info.origin.height_m, tilted(kE0, kN0), 1e-9);  // post (60, 60) is the centre
  double worst = 0;
  int hits = 0;
  for (int i = -5; i <= 5; ++i)
    for (int j = -5; j <= 5; ++j) {
      const double x = 21.3 * i + 0.37, z = 20.9 * j - 0.21;
      const auto p = ground_below(t.scene, x, z);
      ASSERT_TRUE(p) << x << "," << z;
      const MapPoint m = to_map(t.georef, *p);
      worst = std::max(worst, std::fabs(m.h - tilted(m.x, m.y)));
      ++hits;
    }
  EXPECT_EQ(hits, 121);
  EXPECT_LT(worst, 1e-3);
  // East is +x, north is -z: the plane rises 0.05 per metre east.
  const auto a = ground_below(t.scene, -50, 0), b = ground_below(t.scene, 50, 0);
  ASSERT_TRUE(a && b);
  EXPECT_NEAR((b->y() - a->y()) / 100, 0.05, 1e-3);
}

TEST(Terrain, RotatedGeotransformsPlacePostsWhereTheyAre) {
  // The same plane on a grid rotated by 30 degrees: heights still match the
  // plane at the map coordinates of each hit.
  test::TempDir dir;
  RasterSpec s = dem_spec(81, 2.0);
  const double a = 30 * M_PI / 180, cs = std::cos(a), sn = std::sin(a);
  s.geotransform = {kE0 - 80, 2 * cs, 2 * sn, kN0 + 80, 2 * sn, -2 * cs};
  write_dem(dir.file("dem.tif"), s, tilted);
  const Terrain t = load_terrain({dir.file("dem.tif"), std::nullopt, 257});
  EXPECT_TRUE(t.info.dem.rotated);
  double worst = 0;
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j) {
      const auto p = ground_below(t.scene, 10.0 * i, 10.0 * j);
      ASSERT_TRUE(p);
      const MapPoint m = to_map(t.georef, *p);
      worst = std::max(worst, std::fabs(m.h - tilted(m.x, m.y)));
    }
  EXPECT_LT(worst, 1e-3);
}

TEST(Terrain, NodataCellsAreHolesWithoutWalls) {
  // A 10 x 10 post square of nodata in the middle: rays down through it
  // see nothing (no fill, no floor); an oblique ray into the hole passes
  // below the surface without meeting a wall; around it, the terrain.
  test::TempDir dir;
  const RasterSpec s = dem_spec(101, 1.0, -9999.0);
  write_geotiff(dir.file("dem.tif"), s, [&](int r, double* v) {
    for (int c = 0; c < s.width; ++c) v[c] = (r >= 45 && r < 55 && c >= 45 && c < 55) ? -9999.0 : 200.0;
  });
  const Terrain t = load_terrain({dir.file("dem.tif"), std::nullopt, 33});
  EXPECT_EQ(t.info.nodata_posts, 100u);
  EXPECT_GT(t.info.mesh_patches, 0u);
  EXPECT_FALSE(ground_below(t.scene, 0.0, 0.0));
  EXPECT_FALSE(ground_below(t.scene, 3.2, -2.7));
  ASSERT_TRUE(ground_below(t.scene, 20.0, 0.0));
  EXPECT_NEAR(ground_below(t.scene, 20.0, 0.0)->y(), 0.0, 0.01);
  // From 2 m above the hole's centre, 45 degrees down towards +x: it enters
  // the hole at x = 2 and goes on below the surface.
  EXPECT_FALSE(t.scene.distance({0, 2, 0}, {1, -1, 0}));
  // The same ray from a point over solid ground hits it.
  ASSERT_TRUE(t.scene.distance({20, 2, 0}, {1, -1, 0}));
  EXPECT_NEAR(*t.scene.distance({20, 2, 0}, {1, -1, 0}), 2 * std::sqrt(2.0), 0.01);
}

TEST(Terrain, OrthophotoInAnotherCrsLandsWhereTheGeometryPutsIt) {
  // A flat DEM in EPSG:25832 and a checkerboard orthophoto in EPSG:4326
  // (cells of 1e-4 degree). Looking straight down, each pixel's colour is
  // the checker cell of the longitude and latitude of its ray's hit point.
  test::TempDir dir;
  write_dem(dir.file("dem.tif"), dem_spec(201, 1.0), [](double, double) { return 180.0; });
  const geo::LatLonHeight c = lla_from_crs(Crs::from_user_input("EPSG:25832", "", ""), kE0, kN0, 0, "", "");
  RasterSpec o;
  o.width = o.height = 400;
  o.bands = 3;
  o.byte = true;
  const double px = 1e-5;  // degrees per pixel; checker cells of 10 pixels
  o.geotransform = {c.lon_deg - 200 * px, px, 0, c.lat_deg + 200 * px, 0, -px};
  o.crs = "EPSG:4326";
  auto cell = [&](double lon, double lat) {
    return (static_cast<long>(std::floor((lon - o.geotransform[0]) / (10 * px))) +
            static_cast<long>(std::floor((o.geotransform[3] - lat) / (10 * px)))) & 1;
  };
  write_geotiff(dir.file("ortho.tif"), o, [&](int r, double* v) {
    for (int k = 0; k < o.width; ++k) {
      const double lon = o.geotransform[0] + (k + 0.5) * px, lat = o.geotransform[3] - (r + 0.5) * px;
      const double val = cell(lon, lat) ? 230 : 20;
      v[3 * k] = val, v[3 * k + 1] = val, v[3 * k + 2] = val;
    }
  });
  const Terrain t = load_terrain({dir.file("dem.tif"), dir.file("ortho.tif"), 257});
  ASSERT_TRUE(t.info.ortho);
  EXPECT_EQ(t.info.ortho->crs_code, "EPSG:4326");
  EXPECT_GT(t.info.ortho_coverage, 0.99);  // 201 m of DEM inside ~280 x 440 m of photo
  render::Renderer r(t.scene);
  render::PinholeCamera cam;
  cam.width = cam.height = 120;
  cam.vfov_deg = 60;
  render::Pose pose;
  pose.set_position({0, 60, 0});
  pose.set_direction({0, -1, 0}, {0, 0, -1});
  const render::Image img = r.render(cam, pose);
  int checked = 0, right = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Eigen::Vector3d d = pose.rotation() * cam.direction(x, y);
      const auto dist = t.scene.distance(pose.position(), d);
      ASSERT_TRUE(dist);
      const geo::LatLonHeight p = t.georef.lla_from_scene(pose.position() + *dist * d);
      // Away from the cell edges (1.5 pixels of the photo).
      const double fx = std::fmod((p.lon_deg - o.geotransform[0]) / (10 * px), 1.0);
      const double fy = std::fmod((o.geotransform[3] - p.lat_deg) / (10 * px), 1.0);
      if (std::min({fx, 1 - fx, fy, 1 - fy}) < 0.15) continue;
      ++checked;
      const float want = cell(p.lon_deg, p.lat_deg) ? 230 / 255.0f : 20 / 255.0f;
      right += std::fabs(img.at(x, y, 0) - want) < 1e-3f;
    }
  EXPECT_GT(checked, 4000);
  EXPECT_EQ(right, checked);
}

TEST(Terrain, BadRastersAreRefusedWithExactMessages) {
  test::TempDir dir;
  // No CRS.
  RasterSpec s = dem_spec(8, 1.0);
  s.crs = "";
  write_dem(dir.file("nocrs.tif"), s, tilted);
  EXPECT_EQ(test::error_message([&] { inspect_terrain({dir.file("nocrs.tif"), std::nullopt, 257}); }),
            dir.file("nocrs.tif") +
                ": CRS: the raster has no coordinate reference system; declare it, e.g. gdal_edit.py -a_srs "
                "EPSG:25832 nocrs.tif");
  // No geotransform.
  s = dem_spec(8, 1.0);
  s.with_geotransform = false;
  write_dem(dir.file("nogt.tif"), s, tilted);
  EXPECT_EQ(test::error_message([&] { inspect_terrain({dir.file("nogt.tif"), std::nullopt, 257}); }),
            dir.file("nogt.tif") +
                ": geotransform: the raster has no geotransform, so its pixels have no place on the ground; add one, "
                "e.g. gdal_edit.py -a_ullr ULX ULY LRX LRY");
  // All nodata.
  s = dem_spec(8, 1.0, -9999.0);
  write_dem(dir.file("empty.tif"), s, [](double, double) { return -9999.0; });
  EXPECT_EQ(test::error_message([&] { load_terrain({dir.file("empty.tif"), std::nullopt, 257}); }),
            dir.file("empty.tif") + ": band 1: every post is nodata: the DEM has no heights");
  // An orthophoto 10 km away.
  write_dem(dir.file("dem.tif"), dem_spec(8, 1.0), tilted);
  RasterSpec o = dem_spec(8, 1.0);
  o.geotransform[0] += 10000;
  o.bands = 3;
  o.byte = true;
  write_geotiff(dir.file("far.tif"), o, [](int, double* v) { std::fill(v, v + 24, 100.0); });
  const std::string msg = test::error_message([&] { inspect_terrain({dir.file("dem.tif"), dir.file("far.tif"), 257}); });
  EXPECT_EQ(msg.rfind(dir.file("far.tif") + ": extent: the orthophoto does not overlap the DEM " + dir.file("dem.tif") +
                          ": it covers x 500996..501004, y 5628996..5629004 in ETRS89 / UTM zone 32N",
                      0),
            0u)
      << msg;
  // Not a raster at all.
  test::write_text(dir.file("text.tif"), "not a tiff");
  const InputError e = test::input_error_of([&] { inspect_terrain({dir.file("text.tif"), std::nullopt, 257}); });
  EXPECT_EQ(e.file(), dir.file("text.tif"));
  EXPECT_EQ(e.reason().rfind("GDAL cannot read it as a raster", 0), 0u) << e.reason();
}

TEST(Terrain, CrsPositionsAgreeWithGeodeticOnes) {
  // A point given in EPSG:32632 (WGS 84 / UTM 32N) through PROJ and the
  // same point through GeographicLib's UTM agree to 1e-6 m. (EPSG:25832 is
  // on GRS80, whose flattening moves northings by ~0.1 mm.)
  const geo::LatLonHeight p = lla_from_crs(Crs::from_user_input("EPSG:32632", "", ""), 491234.5, 5629876.5, 250, "", "");
  const geo::UtmPosition u = geo::utm_from_lla(p.lat_deg, p.lon_deg, 32);
  EXPECT_NEAR(u.easting_m, 491234.5, 1e-6);
  EXPECT_NEAR(u.northing_m, 5629876.5, 1e-6);
  EXPECT_DOUBLE_EQ(p.height_m, 250);
  EXPECT_EQ(test::error_message([] { Crs::from_user_input("EPSG:999999", "", "--at-crs"); })
                .rfind("--at-crs: unknown coordinate reference system 'EPSG:999999'", 0),
            0u);
}

TEST(Terrain, AVerticalCrsIsHonouredAndItsAbsenceSaid) {
  // The same flat DEM of 100 m, once in WGS 84 / UTM 32N + EGM96 height
  // (EPSG:32632+5773: orthometric heights, which PROJ converts with the
  // EGM96 geoid: about +48.2 m near Marburg, as gdaltransform says) and once
  // without a vertical CRS (heights taken as ellipsoidal, and said so).
  test::TempDir dir;
  RasterSpec s = dem_spec(21, 5.0);
  s.crs = "EPSG:32632+5773";
  write_dem(dir.file("egm96.tif"), s, [](double, double) { return 100.0; });
  s.crs = "EPSG:32632";
  write_dem(dir.file("plain.tif"), s, [](double, double) { return 100.0; });
  const TerrainInfo with = inspect_terrain({dir.file("egm96.tif"), std::nullopt, 257});
  const TerrainInfo without = inspect_terrain({dir.file("plain.tif"), std::nullopt, 257});
  EXPECT_EQ(with.dem.vertical_crs, "EGM96 height");
  EXPECT_NEAR(with.origin.height_m, 148.2, 0.3);
  EXPECT_EQ(with.heights, "heights in EGM96 height, converted to ellipsoidal (WGS 84) by PROJ");
  EXPECT_DOUBLE_EQ(without.origin.height_m, 100.0);
  EXPECT_EQ(without.heights.rfind("heights taken as ellipsoidal (WGS 84): the DEM declares no vertical CRS", 0), 0u);
  // The scene is the same terrain either way (ENU at its own centre).
  const Terrain a = load_terrain({dir.file("egm96.tif"), std::nullopt, 257});
  ASSERT_TRUE(ground_below(a.scene, 10, 10));
  EXPECT_NEAR(ground_below(a.scene, 10, 10)->y(), 0.0, 1e-3);
}

// Found by fuzzing load_terrain (tests/fuzz/fuzz_terrain.cpp): a height of
// -3.4e38 (an undeclared nodata value) was taken as terrain, and the grid
// patch around it was lost (rays from above met nothing). Such heights are
// refused, naming the post and the fix.
TEST(Terrain, HeightsBeyond100KmAreRefusedNamingThePost) {
  test::TempDir dir;
  for (const double bad : {-3.4028234663852886e38, 1.0e9, 100001.0}) {
    write_geotiff(dir.file("dem.tif"), dem_spec(8, 1.0), [&](int r, double* v) {
      for (int c = 0; c < 8; ++c) v[c] = (r == 5 && c == 2) ? bad : 200.0;
    });
    const InputError e = test::input_error_of([&] { load_terrain({dir.file("dem.tif"), std::nullopt, 257}); });
    EXPECT_EQ(e.file(), dir.file("dem.tif"));
    EXPECT_EQ(e.field(), "band 1");
    char value[40];
    std::snprintf(value, sizeof value, "%.9g", static_cast<double>(static_cast<float>(bad)));
    EXPECT_EQ(e.reason(), std::string("post (2, 5) has the height ") + value +
                              " m, beyond +-100 km: no terrain; if the value marks missing heights, declare it as "
                              "the nodata value, e.g. gdal_edit.py -a_nodata " + value + " dem.tif");
  }
  // At the centre, the post that places the origin: inspect_terrain (scene info) refuses it too.
  write_geotiff(dir.file("dem.tif"), dem_spec(8, 1.0), [&](int r, double* v) {
    for (int c = 0; c < 8; ++c) v[c] = (r == 4 && c == 4) ? -3.4028234663852886e38 : 200.0;
  });
  EXPECT_EQ(test::input_error_of([&] { inspect_terrain({dir.file("dem.tif"), std::nullopt, 257}); }).field(), "band 1");
  // 100 km itself is still a height.
  write_geotiff(dir.file("dem.tif"), dem_spec(8, 1.0), [&](int r, double* v) {
    for (int c = 0; c < 8; ++c) v[c] = (r == 5 && c == 2) ? 100000.0 : 200.0;
  });
  EXPECT_NEAR(load_terrain({dir.file("dem.tif"), std::nullopt, 257}).info.max_height_m, 100000.0, 0);
}

// Found by fuzzing: valid posts of which no four make a cell (a checker of
// nodata) gave an empty scene, which render then reported as "no ground
// below the camera" naming --scene. The loader says what is wrong.
TEST(Terrain, ADemWithoutACompleteCellIsRefused) {
  test::TempDir dir;
  write_geotiff(dir.file("dem.tif"), dem_spec(6, 1.0, -9999.0), [](int r, double* v) {
    for (int c = 0; c < 6; ++c) v[c] = (r + c) % 2 ? -9999.0 : 200.0 + c;
  });
  EXPECT_EQ(test::error_message([&] { load_terrain({dir.file("dem.tif"), std::nullopt, 257}); }),
            dir.file("dem.tif") +
                ": band 1: no cell has heights at all four of its posts (18 of 36 posts have heights): the terrain is "
                "empty");
}

// Found by fuzzing: a DEM in EPSG:4326 whose posts lie at longitudes no
// longitude can be (PROJ passes them through) failed with the local frame's
// "origin.lon_deg: must be a finite longitude" and no file named.
TEST(Terrain, PostsOffTheGlobeAreRefusedNamingTheDem) {
  test::TempDir dir;
  RasterSpec s = dem_spec(8, 1.0);
  s.crs = "EPSG:4326";
  // The centre off the globe (1e10 degrees a post), then only the far corners (the centre at 8.9 E).
  for (const std::array<double, 6>& g : {std::array<double, 6>{8.8, 1e10, 0, 50.8, 0, -1e-4},
                                         std::array<double, 6>{8.9 - 4 * 200, 200, 0, 50.8, 0, -1e-4}}) {
    s.geotransform = g;
    write_geotiff(dir.file("dem.tif"), s, [](int, double* v) { std::fill(v, v + 8, 200.0); });
    const InputError e = test::input_error_of([&] { load_terrain({dir.file("dem.tif"), std::nullopt, 257}); });
    EXPECT_EQ(e.file(), dir.file("dem.tif"));
    EXPECT_EQ(e.field(), "CRS");
    EXPECT_NE(e.reason().find("outside the domain of WGS 84"), std::string::npos) << e.reason();
  }
}

TEST(Terrain, TheDemoSiteInAnotherCrsStaysInItsPlace) {
  // The same point on the ground (near the demo world's radar) in ETRS89 /
  // UTM 32N and in ETRS89-LAEA Europe: one latitude and longitude.
  const terrain::Crs utm = terrain::Crs::from_user_input("EPSG:25832", "", "crs");
  const terrain::Crs laea = terrain::Crs::from_user_input("EPSG:3035", "", "crs");
  const auto [x, y] = terrain::demo_site_centre("EPSG:3035");
  EXPECT_GT(std::abs(x - terrain::kDemoSiteCentreX), 1e5);  // other numbers ...
  const geo::LatLonHeight a = terrain::lla_from_crs(utm, terrain::kDemoSiteCentreX, terrain::kDemoSiteCentreY, 0, "", "");
  const geo::LatLonHeight b = terrain::lla_from_crs(laea, x, y, 0, "", "");
  EXPECT_NEAR(a.lat_deg, b.lat_deg, 1e-8);  // ... one place
  EXPECT_NEAR(a.lon_deg, b.lon_deg, 1e-8);
  EXPECT_NEAR(a.lat_deg, 50.8, 0.1);
  const auto [ux, uy] = terrain::demo_site_centre("EPSG:25832");
  EXPECT_EQ(ux, terrain::kDemoSiteCentreX);
  EXPECT_EQ(uy, terrain::kDemoSiteCentreY);
}
