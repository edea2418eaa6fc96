// The NREL Solar Position Algorithm (Reda & Andreas 2004) against the
// paper's worked example (its Table A5.1), and the ISO 8601 times beeview reads.
#include <gtest/gtest.h>

#include <cmath>

#include "beeview/core/input_error.h"
#include "beeview/geo/solar_position.h"

using namespace beeview;
using namespace beeview::geo;

TEST(SolarPosition, ReproducesTheWorkedExampleOfReda2004) {
  // 2003-10-17 12:30:30 local time at UTC-7; 39.742476 N, 105.1786 W,
  // 1830.14 m; 820 mbar, 11 deg C; Delta T = 67 s, Delta UT1 = 0.
  const UtcTime t = parse_utc_time("2003-10-17T12:30:30-07:00", "", 0, "--time");
  EXPECT_EQ(t.hour, 19);
  const double jd = julian_day(t);
  EXPECT_NEAR(jd, 2452930.312847, 5e-7);
  SolarConditions c;
  c.pressure_hpa = 820;
  c.temperature_c = 11;
  c.delta_t_s = 67;
  c.delta_ut1_s = 0;
  const SolarPosition p = solar_position(jd, 39.742476, -105.1786, 1830.14, c);
  // The paper's intermediate values, to its printed digits.
  EXPECT_NEAR(p.L_deg, 24.0182616917, 5e-10);
  EXPECT_NEAR(p.B_deg, -0.0001011219, 5e-11);
  EXPECT_NEAR(p.R_au, 0.9965422974, 5e-11);
  EXPECT_NEAR(p.H_deg, 11.10590, 5e-6);
  EXPECT_NEAR(p.delta_psi_deg, -0.00399840, 5e-9);
  EXPECT_NEAR(p.delta_epsilon_deg, 0.00166657, 5e-9);
  EXPECT_NEAR(p.epsilon_deg, 23.440465, 5e-7);
  EXPECT_NEAR(p.alpha_deg, 202.22741, 5e-6);
  EXPECT_NEAR(p.delta_deg, -9.31434, 5e-6);
  // The result.
  EXPECT_NEAR(p.zenith_deg, 50.11162, 1e-5);
  EXPECT_NEAR(p.azimuth_deg, 194.34024, 1e-5);
  EXPECT_NEAR(p.elevation_deg, 90.0 - 50.11162, 1e-5);
}

TEST(SolarPosition, NoonSunIsSouthInTheNorthAndNorthInTheSouth) {
  // Near the June solstice at local solar noon on the Greenwich meridian.
  const double jd = julian_day(parse_utc_time("2026-06-21T12:02:00Z", "", 0, "t"));
  const SolarPosition north = solar_position(jd, 52.0, 0.0, 0.0);
  EXPECT_NEAR(north.azimuth_deg, 180.0, 1.0);
  EXPECT_NEAR(north.elevation_deg, 90.0 - 52.0 + 23.44, 0.1);  // plus refraction (< 0.02 deg here)
  const SolarPosition south = solar_position(jd, -30.0, 0.0, 0.0);
  EXPECT_TRUE(south.azimuth_deg < 1.0 || south.azimuth_deg > 359.0) << south.azimuth_deg;
  // Midnight: below the horizon, without a refraction correction.
  const SolarPosition night = solar_position(julian_day(parse_utc_time("2026-06-21T00:02:00Z", "", 0, "t")), 52.0, 0.0, 0.0);
  EXPECT_NEAR(night.elevation_deg, -(90.0 - 52.0 - 23.44), 0.1);
}

TEST(SolarPosition, InputsOutOfRangeAreErrorsNamingThem) {
  const double jd = 2452930.3;
  try {
    solar_position(jd, 91.0, 0.0, 0.0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "latitude_deg");
  }
  SolarConditions c;
  c.pressure_hpa = 0;
  EXPECT_THROW(solar_position(jd, 0, 0, 0, c), InputError);
  c = {};
  c.delta_t_s = std::nan("");
  EXPECT_THROW(solar_position(jd, 0, 0, 0, c), InputError);
  EXPECT_THROW(solar_position(std::nan(""), 0, 0, 0), InputError);
  // The SPA's years, -2000 to 6000, to their last second (a time the parser accepts is in range).
  EXPECT_NO_THROW(solar_position(julian_day(parse_utc_time("6000-12-31T23:59:59Z", "", 0, "t")), 0, 0, 0));
  EXPECT_NO_THROW(solar_position(julian_day(parse_utc_time("-2000-01-01T00:00:00Z", "", 0, "t")), 0, 0, 0));
  EXPECT_THROW(solar_position(julian_day(UtcTime{6001, 1, 1, 0, 0, 0}), 0, 0, 0), InputError);
}

TEST(UtcTime, ParsesZonesAndRefusesLocalTimes) {
  const UtcTime a = parse_utc_time("2026-01-01T00:30:00+01:00", "", 0, "--time");
  EXPECT_EQ(a.year, 2025);
  EXPECT_EQ(a.month, 12);
  EXPECT_EQ(a.day, 31);
  EXPECT_EQ(a.hour, 23);
  EXPECT_EQ(a.minute, 30);
  const UtcTime b = parse_utc_time("2024-02-28 23:00:00.25-02:00", "", 0, "--time");
  EXPECT_EQ(b.month, 2);
  EXPECT_EQ(b.day, 29);  // a leap year
  EXPECT_EQ(b.hour, 1);
  EXPECT_DOUBLE_EQ(b.second, 0.25);
  EXPECT_EQ(format_utc_time(parse_utc_time("2026-06-21T10:30:00Z", "", 0, "t")), "2026-06-21T10:30:00Z");
  for (const char* bad : {"2026-06-21T10:30:00", "2026-06-21", "2026-13-01T00:00:00Z", "2026-02-29T00:00:00Z",
                          "2026-06-21T24:00:00Z", "2026-06-21T10:30:00Zjunk", "21/06/2026 10:30Z", "",
                          "6000-12-31T23:30:00-02:00" /* 6001 in UTC: beyond the SPA */}) {
    try {
      parse_utc_time(bad, "track.csv", 4, "utc");
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "track.csv") << bad;
      EXPECT_EQ(e.line(), 4) << bad;
      EXPECT_EQ(e.field(), "utc") << bad;
    }
  }
}

TEST(UtcTime, CalendarsMeetAt1582AndTimesPrintAsParsed) {
  // Julian to Gregorian: 4 October 1582 is followed by 15 October (one day, JD + 1).
  const double a = julian_day(parse_utc_time("1582-10-04T12:00:00Z", "", 0, "t"));
  const double b = julian_day(parse_utc_time("1582-10-15T12:00:00Z", "", 0, "t"));
  EXPECT_DOUBLE_EQ(b - a, 1.0);
  EXPECT_DOUBLE_EQ(b, 2299161.0);  // Meeus (1998), ch. 7
  EXPECT_THROW(parse_utc_time("1582-10-10T00:00:00Z", "", 0, "t"), InputError);
  EXPECT_NO_THROW(parse_utc_time("1500-02-29T00:00:00Z", "", 0, "t"));  // a Julian leap year
  EXPECT_THROW(parse_utc_time("1900-02-29T00:00:00Z", "", 0, "t"), InputError);  // not a Gregorian one
  EXPECT_DOUBLE_EQ(julian_day(parse_utc_time("2000-01-01T12:00:00Z", "", 0, "t")), 2451545.0);
  // Printing never rounds up into the next second; negative years keep 4 digits.
  EXPECT_EQ(format_utc_time(UtcTime{2026, 6, 21, 10, 30, 59.9996}), "2026-06-21T10:30:59.999Z");
  const std::string neg = format_utc_time(UtcTime{-500, 3, 1, 0, 0, 0});
  EXPECT_EQ(neg, "-0500-03-01T00:00:00Z");
  EXPECT_EQ(parse_utc_time(neg, "", 0, "t").year, -500);
  EXPECT_THROW(parse_utc_time("2026-06-21T10:30:00+18:30", "", 0, "t"), InputError);
  // The refraction divides by 273 + T: -273 deg C and below are refused.
  SolarConditions c;
  c.temperature_c = -273;
  EXPECT_THROW(solar_position(2452930.3, 0, 0, 0, c), InputError);
}
