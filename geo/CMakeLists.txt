# Geo: georeferencing with GeographicLib (WGS84, ENU, later UTM and radar frames).
add_library(beeview_geo STATIC src/local_frame.cpp)
target_include_directories(beeview_geo PUBLIC include)
target_link_libraries(beeview_geo PUBLIC beeview_eyemodel PRIVATE GeographicLib::GeographicLib)
