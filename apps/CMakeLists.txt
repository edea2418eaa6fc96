# The beeview command line: one executable, one file per subcommand, and the
# CLI11 bindings of the session library's options. The plot scripts are
# compiled into the executable (cmake/BeeviewEmbed.cmake).
set(BEEVIEW_EMBEDDED)
beeview_embed_text(BEEVIEW_EMBEDDED beeview::app kPlotEyeScript ${CMAKE_CURRENT_SOURCE_DIR}/plot_eye.py)
beeview_embed_text(BEEVIEW_EMBEDDED beeview::app kPlotValidateScript ${CMAKE_CURRENT_SOURCE_DIR}/plot_validate.py)
beeview_embed_text(BEEVIEW_EMBEDDED beeview::app kPlotBorderScript ${CMAKE_CURRENT_SOURCE_DIR}/plot_border.py)
beeview_embed_text(BEEVIEW_EMBEDDED beeview::app kPlotAccuracyScript ${CMAKE_CURRENT_SOURCE_DIR}/plot_accuracy.py)

# The command line as a library (run_cli), for the executable and the
# command-line fuzzer (tests/fuzz/fuzz_cli.cpp).
add_library(beeview_cli STATIC
  cli_app.cpp
  cli_tree.cpp
  cli_common.cpp
  view_options_cli.cpp
  cmd_eye_generate.cpp
  cmd_eye_border.cpp
  cmd_eye_plot.cpp
  cmd_eye_export.cpp
  cmd_eye_fit_border.cpp
  cmd_eye_validate.cpp
  cmd_eye_fit_species.cpp
  cmd_demo_scene.cpp
  cmd_demo_site.cpp
  cmd_scene_info.cpp
  cmd_receptors.cpp
  cmd_sun.cpp
  cmd_render.cpp
  cmd_bench.cpp
  cmd_bench_accuracy.cpp
  cmd_bench_effects.cpp
  cmd_flight.cpp
  cmd_season.cpp
  cmd_bench_season.cpp
  subprocess.cpp
  ${BEEVIEW_EMBEDDED})
target_include_directories(beeview_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(beeview_cli PUBLIC beeview_session beeview_terrain beeview_eyemodel beeview_render beeview_geo CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
target_compile_definitions(beeview_cli PRIVATE BEEVIEW_PYTHON_DEFAULT="${BEEVIEW_PYTHON}")
# CLI11 is header-only and heavy (~7 s per translation unit): precompile it once.
target_precompile_headers(beeview_cli PRIVATE <CLI/CLI.hpp>)

add_executable(beeview main.cpp)
target_link_libraries(beeview PRIVATE beeview_cli)
install(TARGETS beeview RUNTIME DESTINATION bin)
