# The beeview command line: one executable, one file per subcommand.
set(BEEVIEW_PLOT_EYE_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/plot_eye.py)
file(READ ${BEEVIEW_PLOT_EYE_SCRIPT} BEEVIEW_PLOT_EYE_TEXT)
configure_file(plot_eye.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/plot_eye.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BEEVIEW_PLOT_EYE_SCRIPT})

set(BEEVIEW_PLOT_VALIDATE_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/plot_validate.py)
file(READ ${BEEVIEW_PLOT_VALIDATE_SCRIPT} BEEVIEW_PLOT_VALIDATE_TEXT)
configure_file(plot_validate.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/plot_validate.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BEEVIEW_PLOT_VALIDATE_SCRIPT})

set(BEEVIEW_PLOT_BORDER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/plot_border.py)
file(READ ${BEEVIEW_PLOT_BORDER_SCRIPT} BEEVIEW_PLOT_BORDER_TEXT)
configure_file(plot_border.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/plot_border.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BEEVIEW_PLOT_BORDER_SCRIPT})

set(BEEVIEW_PLOT_ACCURACY_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/plot_accuracy.py)
file(READ ${BEEVIEW_PLOT_ACCURACY_SCRIPT} BEEVIEW_PLOT_ACCURACY_TEXT)
configure_file(plot_accuracy.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/plot_accuracy.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BEEVIEW_PLOT_ACCURACY_SCRIPT})

set(BEEVIEW_DEMO_TRACK ${PROJECT_SOURCE_DIR}/data/tracks/demo_flight.csv)
file(READ ${BEEVIEW_DEMO_TRACK} BEEVIEW_DEMO_TRACK_TEXT)
configure_file(demo_track.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/demo_track.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BEEVIEW_DEMO_TRACK})

add_executable(beeview
  main.cpp
  cli_common.cpp
  cmd_eye_generate.cpp
  cmd_eye_border.cpp
  cmd_eye_plot.cpp
  cmd_eye_export.cpp
  cmd_eye_fit_border.cpp
  cmd_eye_validate.cpp
  cmd_eye_fit_species.cpp
  cmd_demo_scene.cpp
  cmd_render.cpp
  cmd_bench.cpp
  cmd_bench_accuracy.cpp
  cmd_flight.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/demo_track.cpp
  view_setup.cpp
  demo_cache.cpp
  subprocess.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/plot_eye.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/plot_validate.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/plot_border.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/plot_accuracy.cpp)
target_include_directories(beeview PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(beeview PRIVATE beeview_eyemodel beeview_render beeview_geo CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
target_compile_definitions(beeview PRIVATE BEEVIEW_PYTHON_DEFAULT="${BEEVIEW_PYTHON}")
# CLI11 is header-only and heavy (~7 s per translation unit): precompile it once.
target_precompile_headers(beeview PRIVATE <CLI/CLI.hpp>)
