# Geo: georeferencing with GeographicLib (WGS84, ENU, UTM, radar frames).
# Depends on core only (no eye model, no Ceres).
add_library(beeview_geo STATIC src/local_frame.cpp src/georeference.cpp src/track.cpp src/solar_position.cpp)
target_include_directories(beeview_geo PUBLIC include)
target_link_libraries(beeview_geo PUBLIC beeview::core Eigen3::Eigen
  PRIVATE GeographicLib::GeographicLib nlohmann_json::nlohmann_json)
