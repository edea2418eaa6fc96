// Tracks: parsing with clear errors, the smooth path, headings across gaps.
#include <gtest/gtest.h>

#include <cmath>

#include "beeview/geo/track.h"
#include "beeview/core/input_error.h"
#include "test_util.h"

using namespace beeview::geo;

namespace {
const GeoReference& demo_georef() {
  static const GeoReference g({50.8153, 8.8782, 245}, GeoReference::default_axes(), LatLonHeight{50.8153, 8.8782, 245});
  return g;
}
FlightPath demo_path() {
  return FlightPath(load_track_csv(beeview::test::data_path("data/tracks/demo_flight.csv"), TrackFormat::Radar, &demo_georef()),
                    demo_georef().up(), demo_georef().direction_from_heading(0));
}
double wrap180(double d) { return std::fabs(std::remainder(d, 360.0)); }

beeview::InputError error_of(const std::string& text, TrackFormat f = TrackFormat::Radar) {
  try {
    parse_track_csv(text, "t.csv", f, &demo_georef());
  } catch (const beeview::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return beeview::InputError("", 0, "", "");
}
}  // namespace

TEST(Track, DemoFlightHasDurationTimesFpsFrames) {
  const FlightPath p = demo_path();
  EXPECT_EQ(p.start_s(), 0.0);
  EXPECT_EQ(p.end_s(), 105.0);
  EXPECT_EQ(p.frame_times(10).size(), 1050u);
  EXPECT_EQ(p.frame_times(2.5).size(), 263u);  // round(105 * 2.5)
}

TEST(Track, PathPassesThroughEveryFix) {
  const auto fixes = load_track_csv(beeview::test::data_path("data/tracks/demo_flight.csv"), TrackFormat::Radar, &demo_georef());
  const FlightPath p = demo_path();
  for (const auto& f : fixes) EXPECT_LT((p.position(f.time_s) - f.scene_m).norm(), 1e-9) << "t = " << f.time_s;
}

// Acceptance: across the two radar gaps (63-78 s, 84-96 s) the heading changes
// by at most 2 degrees per frame at 10 fps (20 degrees/s: over a gap the track
// knows nothing of turns, so the bridge should turn no faster than a gentle
// course correction). The thesis' linear gap filling flies straight chords and
// turns at once at their ends: it jumps by more than that in one frame.
TEST(Track, HeadingAcrossRadarGapsStaysSmoothWhereLinearFillingJumps) {
  const FlightPath p = demo_path();
  const auto fixes = load_track_csv(beeview::test::data_path("data/tracks/demo_flight.csv"), TrackFormat::Radar, &demo_georef());
  auto heading = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return demo_georef().heading_deg(b - a); };
  for (const auto& [g0, g1] : {std::pair{63.0, 78.0}, std::pair{84.0, 96.0}}) {
    double ours = 0;
    for (double t = g0 - 1; t <= g1 + 1; t += 0.1) ours = std::max(ours, wrap180(p.at(t + 0.1).heading_deg - p.at(t).heading_deg));
    std::size_t i = 0;
    while (fixes[i].time_s != g0) ++i;
    const double before = heading(fixes[i - 1].scene_m, fixes[i].scene_m), chord = heading(fixes[i].scene_m, fixes[i + 1].scene_m),
                 after = heading(fixes[i + 1].scene_m, fixes[i + 2].scene_m);
    const double linear = std::max(wrap180(chord - before), wrap180(after - chord));
    std::printf("gap %.0f-%.0f s: max heading step %.2f deg/frame (linear filling: %.2f deg in one frame)\n", g0, g1, ours, linear);
    EXPECT_LE(ours, 2.0);
    EXPECT_GT(linear, 2.0);
  }
}

TEST(Track, StandingStillKeepsTheHeadingAndOnePointWorks) {
  // North for 2 s, then standing still for 4 s.
  const std::string text = "time_s,x_m,y_m\n0,0,0\n1,0,5\n2,0,10\n3,0,10\n4,0,10\n5,0,10\n6,0,10\n";
  const FlightPath p(parse_track_csv(text, "s.csv", TrackFormat::Radar, &demo_georef()), demo_georef().up(),
                     demo_georef().direction_from_heading(0), 0.5);
  for (double t = 0; t <= 6; t += 0.5) {
    const double h = p.at(t).heading_deg;
    EXPECT_TRUE(std::isfinite(h));
    EXPECT_LT(wrap180(h), 25.0) << t;  // keeps looking (roughly) north
  }
  const FlightPath one(parse_track_csv("time_s,x_m,y_m\n5,1,2\n", "one.csv", TrackFormat::Radar, &demo_georef()),
                       demo_georef().up(), demo_georef().direction_from_heading(0));
  EXPECT_EQ(one.frame_times(10).size(), 1u);
  EXPECT_EQ(one.at(5).heading_deg, 0.0);
}

TEST(Track, BadInputNamesLineAndColumn) {
  beeview::InputError e = error_of("time_s,x_m,y_m\n0,0,0\n1,1,1\n1,2,2\n");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.field(), "time_s");
  e = error_of("time_s,x_m,y_m\n0,0,0\n1,nan,1\n");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.field(), "x_m");
  e = error_of("time_s,lat,lon\n0,50.8,8.8\n1,95,8.8\n", TrackFormat::Lla);
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.field(), "lat");
  e = error_of("time_s,x_m,y_m,speed\n0,0,0,1\n");
  EXPECT_EQ(e.line(), 1);
  EXPECT_EQ(e.field(), "speed");
  e = error_of("");
  EXPECT_NE(e.reason().find("empty"), std::string::npos);
  e = error_of("time_s,x_m\n0,0\n");
  EXPECT_EQ(e.field(), "y_m");
  e = error_of("time_s,x_m,y_m\n0,0\n");
  EXPECT_EQ(e.line(), 2);
  e = error_of("time_s,zone,easting_m,northing_m\n0,99x,491419,5629292\n", TrackFormat::Utm);
  EXPECT_EQ(e.field(), "zone");
  EXPECT_EQ(std::string(error_of("time_s,x_m,y_m\n").what()), "t.csv: the track has no fixes");
}

TEST(Track, UtmAndLlaTracksLandWhereTheRadarTrackDoes) {
  const Eigen::Vector3d radar = parse_track_csv("time_s,x_m,y_m\n0,100,50\n", "r", TrackFormat::Radar, &demo_georef())[0].scene_m;
  const LatLonHeight p = demo_georef().lla_from_scene(radar);
  char lla[128];
  std::snprintf(lla, sizeof lla, "time_s,lat,lon,h\n0,%.12f,%.12f,%.6f\n", p.lat_deg, p.lon_deg, p.height_m);
  EXPECT_LT((parse_track_csv(lla, "l", TrackFormat::Lla, &demo_georef())[0].scene_m - radar).norm(), 1e-6);
  const UtmPosition u = utm_from_lla(p.lat_deg, p.lon_deg);
  char utm[160];
  std::snprintf(utm, sizeof utm, "time_s,zone,easting_m,northing_m,h\n0,32n,%.6f,%.6f,%.6f\n", u.easting_m, u.northing_m, p.height_m);
  EXPECT_LT((parse_track_csv(utm, "u", TrackFormat::Utm, &demo_georef())[0].scene_m - radar).norm(), 1e-5);
}
