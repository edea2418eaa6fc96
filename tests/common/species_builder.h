// Builds species JSON documents for tests (no JSON library needed).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "beeview/eyemodel/species.h"

namespace beeview::test {

inline std::string points_json(const std::vector<eye::BorderPoint>& pts) {
  std::string s = "[";
  char buf[96];
  for (std::size_t i = 0; i < pts.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s[%.17g, %.17g]", i ? ", " : "", pts[i].elevation_deg,
                  pts[i].azimuth_deg);
    s += buf;
  }
  return s + "]";
}

// A species file with the honeybee's border unless others are given.
inline std::string species_json(const eye::InterommatidialAngles& g, double pole_guard_deg = 88.9,
                                const std::vector<eye::BorderPoint>* lateral = nullptr,
                                const std::vector<eye::BorderPoint>* frontal = nullptr) {
  const auto& bee = eye::honeybee();
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "{\n  \"name\": \"test species\",\n  \"source\": \"unit test\",\n"
                "  \"interommatidial_deg\": {\"h_min\": %.17g, \"h_mid\": %.17g, \"h_max\": %.17g, "
                "\"v_min\": %.17g, \"v_max\": %.17g},\n"
                "  \"pole_guard_deg\": %.17g,\n  \"acceptance_deg\": 2.6,\n",
                g.h_min_deg, g.h_mid_deg, g.h_max_deg, g.v_min_deg, g.v_max_deg, pole_guard_deg);
  return std::string(buf) + "  \"border\": {\n    \"lateral\": " +
         points_json(lateral ? *lateral : bee.lateral.points) + ",\n    \"frontal\": " +
         points_json(frontal ? *frontal : bee.frontal.points) + "\n  }\n}\n";
}

inline eye::InterommatidialAngles scaled(double f) {
  const auto& g = eye::honeybee().angles;
  return {g.h_min_deg * f, g.h_mid_deg * f, g.h_max_deg * f, g.v_min_deg * f, g.v_max_deg * f};
}

}  // namespace beeview::test
