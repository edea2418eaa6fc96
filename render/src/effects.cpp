#include "beeview/render/effects.h"

#include "beeview/core/angles.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "beeview/core/input_error.h"
#include "beeview/core/json_keys.h"
#include "json_file.h"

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
  using nlohmann::json;
  const json doc = detail::read_json_file(path);
  if (!doc.is_object()) throw InputError(path, 0, "", "must be a JSON object");
  auto number = [&](const json& obj, const char* key, const std::string& field, double fallback) {
    auto it = obj.find(key);
    if (it == obj.end()) return fallback;
    if (!it->is_number()) throw InputError(path, 0, field, "must be a number");
    const double v = it->get<double>();
    if (!std::isfinite(v)) throw InputError(path, 0, field, "must be finite");
    return v;
  };
  check_json_keys(doc, {"texture_filter", "skydome", "sun", "haze"}, path, "");
  EffectsDeclaration out;
  if (auto it = doc.find("texture_filter"); it != doc.end()) {
    if (!it->is_string()) throw InputError(path, 0, "texture_filter", "must be \"nearest\", \"bilinear\" or \"filtered\"");
    try {
      out.texture_filter = parse_texture_filter(it->get<std::string>());
    } catch (const std::invalid_argument& e) {
      throw InputError(path, 0, "texture_filter", e.what());
    }
  }
  if (auto it = doc.find("skydome"); it != doc.end()) {
    if (!it->is_boolean()) throw InputError(path, 0, "skydome", "must be true or false");
    out.effects.skydome = it->get<bool>();
  }
  if (auto it = doc.find("sun"); it != doc.end()) {
    if (!it->is_object()) throw InputError(path, 0, "sun", "must be an object");
    check_json_keys(*it, {"heading_deg", "elevation_deg", "ambient", "shadows"}, path, "sun.");
    if (!it->contains("elevation_deg")) throw InputError(path, 0, "sun.elevation_deg", "is required");
    const double heading = number(*it, "heading_deg", "sun.heading_deg", 180);
    const double elevation = number(*it, "elevation_deg", "sun.elevation_deg", 0);
    if (elevation < -90 || elevation > 90) throw InputError(path, 0, "sun.elevation_deg", "must be in [-90, 90]");
    SunLight sun;
    sun.direction = direction_from_heading_elevation(heading, elevation, up, north);
    sun.ambient = number(*it, "ambient", "sun.ambient", sun.ambient);
    if (auto sh = it->find("shadows"); sh != it->end()) {
      if (!sh->is_boolean()) throw InputError(path, 0, "sun.shadows", "must be true or false");
      sun.shadows = sh->get<bool>();
    }
    out.effects.sun = sun;
  }
  if (auto it = doc.find("haze"); it != doc.end()) {
    if (!it->is_object()) throw InputError(path, 0, "haze", "must be an object");
    check_json_keys(*it, {"distance_m", "colour"}, path, "haze.");
    if (!it->contains("distance_m")) throw InputError(path, 0, "haze.distance_m", "is required");
    Haze haze;
    haze.distance_m = number(*it, "distance_m", "haze.distance_m", haze.distance_m);
    if (auto c = it->find("colour"); c != it->end()) {
      if (!c->is_array() || c->size() != 3 || !(*c)[0].is_number() || !(*c)[1].is_number() || !(*c)[2].is_number())
        throw InputError(path, 0, "haze.colour", "must be [r, g, b] in [0, 1]");
      haze.colour = {(*c)[0].get<float>(), (*c)[1].get<float>(), (*c)[2].get<float>()};
    }
    out.effects.haze = haze;
  }
  try {
    validate(out.effects);
  } catch (const InputError& e) {
    throw InputError(path, 0, e.field().substr(e.field().rfind("effects.", 0) == 0 ? 8 : 0), e.reason());
  }
  return out;
}

}  // namespace beeview::render
