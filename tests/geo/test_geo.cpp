// Geo: local ENU frame round trips (GeographicLib).
#include <gtest/gtest.h>

#include <cmath>

#include "beeview/geo/local_frame.h"
#include "beeview/core/input_error.h"

using namespace beeview::geo;

// The radar site near Großseelheim (Hesse).
constexpr LatLonHeight kRadar{50.8153, 8.8782, 200.0};

TEST(LocalFrame, OriginMapsToZero) {
  const LocalFrame f(kRadar);
  const auto enu = f.to_enu(kRadar);
  for (double v : enu) EXPECT_NEAR(v, 0.0, 1e-9);
}

TEST(LocalFrame, RoundTripsOverTheDemoArea) {
  const LocalFrame f(kRadar);
  double worst_m = 0, worst_deg = 0;
  for (double x = -1000; x <= 1000; x += 250)
    for (double y = -1000; y <= 1000; y += 250)
      for (double z : {-50.0, 0.0, 120.0}) {
        const LatLonHeight p = f.to_geodetic({x, y, z});
        const auto back = f.to_enu(p);
        worst_m = std::max({worst_m, std::fabs(back[0] - x), std::fabs(back[1] - y),
                            std::fabs(back[2] - z)});
        const LatLonHeight q = f.to_geodetic(back);
        worst_deg = std::max({worst_deg, std::fabs(q.lat_deg - p.lat_deg), std::fabs(q.lon_deg - p.lon_deg)});
      }
  EXPECT_LT(worst_m, 1e-6);
  EXPECT_LT(worst_deg, 1e-9);
}

TEST(LocalFrame, EastNorthUpAxesPointTheRightWay) {
  const LocalFrame f(kRadar);
  const auto north = f.to_enu({kRadar.lat_deg + 0.001, kRadar.lon_deg, kRadar.height_m});
  EXPECT_NEAR(north[0], 0.0, 1e-6);
  EXPECT_NEAR(north[1], 111.25, 0.1);  // ~111.25 m per 0.001 degree of latitude here
  const auto east = f.to_enu({kRadar.lat_deg, kRadar.lon_deg + 0.001, kRadar.height_m});
  EXPECT_NEAR(east[0], 70.5, 0.2);     // cos(50.8 deg) * 111.3 m
  EXPECT_GT(east[1], 0.0);             // the meridians converge: slightly north
  EXPECT_LT(east[1], 1e-3);
}

TEST(LocalFrame, RejectsNonFiniteAndOutOfRange) {
  EXPECT_THROW(LocalFrame({91, 0, 0}), beeview::InputError);
  EXPECT_THROW(LocalFrame({0, NAN, 0}), beeview::InputError);
  const LocalFrame f(kRadar);
  EXPECT_THROW(f.to_geodetic({0, INFINITY, 0}), beeview::InputError);
  try {
    f.to_enu({-95, 0, 0});
    FAIL();
  } catch (const beeview::InputError& e) {
    EXPECT_EQ(e.field(), "point.lat_deg");
  }
}
