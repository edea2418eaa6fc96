// Views of a field site from rasters (--dem, --ortho): the georeference comes
// from the DEM, and a place given in a CRS, as latitude/longitude or as UTM
// is the same place.
#include <gtest/gtest.h>

#include <cmath>

#include "beeview/core/input_error.h"
#include "beeview/geo/georeference.h"
#include "beeview/geo/solar_position.h"
#include "beeview/session/flight_job.h"
#include "beeview/session/pose.h"
#include "beeview/session/view_setup.h"
#include "beeview/terrain/demo_site.h"
#include "test_util.h"

namespace {
using beeview::test::option_error;
using namespace beeview;

// 201 x 201 posts of 2 m in EPSG:32632 (WGS 84 / UTM 32N) around (491000,
// 5629000), a gentle slope.
std::string write_site(const test::TempDir& dir) {
  terrain::RasterSpec s;
  s.width = s.height = 201;
  s.geotransform = {491000 - 201, 2, 0, 5629000 + 201, 0, -2};
  s.crs = "EPSG:32632";
  const std::string path = dir.file("site.tif");
  terrain::write_geotiff(path, s, [&](int r, double* v) {
    for (int c = 0; c < s.width; ++c) v[c] = 200 + 0.02 * c - 0.01 * r;
  });
  return path;
}


}  // namespace

TEST(TerrainView, AtCrsAtLlaAndAtUtmOfOnePointGiveOnePose) {
  test::TempDir dir;
  session::ViewOptions o;
  o.dem = write_site(dir);
  const session::LoadedScene ls = session::load_scene(o);
  ASSERT_TRUE(ls.georef);
  ASSERT_TRUE(ls.terrain);
  EXPECT_EQ(ls.terrain->dem.crs_code, "EPSG:32632");
  // The point, converted to latitude/longitude by GeographicLib (not PROJ).
  const geo::LatLonHeight lla = geo::lla_from_utm({32, true, 491123.25, 5629045.75}, 251.5);
  session::ViewOptions a = o, b = o, c = o;
  a.at_crs = "EPSG:32632,491123.25,5629045.75,251.5";
  b.at_lla = {lla.lat_deg, lla.lon_deg, lla.height_m};
  c.at_utm = "32n,491123.25,5629045.75,251.5";
  const Eigen::Vector3d pa = session::make_pose(a, *ls.scene, ls.georef.get()).position();
  const Eigen::Vector3d pb = session::make_pose(b, *ls.scene, ls.georef.get()).position();
  const Eigen::Vector3d pc = session::make_pose(c, *ls.scene, ls.georef.get()).position();
  EXPECT_LT((pa - pb).norm(), 1e-6);
  EXPECT_LT((pa - pc).norm(), 1e-6);
  // The DEM centre (post 100, 100 at 491000, 5629000) is the scene origin:
  // the point is 123.25 m east and 45.75 m north of it, up to the UTM
  // grid's convergence and scale (a fraction of a metre here).
  EXPECT_NEAR(pa.x(), 123.25, 0.5);
  EXPECT_NEAR(pa.z(), -45.75, 0.5);
  // Without a height: 5 m above the ground there; with --height-above-ground, that height.
  a.at_crs = "EPSG:32632,491123.25,5629045.75";
  const Eigen::Vector3d p5 = session::make_pose(a, *ls.scene, ls.georef.get()).position();
  a.height_above_ground_m = 2.0;
  const Eigen::Vector3d p2 = session::make_pose(a, *ls.scene, ls.georef.get()).position();
  EXPECT_NEAR(p5.y() - p2.y(), 3.0, 1e-4);
  // (Up to the tilt of the vertical 123 m from the origin, 2e-5 rad, times
  // the 250 m between the ellipsoid and the given height: 5 mm.)
  EXPECT_NEAR(p5.x(), pa.x(), 0.01);
}

TEST(TerrainView, AtCrsOutsideTheDemOrInAnUnknownCrsIsAnOptionError) {
  test::TempDir dir;
  session::ViewOptions o;
  o.dem = write_site(dir);
  const session::LoadedScene ls = session::load_scene(o);
  o.at_crs = "EPSG:32632,495000,5629000";
  EXPECT_EQ(option_error([&] { session::make_pose(o, *ls.scene, ls.georef.get()); }),
            std::make_pair(std::string("--at-crs"),
                           std::string("the point 495000,5629000 has no ground on its vertical (outside the scene, or "
                                       "over a hole in it)")));
  // Before the load, against the DEM's extent (which the message gives).
  EXPECT_EQ(option_error([&] { session::load_scene(o); }),
            std::make_pair(std::string("--at-crs"),
                           "the point 495000,5629000 is outside the DEM " + *o.dem +
                               " (which covers x 490799 to 491201, y 5628799 to 5629201 in EPSG:32632; x is the "
                               "easting or longitude, y the northing or latitude)"));
  o.at_crs = "EPSG:999999,1,2";
  const auto e = option_error([&] { session::make_pose(o, *ls.scene, ls.georef.get()); });
  EXPECT_EQ(e.first, "--at-crs");
  EXPECT_EQ(e.second.rfind("unknown coordinate reference system 'EPSG:999999'", 0), 0u) << e.second;
  o.at_crs = "EPSG:32632,1";
  EXPECT_EQ(option_error([&] { session::make_pose(o, *ls.scene, ls.georef.get()); }).second,
            "expects CRS,X,Y or CRS,X,Y,H (e.g. EPSG:25832,491419,5629293)");
  // --ortho without --dem, --dem with --scene.
  session::ViewOptions p;
  p.ortho = o.dem;
  EXPECT_EQ(option_error([&] { session::check_view_options(p, nullptr); }).first, "--ortho");
  p.ortho.reset();
  p.dem = o.dem;
  p.scene = o.dem;
  EXPECT_EQ(option_error([&] { session::check_view_options(p, nullptr); }).first, "--dem");
}

TEST(TerrainView, ARadarSidecarCombinesWithTheDemsGeoreference) {
  // <dem>.georef.json gives the radar; the DEM gives the origin.
  test::TempDir dir;
  session::ViewOptions o;
  o.dem = write_site(dir);
  const geo::LatLonHeight radar = geo::lla_from_utm({32, true, 491050, 5629020}, 230);
  char json[300];
  // With an origin: an error (the DEM gives it).
  std::snprintf(json, sizeof json,
                "{\"origin\": {\"lat_deg\": 0, \"lon_deg\": 0, \"height_m\": 0},\n"
                " \"radar\": {\"lat_deg\": %.12f, \"lon_deg\": %.12f, \"height_m\": 230}}",
                radar.lat_deg, radar.lon_deg);
  test::write_text(dir.file("site.georef.json"), json);
  try {
    session::load_scene(o);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.file("site.georef.json"));
    EXPECT_EQ(e.line(), 1);
    EXPECT_EQ(e.field(), "origin");
  }
  std::snprintf(json, sizeof json, "{\"radar\": {\"lat_deg\": %.12f, \"lon_deg\": %.12f, \"height_m\": 230}}",
                radar.lat_deg, radar.lon_deg);
  test::write_text(dir.file("site.georef.json"), json);
  const session::LoadedScene ls = session::load_scene(o);
  ASSERT_TRUE(ls.georef && ls.georef->radar());
  EXPECT_NEAR(ls.georef->origin().lon_deg, ls.terrain->origin.lon_deg, 1e-12);
  o.at_radar = {0, 0, 0};
  const Eigen::Vector3d p = session::make_pose(o, *ls.scene, ls.georef.get()).position();
  EXPECT_NEAR(p.x(), 50, 0.5);
  EXPECT_NEAR(p.z(), -20, 0.5);
}

TEST(TerrainView, MissesGetRendersDefaultBackgroundInEveryJob) {
  // configure_renderer (flights, seasons, benchmarks, Python) gives rays that
  // hit nothing `beeview render`'s default background, not the renderer's
  // own grey: a field site without a skydome has the same sky everywhere.
  test::TempDir dir;
  session::ViewOptions o;
  o.dem = write_site(dir);
  const session::LoadedScene ls = session::load_scene(o);
  render::Renderer r(*ls.scene);
  session::configure_renderer(r, ls);
  render::PinholeCamera cam;
  cam.width = cam.height = 4;
  render::Pose pose;
  pose.set_position({0, 50, 0});
  pose.set_direction({0, 1, 0}, {0, 0, -1});
  const render::Image img = r.render(cam, pose);
  EXPECT_FLOAT_EQ(img.at(1, 1, 0), 0.62f);
  EXPECT_FLOAT_EQ(img.at(1, 1, 1), 0.76f);
  EXPECT_FLOAT_EQ(img.at(1, 1, 2), 0.94f);
}

TEST(TerrainView, ACameraUnderTheGroundIsNotedAndAHoleNamesTheDem) {
  test::TempDir dir;
  session::ViewOptions o;
  o.dem = write_site(dir);
  const session::LoadedScene ls = session::load_scene(o);
  // 150 m below the terrain (heights near 200 m above the ellipsoid).
  session::ViewOptions u = o;
  u.at_crs = "EPSG:32632,491050,5629010,50";
  std::vector<std::string> notes;
  session::make_pose(u, *ls.scene, ls.georef.get(), &notes);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0].rfind("the camera is under the ground: a surface 1", 0), 0u) << notes[0];
  // Above it: no note.
  u.at_crs = "EPSG:32632,491050,5629010,260";
  notes.clear();
  session::make_pose(u, *ls.scene, ls.georef.get(), &notes);
  EXPECT_TRUE(notes.empty());

  // A DEM whose centre is a nodata hole: the default view names --dem.
  terrain::RasterSpec s;
  s.width = s.height = 21;
  s.geotransform = {491000 - 21, 2, 0, 5629000 + 21, 0, -2};
  s.crs = "EPSG:32632";
  s.nodata = -9999;
  session::ViewOptions h;
  h.dem = dir.file("hole.tif");
  terrain::write_geotiff(*h.dem, s, [&](int r, double* v) {
    for (int c = 0; c < s.width; ++c) v[c] = (std::abs(r - 10) <= 3 && std::abs(c - 10) <= 3) ? -9999 : 200;
  });
  const session::LoadedScene lh = session::load_scene(h);
  const auto e = option_error([&] { session::make_pose(h, *lh.scene, lh.georef.get()); });
  EXPECT_EQ(e.first, "--dem");
  EXPECT_NE(e.second.find("no ground below the camera position"), std::string::npos) << e.second;
}

TEST(TerrainView, AFlightLeavingTheDemIsNoted) {
  test::TempDir dir;
  session::ViewOptions o;
  o.dem = write_site(dir);  // 400 m x 400 m around the scene origin
  const session::LoadedScene ls = session::load_scene(o);
  render::CompoundEye eye(std::vector<eye::Direction>{{0, 0}, {10, 0}}, 2.6);
  const render::Sampler sampler(render::SamplerKind::Vogel, 4);
  session::FlightSpec spec;
  spec.format = "lla";  // without heights: flown above the ground
  spec.track_label = "t.csv";
  spec.fps = 1;
  spec.out = dir.file("out");
  auto track = [&](double x_end_m, double t_end_s) {
    char buf[256];
    const geo::LatLonHeight a = ls.georef->lla_from_scene({0, 0, 0}), b = ls.georef->lla_from_scene({x_end_m, 0, 0});
    std::snprintf(buf, sizeof buf, "time_s,lat,lon\n0,%.10f,%.10f\n%g,%.10f,%.10f\n", a.lat_deg, a.lon_deg, t_end_s,
                  b.lat_deg, b.lon_deg);
    return std::string(buf);
  };
  // East from the origin at 50 m/s: out of the DEM (x > 201 m) after t = 4 s.
  spec.track_text = track(500, 10);
  const session::FlightJob job(spec, ls, eye, sampler, o, session::FlightJob::Access::kReadOnly);
  ASSERT_EQ(job.notes().size(), 1u);
  EXPECT_EQ(job.notes()[0].rfind("5 of 10 frames (the first at t = 5.00 s, the last at t = 9.00 s) have no ground below them: outside the scene (the DEM)", 0), 0u) << job.notes()[0];
  spec.track_text = track(150, 3);
  const session::FlightJob inside(spec, ls, eye, sampler, o, session::FlightJob::Access::kReadOnly);
  EXPECT_TRUE(inside.notes().empty());
}

TEST(TerrainView, TimePlacesTheSunBySolarPosition) {
  test::TempDir dir;
  session::ViewOptions o;
  o.dem = write_site(dir);  // near 50.8 N, 8.9 E
  o.time = "2026-06-21T13:30:00+02:00";  // local solar noon there is about 13:25 CEST
  const session::LoadedScene ls = session::load_scene(o);
  ASSERT_TRUE(ls.effects.sun);
  const Eigen::Vector3d d = ls.effects.sun->direction.normalized();
  // The DEM's scene frame is ENU at its centre: x east, y up, z south.
  const double elevation = std::asin(d.y()) * 180 / M_PI;
  double azimuth = std::atan2(d.x(), -d.z()) * 180 / M_PI;  // from north, eastward
  if (azimuth < 0) azimuth += 360;
  EXPECT_NEAR(elevation, 90 - 50.8 + 23.44, 0.5);
  EXPECT_NEAR(azimuth, 180, 3);
  // The same as the SPA at the origin, exactly.
  const geo::SolarPosition sp = geo::solar_position(geo::julian_day(geo::parse_utc_time(*o.time, "", 0, "")),
                                                    ls.georef->origin().lat_deg, ls.georef->origin().lon_deg,
                                                    ls.georef->origin().height_m);
  EXPECT_NEAR(elevation, sp.elevation_deg, 1e-9);
  EXPECT_NEAR(azimuth, sp.azimuth_deg, 1e-9);
  // --time with --sun, without a georeference, without a zone: errors naming --time.
  session::ViewOptions s = o;
  s.sun = {180, 40};
  EXPECT_EQ(option_error([&] { session::check_view_options(s, ls.georef.get()); }).first, "--time");
  EXPECT_EQ(option_error([&] { session::check_view_options(o, nullptr); }).first, "--time");
  s = o;
  s.time = "2026-06-21T13:30:00";
  EXPECT_EQ(option_error([&] { session::check_view_options(s, ls.georef.get()); }).first, "--time");
}
