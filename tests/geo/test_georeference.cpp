// Geo: georeference sidecar, WGS84 <-> scene, UTM, radar frame, headings.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

#include "beeview/geo/georeference.h"
#include "beeview/core/input_error.h"
#include "test_util.h"

using namespace beeview::geo;

namespace {
constexpr LatLonHeight kRadar{50.8153, 8.8782, 200.0};

// UTM of 22 points as printed by GeographicLib's own tool (package
// geographiclib-tools), recorded with:  GeoConvert -u -p 6 < points.txt
// (points: lat lon per line). Columns: lat, lon, zone, easting, northing.
struct UtmCase {
  double lat, lon;
  const char* zone;
  double easting, northing;
};
const UtmCase kGeoConvert[] = {
    {50.8153, 8.8782, "32n", 491419.456743, 5629292.946434},
    {50.80, 8.86, "32n", 490134.085117, 5627593.856524},
    {50.83, 8.90, "32n", 492957.430281, 5630925.287448},
    {0.5, 9.0, "32n", 500000.000000, 55265.037143},
    {-33.8688, 151.2093, "56s", 334368.633648, 6250948.345385},
    {40.7128, -74.0060, "18n", 583959.372324, 4507350.998243},
    {-0.0001, -0.0001, "30s", 833967.414049, 9999988.931725},
    {71.0, 25.7, "35n", 452765.768269, 7877903.454245},
    {-54.8, -68.3, "19s", 545000.053364, 3927239.381300},
    {35.6762, 139.6503, "54n", 377855.775952, 3948874.392162},
    {64.1466, -21.9426, "27n", 454138.376516, 7113689.868974},
    {-22.9068, -43.1729, "23s", 687394.593291, 7465634.127714},
    {51.4779, -0.0015, "30n", 708213.494972, 5707235.660473},
    {1.3521, 103.8198, "48n", 368700.272373, 149479.866291},
    {-77.85, 166.67, "58s", 539232.451785, 1357811.413313},
    {83.9, -30.0, "26n", 464424.319810, 9317856.466148},
    {-85.0, 45.0, "s", 2392767.688107, 2392767.688107},
    {55.7558, 37.6173, "37n", 413224.137659, 6179766.953877},
    {37.7749, -122.4194, "10n", 551130.768481, 4180998.881499},
    {-41.2865, 174.7762, "60s", 313781.069822, 5427052.795118},
    {48.8566, 2.3522, "31n", 452482.532703, 5411717.176869},
    {60.0, 5.9, "32n", 327131.363877, 6655462.683925},
};
}  // namespace

TEST(GeoReference, RoundTripsOverTheDemoAreaForAnyAxes) {
  Eigen::Matrix3d tilted = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (const Eigen::Matrix3d& axes : {GeoReference::default_axes(), tilted}) {
    const GeoReference g(kRadar, axes);
    double worst_m = 0, worst_deg = 0;
    for (double x = -1000; x <= 1000; x += 200)
      for (double z = -1000; z <= 1000; z += 200)
        for (double y : {-30.0, 0.0, 150.0}) {
          const Eigen::Vector3d s(x, y, z);
          const LatLonHeight p = g.lla_from_scene(s);
          worst_m = std::max(worst_m, (g.scene_from_lla(p) - s).cwiseAbs().maxCoeff());
          const LatLonHeight q = g.lla_from_scene(g.scene_from_lla(p));
          worst_deg = std::max({worst_deg, std::fabs(q.lat_deg - p.lat_deg), std::fabs(q.lon_deg - p.lon_deg)});
        }
    EXPECT_LT(worst_m, 1e-6);
    EXPECT_LT(worst_deg, 1e-9);
  }
}

TEST(GeoReference, DefaultAxesAreEastUpSouth) {
  const GeoReference g(kRadar, GeoReference::default_axes());
  const LatLonHeight north = g.lla_from_scene({0, 0, -100});
  EXPECT_GT(north.lat_deg, kRadar.lat_deg);
  EXPECT_NEAR(north.lon_deg, kRadar.lon_deg, 1e-9);
  const LatLonHeight east = g.lla_from_scene({100, 0, 0});
  EXPECT_GT(east.lon_deg, kRadar.lon_deg);
  EXPECT_NEAR(g.lla_from_scene({0, 10, 0}).height_m, 210.0, 1e-6);
  EXPECT_TRUE(g.direction_from_heading(0).isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
  EXPECT_TRUE(g.direction_from_heading(90).isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));
  EXPECT_NEAR(g.heading_deg({-1, 0, 0}), 270.0, 1e-12);
  EXPECT_NEAR(g.heading_deg({1, -5, -1}), 45.0, 1e-12);
  EXPECT_TRUE(std::isnan(g.heading_deg({0, 1, 0})));
}

// Acceptance: UTM <-> LLA agrees with GeoConvert on >= 20 points, recorded
// above. Where GeoConvert is installed, the recorded table is cross-checked
// against it too (the table stays the reference either way, so a machine
// without the tool tests the same thing).
TEST(Utm, AgreesWithGeoConvert) {
  ASSERT_GE(sizeof(kGeoConvert) / sizeof(kGeoConvert[0]), 20u);
  std::string live;
  if (FILE* f = popen("command -v GeoConvert >/dev/null 2>&1 && printf '%s' '50.8153 8.8782' | GeoConvert -u -p 6", "r")) {
    char buf[256];
    while (fgets(buf, sizeof buf, f)) live += buf;
    pclose(f);
  }
  if (live.empty()) std::printf("GeoConvert not installed: the recorded table only\n");
  for (const auto& c : kGeoConvert) {
    const UtmCase& ref = c;
    if (!live.empty()) {  // the tool, run again for this point, still gives the recorded values
      char cmd[128];
      std::snprintf(cmd, sizeof cmd, "echo '%.10g %.10g' | GeoConvert -u -p 6", c.lat, c.lon);
      std::string out;
      if (FILE* f = popen(cmd, "r")) {
        char buf[256];
        while (fgets(buf, sizeof buf, f)) out += buf;
        pclose(f);
      }
      std::istringstream s(out);
      std::string zone;
      double easting = NAN, northing = NAN;
      s >> zone >> easting >> northing;
      EXPECT_EQ(zone, c.zone) << "the recorded table disagrees with GeoConvert at " << c.lat << "," << c.lon;
      EXPECT_NEAR(easting, c.easting, 1e-6) << "the recorded table disagrees with GeoConvert at " << c.lat << "," << c.lon;
      EXPECT_NEAR(northing, c.northing, 1e-6) << "the recorded table disagrees with GeoConvert at " << c.lat << "," << c.lon;
    }
    int zone;
    bool north;
    parse_utm_zone(c.zone, zone, north);
    const UtmPosition u = utm_from_lla(c.lat, c.lon);
    EXPECT_EQ(u.zone, zone) << c.lat << "," << c.lon;
    EXPECT_EQ(u.north, north);
    EXPECT_NEAR(u.easting_m, ref.easting, 1e-6) << c.lat << "," << c.lon;  // GeoConvert prints 1e-6 m
    EXPECT_NEAR(u.northing_m, ref.northing, 1e-6);
    const LatLonHeight back = lla_from_utm(u, 0);
    EXPECT_NEAR(back.lat_deg, c.lat, 1e-9);
    EXPECT_NEAR(std::remainder(back.lon_deg - c.lon, 360.0), 0.0, 1e-9);
  }
}

TEST(GeoReference, RadarFrameIsEastNorthUpAtTheRadar) {
  const LatLonHeight origin{50.81, 8.87, 180};
  const GeoReference g(origin, GeoReference::default_axes(), kRadar);
  const Eigen::Vector3d r0 = g.scene_from_radar(0, 0);
  EXPECT_LT((r0 - g.scene_from_lla(kRadar)).norm(), 1e-9);
  const Eigen::Vector3d r1 = g.scene_from_radar(100, 0);  // 100 m east of the radar
  EXPECT_NEAR((r1 - r0).norm(), 100.0, 1e-6);
  EXPECT_NEAR((r1 - r0).x(), 100.0, 0.05);  // the ENU frames at radar and origin differ by ~1e-4 rad
  EXPECT_THROW(GeoReference(origin, GeoReference::default_axes()).scene_from_radar(1, 2), beeview::InputError);
}

TEST(GeoReference, SidecarJsonRoundTripsAndBadFilesNameTheField) {
  const GeoReference g = GeoReference::parse_json(
      R"({"origin": {"lat_deg": 50.8153, "lon_deg": 8.8782, "height_m": 200},
          "axes": {"x": "east", "y": "north", "z": "up"},
          "radar": {"lat_deg": 50.8153, "lon_deg": 8.8782, "height_m": 201}})",
      "a.json");
  EXPECT_TRUE(g.up().isApprox(Eigen::Vector3d(0, 0, 1)));
  const GeoReference h = GeoReference::parse_json(g.to_json(), "b.json");
  EXPECT_TRUE(h.scene_to_enu().isApprox(g.scene_to_enu()));
  EXPECT_EQ(h.radar()->height_m, 201.0);
  auto field_of = [](const std::string& text) {
    try {
      GeoReference::parse_json(text, "bad.json");
    } catch (const beeview::InputError& e) {
      EXPECT_EQ(e.file(), "bad.json");
      return e.field();
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(field_of(R"({"origin": {"lat_deg": 95, "lon_deg": 8, "height_m": 0}})"), "origin.lat_deg");
  EXPECT_EQ(field_of(R"({"origin": {"lat_deg": 50, "lon_deg": 8}})"), "origin.height_m");
  EXPECT_EQ(field_of(R"({"origin": {"lat_deg": 50, "lon_deg": 8, "height_m": 0},
                         "axes": {"x": "east", "y": "east", "z": "up"}})"), "axes");
  EXPECT_EQ(field_of(R"({"origin": {"lat_deg": 50, "lon_deg": 8, "height_m": 0},
                         "axes": {"x": "west", "y": "up", "z": "south"}})"), "axes");  // left-handed
  EXPECT_EQ(field_of(R"({"origin": {"lat_deg": 50, "lon_deg": 8, "height_m": 0}, "axes": {"x": "sideways"}})"), "axes.x");
  EXPECT_EQ(field_of("{"), "");
}

// The georeference sidecar (<scene>.georef.json) refuses unknown keys, as
// every input file does (docs/flights.md): a misspelt "raddar" must not leave
// the scene without its radar unnoticed (radar tracks would then fail far
// from the cause), nor "axis" leave the default axes. The error names the
// file, the line of the key and the key; '_' keys are comments.
TEST(GeoReference, UnknownKeysInTheSidecarAreErrorsNamingFileLineAndKey) {
  auto error_of = [](const std::string& text) {
    return beeview::test::input_error_of([&] { GeoReference::parse_json(text, "scene.georef.json"); });
  };
  const std::string origin = "{\"_comment\": \"Marburg\",\n \"origin\": {\"lat_deg\": 50, \"lon_deg\": 8, \"height_m\": 0},\n";
  const beeview::InputError radar =
      error_of(origin + " \"raddar\": {\"lat_deg\": 50, \"lon_deg\": 8, \"height_m\": 1}\n}");
  EXPECT_EQ(radar.file(), "scene.georef.json");
  EXPECT_EQ(radar.line(), 3);
  EXPECT_EQ(radar.field(), "raddar");
  EXPECT_STREQ(radar.what(),
               "scene.georef.json:3: raddar: unknown key (known keys: origin, axes, scene_to_enu, radar)");
  const beeview::InputError axis = error_of(origin + "\n \"axis\": {\"x\": \"east\", \"y\": \"north\", \"z\": \"up\"}}");
  EXPECT_EQ(axis.line(), 4);
  EXPECT_EQ(axis.field(), "axis");
  // Inside the objects too.
  const beeview::InputError height =
      error_of("{\"origin\": {\"lat_deg\": 50, \"lon_deg\": 8,\n   \"height\": 0}}");
  EXPECT_EQ(height.line(), 2);
  EXPECT_EQ(height.field(), "origin.height");
  // Range, type and rotation errors name their line.
  EXPECT_EQ(error_of("{\"origin\": {\"lat_deg\": 50,\n \"lon_deg\": 600, \"height_m\": 0}}").line(), 2);
  EXPECT_EQ(error_of(origin + " \"axes\": {\"x\": \"east\",\n \"y\": 3, \"z\": \"up\"}}").line(), 4);
  const beeview::InputError rotation =
      error_of(origin + "\n \"scene_to_enu\": [[1, 0, 0], [0, 1, 0], [0, 0, -1]]}");
  EXPECT_EQ(rotation.line(), 4);
  EXPECT_EQ(rotation.field(), "scene_to_enu");  // the key that gave the rotation
  // The same file without the misspelling reads, comment and all.
  const GeoReference g =
      GeoReference::parse_json(origin + " \"radar\": {\"lat_deg\": 50, \"lon_deg\": 8, \"height_m\": 1}\n}", "ok.json");
  ASSERT_TRUE(g.radar().has_value());
  EXPECT_EQ(g.radar()->height_m, 1.0);
  EXPECT_EQ(g.origin().lat_deg, 50.0);
}
