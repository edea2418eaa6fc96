#include "beeview/render/effects.h"

#include "beeview/core/angles.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "beeview/core/input_error.h"
#include "beeview/core/json_reader.h"

namespace beeview::render {

void validate(const Effects& fx) {
  auto colour_ok = [](const Rgb& c) {
    for (float v : {c.r, c.g, c.b})
      if (!std::isfinite(v) || v < 0 || v > 1) return false;
    return true;
  };
  if (fx.sun) {
    const Eigen::Vector3d& d = fx.sun->direction;
    if (!d.allFinite() || !(d.norm() > 0)) throw InputError("", 0, "effects.sun.direction", "must be a finite, non-zero vector");
    if (!std::isfinite(fx.sun->ambient) || fx.sun->ambient < 0 || fx.sun->ambient > 1)
      throw InputError("", 0, "effects.sun.ambient", "must be in [0, 1]");
  }
  if (fx.haze) {
    if (!std::isfinite(fx.haze->distance_m) || !(fx.haze->distance_m > 0))
      throw InputError("", 0, "effects.haze.distance_m", "must be a finite distance > 0");
    if (!colour_ok(fx.haze->colour)) throw InputError("", 0, "effects.haze.colour", "components must be in [0, 1]");
  }
  if (fx.receptors) {
    auto finite = [](const ReceptorMap& m) {
      for (float v : m.m)
        if (!std::isfinite(v)) return false;
      return true;
    };
    for (const ReceptorMap& m : fx.receptors->materials)
      if (!finite(m)) throw InputError("", 0, "effects.receptors", "a material's map has a non-finite entry");
    if (!finite(fx.receptors->wall) || !finite(fx.receptors->sky))
      throw InputError("", 0, "effects.receptors", "the wall's or the sky's map has a non-finite entry");
  }
}

std::string describe(const Effects& fx) {
  std::string s = fx.skydome ? "skydome" : "no skydome";
  if (fx.sun) {
    char buf[96];
    std::snprintf(buf, sizeof buf, ", sun (ambient %.2f%s)", fx.sun->ambient, fx.sun->shadows ? ", shadows" : "");
    s += buf;
  }
  if (fx.haze) {
    char buf[64];
    std::snprintf(buf, sizeof buf, ", haze %.0f m", fx.haze->distance_m);
    s += buf;
  }
  if (fx.receptors) s += ", receptors";
  return s;
}

Eigen::Vector3d direction_from_heading_elevation(double heading_deg, double elevation_deg, const Eigen::Vector3d& up,
                                                 const Eigen::Vector3d& north) {
  const Eigen::Vector3d u = up.normalized();
  const Eigen::Vector3d n = (north - north.dot(u) * u).normalized();
  const Eigen::Vector3d e = n.cross(u);  // east = north x up
  const double h = heading_deg * kDegToRad, el = elevation_deg * kDegToRad;
  return (std::cos(el) * (std::cos(h) * n + std::sin(h) * e) + std::sin(el) * u).normalized();
}

EffectsDeclaration load_effects(const std::string& path, const Eigen::Vector3d& up, const Eigen::Vector3d& north) {
  const JsonReader doc = JsonReader::load(path);
  const JsonObject root = doc.root({"texture_filter", "skydome", "sun", "haze"}, "an effects file");
  EffectsDeclaration out;
  if (root.has("texture_filter")) {
    try {
      out.texture_filter = parse_texture_filter(root.string("texture_filter"));
    } catch (const std::invalid_argument& e) {
      root.fail("texture_filter", e.what());
    }
  }
  out.effects.skydome = root.boolean_or("skydome", out.effects.skydome);
  if (root.has("sun")) {
    const JsonObject o = root.object("sun", {"heading_deg", "elevation_deg", "ambient", "shadows"});
    SunLight sun;
    const double elevation_deg = o.number("elevation_deg", JsonRange::closed(-90, 90));
    const double heading_deg = o.number_or("heading_deg", 180);
    sun.direction = direction_from_heading_elevation(heading_deg, elevation_deg, up, north);
    sun.ambient = o.number_or("ambient", sun.ambient, JsonRange::closed(0, 1));
    sun.shadows = o.boolean_or("shadows", sun.shadows);
    out.effects.sun = sun;
  }
  if (root.has("haze")) {
    const JsonObject o = root.object("haze", {"distance_m", "colour"});
    Haze haze;
    haze.distance_m = o.number("distance_m", JsonRange::above(0));
    if (o.has("colour")) {
      const std::vector<double> c = o.numbers("colour", 3, JsonRange::closed(0, 1), "list [r, g, b] of numbers in [0, 1]");
      haze.colour = {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])};
    }
    out.effects.haze = haze;
  }
  try {
    validate(out.effects);
  } catch (const InputError& e) {
    doc.fail(e.field().substr(e.field().rfind("effects.", 0) == 0 ? 8 : 0), e.reason());
  }
  return out;
}

}  // namespace beeview::render
