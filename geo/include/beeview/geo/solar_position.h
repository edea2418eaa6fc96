// The sun's position from date, time and place: the NREL Solar Position
// Algorithm (SPA) of Reda I, Andreas A (2004) "Solar position algorithm for
// solar radiation applications", Solar Energy 76:577-589 (NREL/TP-560-34302),
// uncertainty +/-0.0003 degrees for the years -2000 to 6000. Written from the
// paper: its steps 3.1-3.15, with the periodic terms of its Tables A4.2
// (Earth heliocentric longitude, latitude, radius) and A4.3 (nutation).
// Hand-written because no Debian package offers the SPA (libnova and
// GeographicLib have no solar ephemeris of this accuracy).
//
// Angles in degrees. Azimuth is measured eastward from north (0 = north,
// 90 = east), as navigators and beeview's headings do; the paper's
// astronomers' azimuth Gamma (westward from south) is Phi - 180.
#pragma once

#include <string>

namespace beeview::geo {

// A moment in UTC: the Gregorian calendar from 1582-10-15, the Julian calendar
// before (as the SPA's eq. 4 and Meeus 1998 reckon); years -2000 to 6000.
struct UtcTime {
  int year = 2000, month = 1, day = 1;  // month [1, 12], day [1, days in month]
  int hour = 0, minute = 0;             // [0, 23], [0, 59]
  double second = 0;                    // [0, 61): a leap second is allowed
};

// Parses ISO 8601 "YYYY-MM-DDThh:mm:ss[.fff]" followed by "Z" or an offset
// "+hh:mm" / "-hh:mm" (the local time is converted to UTC; a space may
// replace the T). A time without a zone is refused: local times are
// ambiguous. Throws InputError(label, line, field, ...) naming what is wrong.
UtcTime parse_utc_time(const std::string& text, const std::string& label, int line, const std::string& field);
// The time as "YYYY-MM-DDThh:mm:ss[.fff]Z".
std::string format_utc_time(const UtcTime& t);

// The Julian day (UT) of t: SPA eq. 4 (Meeus 1998), fraction of the day
// included; Gregorian from 1582-10-15 on, Julian before.
double julian_day(const UtcTime& t);
// t moved by seconds (any finite value), as a Julian day.
inline double julian_day_plus(double jd, double seconds) { return jd + seconds / 86400.0; }

// The atmosphere and clocks of one computation.
struct SolarConditions {
  double pressure_hpa = 1013.25;   // mean annual local pressure, (0, 5000] hPa (= mbar)
  double temperature_c = 15.0;     // mean annual local temperature, (-273, 6000] deg C (the refraction divides by 273 + T)
  double delta_t_s = 69.2;         // TT - UT1, [-8000, 8000] s (69.2 s in the 2020s, IERS)
  double delta_ut1_s = 0.0;        // UT1 - UTC, (-1, 1) s
  double atmospheric_refraction_deg = 0.5667;  // at sunrise/sunset, [0, 2] deg: the SPA's sun-below-horizon cut-off
};

// The SPA's result and the intermediate values the paper tabulates for its example.
struct SolarPosition {
  double zenith_deg;       // topocentric zenith angle, refraction corrected, [0, 180]
  double azimuth_deg;      // topocentric azimuth, eastward from north, [0, 360)
  double elevation_deg;    // 90 - zenith_deg
  // Intermediate values (the paper's symbols).
  double jd, jde;          // Julian day (UT) and Julian ephemeris day
  double L_deg, B_deg;     // Earth heliocentric longitude [0, 360) and latitude
  double R_au;             // Earth radius vector (AU)
  double delta_psi_deg, delta_epsilon_deg;  // nutation in longitude and obliquity
  double epsilon_deg;      // true obliquity of the ecliptic
  double lambda_deg;       // apparent sun longitude
  double nu_deg;           // apparent sidereal time at Greenwich
  double alpha_deg, delta_deg;  // geocentric right ascension [0, 360) and declination
  double H_deg;            // observer local hour angle [0, 360)
  double alpha_prime_deg, delta_prime_deg, H_prime_deg;  // topocentric
  double incidence_deg;    // on a horizontal surface (= zenith_deg)
};

// The sun seen from latitude_deg [-90, 90], longitude_deg [-180, 180] (east
// positive) and height_m above the ellipsoid (the paper's "elevation";
// [-6500000, 100000] m) at the Julian day jd_utc (UTC; ut1 = utc + delta_ut1).
// Throws InputError(field: the offending input's name) outside these ranges.
SolarPosition solar_position(double jd_utc, double latitude_deg, double longitude_deg, double height_m,
                             const SolarConditions& conditions = {});

}  // namespace beeview::geo
