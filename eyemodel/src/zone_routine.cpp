#include "beeview/eyemodel/zone_routine.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "beeview/core/angles.h"
#include "beeview/core/input_error.h"

namespace beeview::eye {
namespace {

// The published routine's degree-to-radian constant (relative error -5.7e-10).
constexpr double kTruncatedDegToRad = 0.01745329251;
constexpr std::size_t kMaxRows = 1'000'000;

struct ZoneGeometry {
  int zone;
  double sign_a;  // +1 lateral (a >= 0), -1 frontal (a <= 0)
  double sign_e;  // +1 upper, -1 lower hemisphere
};
constexpr ZoneGeometry kZones[4] = {{1, +1, +1}, {2, +1, -1}, {3, -1, -1}, {4, -1, +1}};

bool within_hard_limit(const ZoneGeometry& z, double a) { return z.sign_a > 0 ? a < 270 : a > -90; }

}  // namespace

std::string to_string(Zone3Factor f) { return f == Zone3Factor::Thesis ? "thesis" : "continuous"; }

Zone3Factor parse_zone3_factor(const std::string& name) {
  if (name == "thesis") return Zone3Factor::Thesis;
  if (name == "continuous") return Zone3Factor::Continuous;
  throw std::invalid_argument("unknown zone-3 factor '" + name + "' (expected thesis or continuous)");
}

ZoneRoutineOptions thesis_profile() {
  ZoneRoutineOptions o;
  o.truncated_deg_to_rad = true;
  o.drop_first_point = true;
  o.padding_rows = {2600, 2500, 450, 450};  // the R script's preallocated table sizes
  o.overlapping_walks = true;
  o.deduplicate = true;
  o.zone3_factor = Zone3Factor::Thesis;
  o.null_rule = NullRule::EndRow;
  return o;
}

ZoneRoutineOptions clean_profile(Zone3Factor zone3) {
  ZoneRoutineOptions o;  // defaults are the clean model
  o.zone3_factor = zone3;
  return o;
}

ZoneRoutineOptions profile_by_name(const std::string& name, Zone3Factor zone3) {
  if (name == "thesis") {
    ZoneRoutineOptions o = thesis_profile();
    o.zone3_factor = zone3;
    return o;
  }
  if (name == "clean") return clean_profile(zone3);
  throw std::invalid_argument("unknown profile '" + name + "' (expected clean or thesis)");
}

std::array<std::size_t, 4> Eye::count_per_zone() const {
  std::array<std::size_t, 4> n{};
  for (const auto& o : ommatidia)
    if (o.zone >= 1 && o.zone <= 4) ++n[o.zone - 1];
  return n;
}

std::optional<double> azimuth_step_deg(double h_deg, double e_deg, double deg_to_rad) {
  if (!std::isfinite(h_deg) || !std::isfinite(e_deg)) return std::nullopt;
  const double c = std::cos(e_deg * deg_to_rad);
  if (!(c > 0)) return std::nullopt;  // at or beyond the pole
  const double arg = std::sin(h_deg / 2 * deg_to_rad) / c;
  // |arg| > 1: every point of the latitude circle is closer than h.
  if (!(arg >= -1.0 && arg <= 1.0)) return std::nullopt;
  return 2 * std::asin(arg) * (180 / kPi);
}

std::vector<double> row_elevations_deg(const InterommatidialAngles& g) {
  if (!(g.v_min_deg > 0) || !std::isfinite(g.v_min_deg) || !std::isfinite(g.v_max_deg))
    throw InputError("", 0, "interommatidial_deg.v_min", "must be a positive finite number");
  std::vector<double> rows;
  double e = 0.0;
  while (e <= 90) {
    rows.push_back(e);
    if (rows.size() > kMaxRows)
      throw InputError("", 0, "interommatidial_deg.v_min",
                       "too small: more than 1000000 elevation rows");
    const double v = g.v_min_deg + (g.v_max_deg - g.v_min_deg) * std::fabs(e) / 90;
    if (!(v > 0))
      throw InputError("", 0, "interommatidial_deg.v_max",
                       "vertical angle v(e) is not positive at e = " + std::to_string(e));
    e = e + v / 2;
  }
  return rows;
}

std::optional<double> horizontal_angle_deg(int zone, double a, double e,
                                           const InterommatidialAngles& g,
                                           const ZoneRoutineOptions& opt) {
  const double h_min = g.h_min_deg, h_mid = g.h_mid_deg, h_max = g.h_max_deg;
  const double A = std::fabs(a), E = std::fabs(e);
  if (!std::isfinite(a) || !std::isfinite(e)) return std::nullopt;

  if (zone == 1 || zone == 2) {
    if (a >= 0 && a <= 45) return h_mid + (a / 45) * (h_min - h_mid);
    if (a > 45 && a <= 90) return h_min + ((a - 45) / 45) * (h_mid - h_min);
    if (a > 90 && a <= 150) {
      if (E <= 50) return h_mid + ((a - 90) / 60) * (h_max - h_mid);
      return h_mid + ((a - 90) / 60) * (h_max - h_mid) * (90 - E) / 40;
    }
    if (a > 150 && a <= 180) {
      if (E <= 50) return h_max;
      return h_mid + (h_max - h_mid) * (90 - E) / 40;
    }
    if (a > 180 && a <= 270) return h_max;
    return std::nullopt;
  }

  if (zone == 3) {
    // Rule for -45 <= a <= 0, -50 < e <= 0, as a function of (|a|, e).
    auto near_equator = [&](double abs_a) {
      if (opt.zone3_factor == Zone3Factor::Thesis)
        return h_mid + (abs_a / 45) * (h_max - h_mid) * (90 - e) / 40;  // the thesis' zone 3 rule (docs/clean-vs-thesis.md)
      return h_mid + (abs_a / 45) * (h_max - h_mid) * (50 - E) / 50;
    };
    if (a >= -90 && a <= -45 && e <= -50)
      return h_mid + ((A - 45) / 45) * (h_max - h_mid) * (90 - E) / 40;
    if (a >= -45 && a <= 0 && e <= -50) return h_mid;
    if (a >= -45 && a <= 0 && e > -50 && e <= 0) return near_equator(A);
    if (opt.null_rule == NullRule::Continuous && a >= -90 && a < -45 && e > -50 && e <= 0) {
      // Extension along the row from a = -45, blended in e so that it meets the
      // e <= -50 rule (whose value at e = -50 is h_mid + ((|a|-45)/45)(h_max - h_mid)).
      return near_equator(45) + (E / 50) * ((A - 45) / 45) * (h_max - h_mid);
    }
    return std::nullopt;
  }

  if (zone == 4) {
    if (a >= -90 && a <= -45 && e >= 50) return h_max + (h_max - h_mid) * (90 - E) / 40;
    if (a > -45 && a <= 0 && e >= 0 && e <= 50) return h_mid + (A / 45) * (h_max - h_mid);
    if (a >= -45 && a <= 0 && e >= 50) return h_mid + (A / 45) * (h_max - h_mid) * (90 - e) / 40;
    if (opt.null_rule == NullRule::Continuous && a >= -90 && a <= -45 && e >= 0 && e < 50) {
      // Continuous along the row with the -45 < a <= 0 rule, whose limit at
      // a = -45 is h_max for every e in [0, 50].
      return h_mid + (h_max - h_mid);
    }
    return std::nullopt;
  }
  return std::nullopt;
}

Eye generate_eye(const Species& species, const BorderFunction& lateral,
                 const BorderFunction& frontal, const ZoneRoutineOptions& opt) {
  const InterommatidialAngles& g = species.angles;
  const double d2r = opt.truncated_deg_to_rad ? kTruncatedDegToRad : kDegToRad;
  const std::vector<double> rows = row_elevations_deg(g);

  // Refuse absurd constants before generating: every row holds at most
  // 360 / (smallest angle) points per zone (an upper bound; 4x the bee's count).
  const double smallest = std::min({g.h_min_deg, g.h_mid_deg, g.h_max_deg});
  if (static_cast<double>(rows.size()) * 4 * (360.0 / smallest) > 10.0 * static_cast<double>(opt.max_ommatidia))
    throw InputError("", 0, "interommatidial_deg",
                     "constants this small would give far more than " + std::to_string(opt.max_ommatidia) +
                         " ommatidia; angles this small are not supported");

  Eye eye;
  std::vector<Ommatidium> all;
  std::size_t total = 0;

  for (int zi = 0; zi < 4; ++zi) {
    const ZoneGeometry& z = kZones[zi];
    const BorderFunction& border = z.sign_a > 0 ? lateral : frontal;
    std::vector<Ommatidium> zone_points;

    for (std::size_t k = 0; k < rows.size(); ++k) {
      // In the clean model the e = 0 row belongs to zones 1 (a >= 0) and 4 (a < 0).
      if (k == 0 && !opt.overlapping_walks && (z.zone == 2 || z.zone == 3)) continue;
      const double e = k == 0 ? 0.0 : z.sign_e * rows[k];
      if (!(std::fabs(e) <= species.pole_guard_deg)) continue;
      const double limit = std::fabs(border.azimuth_deg(e));
      const int row_index = static_cast<int>(k) * (z.sign_e > 0 ? 1 : -1);

      double a = 0.0;
      if (k % 2 == 1) {
        // Odd rows start half a step (h_mid/2 of great circle) off the midline:
        // the hexagonal pattern.
        auto start = azimuth_step_deg(z.sign_a * g.h_mid_deg / 2, e, d2r);
        if (start) {
          a = *start;
        } else if (opt.overlapping_walks || z.sign_a < 0) {
          continue;  // thesis: NaN start, empty row; clean frontal zones: a = 0 is not theirs
        }
        // clean, zones 1/2: the latitude circle is within half a spacing of
        // a = 0; the row is a polar cap with its one ommatidium at a = 0.
      } else if (!opt.overlapping_walks && z.sign_a < 0) {
        // Clean: a = 0 of even rows belongs to zones 1/2; start one step off it.
        auto h = horizontal_angle_deg(z.zone, 0.0, e, g, opt);
        if (!h || !(*h > 0)) continue;
        auto step = azimuth_step_deg(*h, e, d2r);
        if (!step) continue;
        a = z.sign_a * *step;
      }

      while (std::fabs(a) <= limit && within_hard_limit(z, a)) {
        zone_points.push_back({a, e, z.zone, row_index});
        if (++total > opt.max_ommatidia)
          throw InputError("", 0, "interommatidial_deg",
                           "constants give more than " + std::to_string(opt.max_ommatidia) +
                               " ommatidia; angles this small are not supported");
        auto h = horizontal_angle_deg(z.zone, a, e, g, opt);
        if (!h || !std::isfinite(*h) || !(*h > 0)) break;  // no rule / non-positive angle
        auto step = azimuth_step_deg(*h, e, d2r);
        if (!step) break;  // the step leaves asin's domain: the row ends cleanly
        a = a + z.sign_a * *step;
      }
    }

    eye.generated_per_zone[zi] = zone_points.size();
    std::size_t first = (opt.drop_first_point && !zone_points.empty()) ? 1 : 0;
    for (std::size_t i = first; i < zone_points.size(); ++i) all.push_back(zone_points[i]);
    const std::size_t stored = zone_points.size() - first;
    const std::size_t table = static_cast<std::size_t>(std::max(0, opt.padding_rows[zi]));
    for (std::size_t i = stored; i < table; ++i) all.push_back({0.0, 0.0, z.zone, 0});
  }

  if (opt.deduplicate) {
    // Exact duplicates on (azimuth, elevation), first occurrence kept.
    std::vector<std::size_t> order(all.size());
    for (std::size_t i = 0; i < all.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
      if (all[x].azimuth_deg != all[y].azimuth_deg) return all[x].azimuth_deg < all[y].azimuth_deg;
      if (all[x].elevation_deg != all[y].elevation_deg)
        return all[x].elevation_deg < all[y].elevation_deg;
      return x < y;
    });
    std::vector<char> keep(all.size(), 1);
    for (std::size_t i = 1; i < order.size(); ++i) {
      const auto& p = all[order[i - 1]];
      const auto& q = all[order[i]];
      if (p.azimuth_deg == q.azimuth_deg && p.elevation_deg == q.elevation_deg) keep[order[i]] = 0;
    }
    for (std::size_t i = 0; i < all.size(); ++i)
      if (keep[i]) eye.ommatidia.push_back(all[i]);
  } else {
    eye.ommatidia = std::move(all);
  }
  return eye;
}

Eye generate_eye(const Species& species, BorderMethod method, const ZoneRoutineOptions& options) {
  auto lateral = make_border(species.lateral, method, species.lateral_outside_deg);
  auto frontal = make_border(species.frontal, method, species.frontal_outside_deg);
  return generate_eye(species, *lateral, *frontal, options);
}

}  // namespace beeview::eye
