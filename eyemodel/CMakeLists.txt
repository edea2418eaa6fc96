# Eye model: species files, border interpolation, the zone routine, ommatidia CSV.
# Depends on core, nlohmann-json, and on Ceres for the fits (fitted border, alignment, species).

# The built-in honeybee is compiled from the shipped species file (one source of truth).
set(BEEVIEW_HONEYBEE_JSON ${PROJECT_SOURCE_DIR}/data/species/honeybee.json)
file(READ ${BEEVIEW_HONEYBEE_JSON} BEEVIEW_HONEYBEE_JSON_TEXT)
configure_file(src/honeybee_json.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/honeybee_json.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BEEVIEW_HONEYBEE_JSON})

add_library(beeview_eyemodel STATIC
  src/species.cpp
  src/border.cpp
  src/zone_routine.cpp
  src/ommatidia_csv.cpp
  src/eye_file.cpp
  src/fitted_border.cpp
  src/eye_alignment.cpp
  src/eye_outline.cpp
  src/eye_coverage.cpp
  src/eye_density.cpp
  src/species_fit.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/honeybee_json.cpp)
target_include_directories(beeview_eyemodel PUBLIC include)
target_link_libraries(beeview_eyemodel PUBLIC beeview::core beeview::spectral PRIVATE nlohmann_json::nlohmann_json Ceres::ceres Eigen3::Eigen)
