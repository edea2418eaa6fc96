// beeview sun: where the sun is at a date, time and place (the NREL Solar
// Position Algorithm, Reda & Andreas 2004; geo/solar_position.h).
#include <cstdio>
#include <iostream>

#include "beeview/core/input_error.h"
#include "beeview/geo/solar_position.h"
#include "cli_common.h"

namespace beeview::app {

void add_sun(CLI::App& app) {
  struct Opts {
    std::vector<double> at_lla;
    std::string time;
    geo::SolarConditions c;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "sun", "Print the sun's zenith, azimuth (eastward from north) and elevation in degrees at a place and time "
             "(NREL Solar Position Algorithm, Reda & Andreas 2004; refraction corrected).");
  cmd->add_option("--at-lla", o->at_lla, "the place lat,lon,h (degrees; metres above the WGS 84 ellipsoid)")
      ->delimiter(',')
      ->expected(3)
      ->required();
  cmd->add_option("--time", o->time, "the time, ISO 8601 with a zone: 2026-06-21T10:30:00Z or 2026-06-21T12:30:00+02:00")
      ->required();
  cmd->add_option("--pressure-hpa", o->c.pressure_hpa, "mean local air pressure, hPa (refraction), (0, 5000]")
      ->check(number_in(0, 5000, true))
      ->capture_default_str();
  cmd->add_option("--temperature-c", o->c.temperature_c, "mean local temperature, deg C (refraction), (-273, 6000]")
      ->check(number_in(-273, 6000, true))
      ->capture_default_str();
  cmd->add_option("--delta-t-s", o->c.delta_t_s, "TT - UT1, seconds, [-8000, 8000] (69.2 in the 2020s)")
      ->check(number_in(-8000, 8000))
      ->capture_default_str();
  cmd->add_option("--delta-ut1-s", o->c.delta_ut1_s, "UT1 - UTC, seconds, (-1, 1) (IERS Bulletin A)")
      ->check(number_in(-1, 1, true, true))
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print JSON instead of text");
  cmd->callback([o]() {
    const double lat = o->at_lla[0], lon = o->at_lla[1], h = o->at_lla[2];
    if (!(lat >= -90 && lat <= 90)) throw CLI::ValidationError("--at-lla", "latitude must be in [-90, 90]");
    if (!(lon >= -180 && lon <= 180)) throw CLI::ValidationError("--at-lla", "longitude must be in [-180, 180]");
    if (!(h >= -6500000 && h <= 100000)) throw CLI::ValidationError("--at-lla", "height must be in [-6500000, 100000] m");
    geo::UtcTime t;
    try {
      t = geo::parse_utc_time(o->time, "", 0, "--time");
    } catch (const InputError& e) {
      throw CLI::ValidationError("--time", e.reason());
    }
    const geo::SolarPosition p = geo::solar_position(geo::julian_day(t), lat, lon, h, o->c);
    char buf[512];
    if (o->json) {
      std::snprintf(buf, sizeof buf,
                    "{\"time\": \"%s\", \"julian_day\": %.6f, \"lat_deg\": %.9g, \"lon_deg\": %.9g, \"height_m\": %.9g,\n"
                    " \"zenith_deg\": %.6f, \"azimuth_deg\": %.6f, \"elevation_deg\": %.6f}\n",
                    geo::format_utc_time(t).c_str(), p.jd, lat, lon, h, p.zenith_deg, p.azimuth_deg, p.elevation_deg);
    } else {
      std::snprintf(buf, sizeof buf,
                    "time           %s (Julian day %.6f)\nplace          lat %.6f, lon %.6f, h %.2f m\n"
                    "zenith_deg     %.6f\nazimuth_deg    %.6f (eastward from north)\nelevation_deg  %.6f%s\n",
                    geo::format_utc_time(t).c_str(), p.jd, lat, lon, h, p.zenith_deg, p.azimuth_deg, p.elevation_deg,
                    p.elevation_deg < -0.8333 ? " (below the horizon)" : "");
    }
    std::cout << buf;
  });
}

}  // namespace beeview::app
