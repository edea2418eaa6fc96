#include "beeview/render/effects.h"

#include <cmath>
#include <cstdio>

#include "beeview/input_error.h"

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

}  // namespace beeview::render
