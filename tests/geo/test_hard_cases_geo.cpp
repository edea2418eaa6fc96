// Hard cases of the geo library (docs/hard-cases.md): UTM-magnitude coordinates, the
// antimeridian and the poles, tracks that stand still, have one fix, or whose
// fixes sit around one long gap, and non-finite geodetic input. Each case
// states its expected value, bound or error.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "beeview/geo/georeference.h"
#include "beeview/geo/track.h"
#include "beeview/core/input_error.h"
#include "test_util.h"

using namespace beeview::geo;
using beeview::InputError;

namespace {
double lon_diff(double a, double b) { return std::remainder(a - b, 360.0); }

}  // namespace

// At +-180 deg the UTM zone is 60 or 1 as GeographicLib's standard zone
// rule says (180 is -180, zone 1); each point round-trips to 1e-9 deg in its own
// zone and in the neighbouring zone forced across the antimeridian.
TEST(HardCases, UtmAtTheAntimeridianPicksZone60Or1AndRoundTrips) {
  struct Case {
    double lat, lon;
    int zone;
  } cases[] = {{10, 179.99999, 60}, {10, -179.99999, 1}, {10, 180, 1}, {-45, -180, 1}, {-45, 179.5, 60}};
  for (const Case& c : cases) {
    const UtmPosition u = utm_from_lla(c.lat, c.lon);
    EXPECT_EQ(u.zone, c.zone) << c.lon;
    const LatLonHeight back = lla_from_utm(u, 0);
    EXPECT_NEAR(back.lat_deg, c.lat, 1e-9);
    EXPECT_NEAR(lon_diff(back.lon_deg, c.lon), 0.0, 1e-9) << c.lon;
    const int other = c.zone == 60 ? 1 : 60;
    const UtmPosition v = utm_from_lla(c.lat, c.lon, other);
    EXPECT_EQ(v.zone, other);
    const LatLonHeight back2 = lla_from_utm(v, 0);
    EXPECT_NEAR(lon_diff(back2.lon_deg, c.lon), 0.0, 1e-9) << c.lon << " in zone " << other;
  }
}

// Beyond 84 N and 80 S the standard zone is UPS (zone 0); the poles
// themselves convert and come back to +-90 exactly enough (1e-9 deg).
TEST(HardCases, PolesAndPolarCapsUseUpsAndRoundTrip) {
  for (double lat : {90.0, 89.9999, 84.5, -80.5, -89.9999, -90.0}) {
    const UtmPosition u = utm_from_lla(lat, 37.0);
    EXPECT_EQ(u.zone, 0) << lat;
    EXPECT_EQ(u.north, lat > 0);
    EXPECT_TRUE(std::isfinite(u.easting_m) && std::isfinite(u.northing_m));
    const LatLonHeight back = lla_from_utm(u, 12.5);
    EXPECT_NEAR(back.lat_deg, lat, 1e-9) << lat;
    if (std::fabs(lat) < 90) {
      EXPECT_NEAR(lon_diff(back.lon_deg, 37.0), 0.0, 1e-7) << lat;
    }
    EXPECT_EQ(back.height_m, 12.5);
  }
  EXPECT_EQ(utm_from_lla(83.9, 37.0).zone, 37);  // just inside the UTM band
}

// A scene georeferenced at the antimeridian or next to a pole: scene points
// within 2 km round-trip to 1 um, and horizontal directions have finite headings.
TEST(HardCases, GeoReferenceAtTheAntimeridianAndNearAPoleRoundTripsScenePoints) {
  for (const LatLonHeight origin : {LatLonHeight{0, 180, 0}, LatLonHeight{-16.5, -179.9999, 30},
                                    LatLonHeight{89.999, 0, 2800}, LatLonHeight{-89.999, 120, 2835}}) {
    const GeoReference g(origin, GeoReference::default_axes());
    double worst_m = 0;
    for (double x : {-2000.0, 0.0, 1500.0})
      for (double z : {-2000.0, 0.0, 1999.0}) {
        const Eigen::Vector3d s(x, 10, z);
        const LatLonHeight p = g.lla_from_scene(s);
        ASSERT_TRUE(std::isfinite(p.lat_deg) && std::isfinite(p.lon_deg) && std::isfinite(p.height_m));
        ASSERT_LE(std::fabs(p.lat_deg), 90.0);
        worst_m = std::max(worst_m, (g.scene_from_lla(p) - s).norm());
      }
    EXPECT_LT(worst_m, 1e-6) << origin.lat_deg << "," << origin.lon_deg;
    for (double h : {0.0, 90.0, 200.0}) EXPECT_NEAR(g.heading_deg(g.direction_from_heading(h)), h, 1e-9);
  }
}

// A track crossing the antimeridian (lon 179.9999 -> -179.9999) is continuous
// in the scene: consecutive fixes are their geodesic step apart (~22 m), not
// 40 000 km.
TEST(HardCases, LlaTrackAcrossTheAntimeridianIsContinuous) {
  const GeoReference g({-16.5, 179.9995, 0}, GeoReference::default_axes());
  const std::string text =
      "time_s,lat,lon,h\n0,-16.5,179.9997,5\n1,-16.5,179.9999,5\n2,-16.5,-179.9999,5\n"
      "3,-16.5,-179.9997,5\n";
  const auto fixes = parse_track_csv(text, "dateline.csv", TrackFormat::Lla, &g);
  ASSERT_EQ(fixes.size(), 4u);
  // 0.0002 deg of longitude at 16.5 S: 2 pi a cos(lat) / 360 * 0.0002 ~ 21.35 m.
  for (std::size_t i = 1; i < fixes.size(); ++i) {
    const double step = (fixes[i].scene_m - fixes[i - 1].scene_m).norm();
    EXPECT_NEAR(step, 21.35, 0.05) << i;
  }
  const FlightPath path(fixes, g.up(), g.direction_from_heading(0));
  for (double t = 0; t <= 3; t += 0.25) EXPECT_NEAR(path.at(t).heading_deg, 90.0, 0.01) << t;  // due east
}

// UTM-magnitude coordinates (easting ~4.9e5 m, northing ~5.6e6 m) keep
// millimetre steps: double precision through the georeference.
TEST(HardCases, UtmMagnitudeTrackKeepsMillimetreSteps) {
  const GeoReference g({50.8153, 8.8782, 200}, GeoReference::default_axes());
  std::string text = "time_s,zone,easting_m,northing_m,h\n";
  for (int i = 0; i < 5; ++i)
    text += std::to_string(i) + ",32n," + std::to_string(491419.456 + 0.001 * i) + ",5629292.946,201\n";
  const auto fixes = parse_track_csv(text, "utm.csv", TrackFormat::Utm, &g);
  ASSERT_EQ(fixes.size(), 5u);
  for (std::size_t i = 1; i < fixes.size(); ++i) {
    // 1 mm of easting is 1 mm in the scene (times the UTM scale, 0.9996..1.0004 here).
    EXPECT_NEAR((fixes[i].scene_m - fixes[i - 1].scene_m).norm(), 0.001, 2e-6) << i;
  }
  // The first fix is the origin's position, 1 m higher (to GeoConvert's 1e-6 m rounding).
  EXPECT_NEAR(fixes[0].scene_m.norm(), 1.0, 1e-3);
}

// A bee that never moves: the heading is never defined, so it is north (0)
// everywhere as documented; positions are the fix exactly, speed 0, no NaN.
TEST(HardCases, TrackStandingStillFromTheStartLooksNorthWithTheFixPosition) {
  const GeoReference g({50.8153, 8.8782, 200}, GeoReference::default_axes(), LatLonHeight{50.8153, 8.8782, 200});
  const auto fixes =
      parse_track_csv("time_s,x_m,y_m,h_m\n0,3,4,2\n1,3,4,2\n2,3,4,2\n10,3,4,2\n", "still.csv", TrackFormat::Radar, &g);
  const FlightPath path(fixes, g.up(), g.direction_from_heading(0));
  for (double t : {0.0, 0.5, 1.0, 5.0, 10.0}) {
    const PathPoint p = path.at(t);
    EXPECT_EQ(p.heading_deg, 0.0) << t;
    EXPECT_LT((p.scene_m - fixes[0].scene_m).norm(), 1e-12) << t;
    EXPECT_EQ(path.velocity(t).norm(), 0.0) << t;
  }
  EXPECT_EQ(path.frame_times(10).size(), 100u);  // 10 s at 10 fps
}

// One fix: one frame at that fix for any frame rate; any time clamps to it.
TEST(HardCases, OneFixTrackGivesOneFrameAtThatFixForAnyFrameRate) {
  const GeoReference g({50.8153, 8.8782, 200}, GeoReference::default_axes());
  const auto fixes = parse_track_csv("time_s,x_m,y_m,z_m\n7.5,1,2,3\n", "one.csv", TrackFormat::Scene, &g);
  const FlightPath path(fixes, g.up(), g.direction_from_heading(0));
  for (double fps : {0.1, 25.0, 1000.0}) {
    const std::vector<double> t = path.frame_times(fps);
    ASSERT_EQ(t.size(), 1u) << fps;
    EXPECT_EQ(t[0], 7.5);
  }
  for (double t : {-1e9, 7.5, 1e9}) {
    EXPECT_EQ(path.position(t), Eigen::Vector3d(1, 2, 3)) << t;
    EXPECT_EQ(path.at(t).heading_deg, 0.0);
  }
}

// Every fix sits at one of the two ends of a single 60 s gap: the path
// bridges it without overshoot (x increasing from the last fix before to the
// first after, y between the fixes) and the heading stays east.
TEST(HardCases, TrackWhoseFixesSitAroundOneLongGapIsBridgedWithoutOvershoot) {
  const GeoReference g({50.8153, 8.8782, 200}, GeoReference::default_axes(), LatLonHeight{50.8153, 8.8782, 200});
  const auto fixes = parse_track_csv("time_s,x_m,y_m\n0,0,0\n1,2,0.1\n2,4,0\n62,124,0.2\n63,126,0\n64,128,0.1\n",
                                     "gap.csv", TrackFormat::Radar, &g);
  const FlightPath path(fixes, g.up(), g.direction_from_heading(0), 0.5);
  const Eigen::Vector3d east = g.direction_from_heading(90), north = g.direction_from_heading(0);
  double last_x = -1;
  for (double t = 2; t <= 62; t += 0.5) {
    const PathPoint p = path.at(t);
    const double x = (p.scene_m - fixes[0].scene_m).dot(east), y = (p.scene_m - fixes[0].scene_m).dot(north);
    EXPECT_GE(x, 4 - 1e-9) << t;
    EXPECT_LE(x, 124 + 1e-9) << t;
    EXPECT_GT(x, last_x) << t;
    EXPECT_GE(y, -1e-9) << t;
    EXPECT_LE(y, 0.2 + 1e-9) << t;
    EXPECT_NEAR(p.heading_deg, 90.0, 3.0) << t;
    last_x = x;
  }
}

// NaN, infinity and out-of-range latitudes in geodetic input (scene <-> WGS84,
// UTM, the georeference's origin, radar positions) are the exact error naming
// the field, never a NaN position.
TEST(HardCases, NonFiniteOrOutOfRangeGeodeticInputIsAClearError) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const GeoReference g({50.8153, 8.8782, 200}, GeoReference::default_axes());
  EXPECT_EQ(beeview::test::error_message([&] { g.scene_from_lla({nan, 8.8, 200}); }), "point.lat_deg: must be a finite latitude in [-90, 90]");
  EXPECT_EQ(beeview::test::error_message([&] { g.scene_from_lla({50.8, inf, 200}); }), "point.lon_deg: must be a finite longitude in [-540, 540)");
  EXPECT_EQ(beeview::test::error_message([&] { g.scene_from_lla({90.5, 8.8, 200}); }), "point.lat_deg: must be a finite latitude in [-90, 90]");
  EXPECT_EQ(beeview::test::error_message([&] { g.lla_from_scene({nan, 0, 0}); }), "position: scene coordinates must be finite");
  EXPECT_EQ(beeview::test::error_message([&] { utm_from_lla(nan, 8.8); }), "point.lat_deg: must be a finite latitude in [-90, 90]");
  EXPECT_EQ(beeview::test::error_message([&] { utm_from_lla(-90.01, 8.8); }), "point.lat_deg: must be a finite latitude in [-90, 90]");
  EXPECT_EQ(beeview::test::error_message([&] { lla_from_utm({32, true, inf, 5.6e6}, 0); }), "utm: easting, northing and height must be finite");
  EXPECT_EQ(beeview::test::error_message([&] { GeoReference({nan, 8.8, 0}, GeoReference::default_axes()); }), "origin.lat_deg: must be a finite latitude in [-90, 90]");
  const GeoReference with_radar({50.8153, 8.8782, 200}, GeoReference::default_axes(), LatLonHeight{50.8, 8.9, 210});
  EXPECT_EQ(beeview::test::error_message([&] { with_radar.scene_from_radar(nan, 0, 0); }), "radar position: must be finite");
}

// Regression (review of the fuzz harnesses): a course a hair west of north,
// atan2 = -1e-16 rad, gave the heading -5.7e-15 + 360, which rounds to exactly
// 360; headings are in [0, 360), so it is 0.
TEST(HardCases, HeadingAHairWestOfNorthIsZeroNot360) {
  const GeoReference g({50.8153, 8.8782, 200}, GeoReference::default_axes());
  // Scene axes: x east, z south; the bee flies north with a 1e-15 m westward drift.
  const auto fixes =
      parse_track_csv("time_s,x_m,y_m,z_m\n0,0,0,0\n1,-1e-15,0,-10\n2,-2e-15,0,-20\n", "north.csv", TrackFormat::Scene, &g);
  const FlightPath path(fixes, g.up(), g.direction_from_heading(0));
  for (double t : {0.0, 1.0, 2.0}) {
    const double h = path.at(t).heading_deg;
    EXPECT_GE(h, 0.0) << t;
    EXPECT_LT(h, 360.0) << t;
    EXPECT_EQ(h, 0.0) << t;
  }
}

// Regression, found by fuzz_track_csv in its 10-minute run (input
// tests/fuzz/corpus/track_csv/regression_heading_360): a fix 2.2e33 m south
// makes the path's velocity almost exactly north-south, and the heading came
// out as exactly 360 (atan2 = -tiny, + 360 rounds up). Every heading is in [0, 360).
TEST(HardCases, FuzzedTrackWithAHugeCoordinateHasHeadingsBelow360) {
  const GeoReference g({50.8153, 8.8782, 200}, GeoReference::default_axes());
  const auto fixes = parse_track_csv("time_s,x_m,y_m,z_m\n0,9,2,2222222222222222222222222222222223\n1.2,.5,1,3.",
                                     "fuzzed.csv", TrackFormat::Scene, &g);
  const FlightPath path(fixes, g.up(), g.direction_from_heading(0));
  std::vector<double> times;
  for (int k = 0; k <= 16; ++k) times.push_back(1.2 * k / 16);
  for (const PathPoint& p : path.poses(times)) {
    EXPECT_GE(p.heading_deg, 0.0) << p.time_s;
    EXPECT_LT(p.heading_deg, 360.0) << p.time_s;
  }
}

// Found by the Python tests: the default view along scene -z is due north
// with an east component of -0, and atan2(-0, 1) is -0: the heading printed
// as "-0.0". Due north is +0 (no sign bit), also exactly north-west of it.
TEST(HardCases, DueNorthHeadingIsPositiveZeroNotMinusZero) {
  const GeoReference g({50.8153, 8.8782, 200}, GeoReference::default_axes());
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(-0.0, 0, -1), g.direction_from_heading(0)}) {
    const double h = g.heading_deg(d);
    EXPECT_EQ(h, 0.0);
    EXPECT_FALSE(std::signbit(h)) << d.transpose();
  }
  EXPECT_NEAR(g.heading_deg(Eigen::Vector3d(-1, 0, -1)), 315.0, 1e-12);
}
