include(GoogleTest)

set(BEEVIEW_TEST_DEFS
  BEEVIEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BEEVIEW_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  BEEVIEW_EXE="$<TARGET_FILE:beeview>"
  BEEVIEW_PYTHON="${BEEVIEW_PYTHON}")

# Eye model: no OIIO in this binary, so each test process starts fast.
add_executable(eyemodel_tests
  test_border.cpp
  test_species.cpp
  test_zone_routine.cpp
  test_hard_cases.cpp
  test_eye_file.cpp
  test_fitted_border.cpp
  test_eye_metrics.cpp
  test_species_fit.cpp)
target_link_libraries(eyemodel_tests PRIVATE beeview_eyemodel GTest::gtest_main)
target_compile_definitions(eyemodel_tests PRIVATE ${BEEVIEW_TEST_DEFS})
gtest_discover_tests(eyemodel_tests DISCOVERY_TIMEOUT 60)

# The command line, run as a user would (exit codes, files, messages).
add_executable(cli_tests test_cli.cpp test_cli_options.cpp test_cli_fit.cpp test_cli_validate.cpp test_cli_eye_render.cpp test_cli_bench.cpp test_bad_inputs.cpp test_hard_cases_cli.cpp test_atomic_writes.cpp test_cli_season.cpp)
target_link_libraries(cli_tests PRIVATE beeview_eyemodel nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE ${BEEVIEW_TEST_DEFS})
add_dependencies(cli_tests beeview)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)

# What the command line and Python share (apps/ beeview_app_support): seasons.
add_executable(app_tests test_season.cpp)
target_link_libraries(app_tests PRIVATE beeview_app_support GTest::gtest_main)
target_compile_definitions(app_tests PRIVATE ${BEEVIEW_TEST_DEFS})
gtest_discover_tests(app_tests DISCOVERY_TIMEOUT 60)

add_executable(geo_tests test_geo.cpp test_georeference.cpp test_track.cpp test_hard_cases_geo.cpp)
target_link_libraries(geo_tests PRIVATE beeview_geo GTest::gtest_main)
target_compile_definitions(geo_tests PRIVATE ${BEEVIEW_TEST_DEFS})
gtest_discover_tests(geo_tests DISCOVERY_TIMEOUT 60)

# Renderer: links OIIO (slow process start), so its cases share few binaries.
add_executable(render_tests test_render.cpp test_sampler.cpp test_camera.cpp test_render_scene.cpp test_compound_eye.cpp test_skydome.cpp test_eye_render.cpp test_accuracy.cpp test_effects.cpp test_filtered.cpp test_kernels.cpp test_image_io.cpp test_uv_plane.cpp test_hard_cases_render.cpp)
target_link_libraries(render_tests PRIVATE beeview_render GTest::gtest_main)
# test_image_io.cpp checks the PNG and JPEG paths against the OpenImageIO plugin (render/src).
target_include_directories(render_tests PRIVATE ${PROJECT_SOURCE_DIR}/render/src)
target_compile_definitions(render_tests PRIVATE ${BEEVIEW_TEST_DEFS})
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60)

# docs/hard-cases.md lists every HardCases test with the property its comment states.
add_test(NAME HardCases.DocsListEveryCase COMMAND ${BEEVIEW_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/list-hard-cases.py --check
  $<TARGET_FILE:eyemodel_tests> $<TARGET_FILE:render_tests> $<TARGET_FILE:geo_tests> $<TARGET_FILE:cli_tests>)

# A real one-host Slurm cluster renders the demo season through a job array,
# with a SIGKILL + requeue and a SIGKILL + resubmit (docs/seasons.md). Not under the
# sanitizers (label slurm): the season code it runs is covered by CliSeason.*.
add_test(NAME Slurm.DemoSeasonJobArrayIsByteIdenticalAndSurvivesKillRequeueAndResubmit
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/season_on_slurm.sh $<TARGET_FILE:beeview> ${PROJECT_SOURCE_DIR})
set_tests_properties(Slurm.DemoSeasonJobArrayIsByteIdenticalAndSurvivesKillRequeueAndResubmit PROPERTIES
  TIMEOUT 900 LABELS slurm)

# The option-space test (tests/cli/option_space.py, docs/cli.md): every option
# of every command, read from `beeview help-tree`, with valid, boundary and
# invalid values on each kind of scene; the declared rules both ways; pairwise
# runs. Not under the sanitizers (label optionspace): a thousand processes
# there take too long; the command-line fuzzer (tests/fuzz/fuzz_cli.cpp) runs
# the same property under ASan + UBSan.
add_test(NAME Cli.OptionSpace
  COMMAND ${BEEVIEW_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/option_space.py $<TARGET_FILE:beeview> ${PROJECT_SOURCE_DIR}
          --jobs 2)
set_tests_properties(Cli.OptionSpace PROPERTIES TIMEOUT 1500 LABELS optionspace)
