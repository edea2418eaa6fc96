include(GoogleTest)

set(BEEVIEW_TEST_DEFS
  BEEVIEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BEEVIEW_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  BEEVIEW_EXE="$<TARGET_FILE:beeview>"
  BEEVIEW_PYTHON="${BEEVIEW_PYTHON}")

# One folder and one test program per library (tests/<library>/), the shared
# helpers in tests/common/.
function(beeview_test target folder)
  list(TRANSFORM ARGN PREPEND ${folder}/)
  add_executable(${target} ${ARGN})
  target_include_directories(${target} PRIVATE common)
  target_compile_definitions(${target} PRIVATE ${BEEVIEW_TEST_DEFS})
  target_link_libraries(${target} PRIVATE GTest::gtest_main)
  # Its own demo-scene cache, shared by its test processes, never $HOME's.
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "BEEVIEW_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/cache/${target}")
endfunction()

# core: input errors, atomic files, the JSON reader, the monotone cubic, the direction index.
beeview_test(core_tests core test_core.cpp test_json_reader.cpp)
target_link_libraries(core_tests PRIVATE beeview::core)

beeview_test(eyemodel_tests eyemodel test_border.cpp test_species.cpp test_zone_routine.cpp test_hard_cases.cpp
  test_eye_file.cpp test_fitted_border.cpp test_eye_metrics.cpp test_species_fit.cpp)
target_link_libraries(eyemodel_tests PRIVATE beeview_eyemodel)

beeview_test(geo_tests geo test_geo.cpp test_georeference.cpp test_track.cpp test_hard_cases_geo.cpp
  test_solar_position.cpp)
target_link_libraries(geo_tests PRIVATE beeview_geo)

beeview_test(render_tests render test_render.cpp test_sampler.cpp test_camera.cpp test_render_scene.cpp
  test_compound_eye.cpp test_skydome.cpp test_eye_render.cpp test_accuracy.cpp test_effects.cpp test_filtered.cpp
  test_kernels.cpp test_image_io.cpp test_uv_plane.cpp test_hard_cases_render.cpp test_cone_offsets.cpp
  test_gltf.cpp test_ply.cpp)
target_link_libraries(render_tests PRIVATE beeview_render nlohmann_json::nlohmann_json)
# The kernels' view of a scene and the image formats are internal (render/src).
target_include_directories(render_tests PRIVATE ${PROJECT_SOURCE_DIR}/render/src)

# What the command line and Python share (session/): view options, seasons.
beeview_test(session_tests session test_season.cpp test_view_options.cpp test_terrain_view.cpp test_gltf_view.cpp
  test_receptors.cpp)
target_link_libraries(session_tests PRIVATE beeview_session)

# The command line, run as a user would (exit codes, files, messages).
beeview_test(cli_tests cli test_cli.cpp test_cli_options.cpp test_cli_fit.cpp test_cli_validate.cpp
  test_cli_eye_render.cpp test_cli_bench.cpp test_bad_inputs.cpp test_hard_cases_cli.cpp test_atomic_writes.cpp
  test_cli_season.cpp test_cli_gltf.cpp test_cli_field_site.cpp)
target_link_libraries(cli_tests PRIVATE beeview_eyemodel nlohmann_json::nlohmann_json Eigen3::Eigen)
add_dependencies(cli_tests beeview)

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

# Terrain scenes from rasters (terrain/): GeoTIFFs written by the tests with GDAL.
beeview_test(terrain_tests terrain test_terrain.cpp)
target_link_libraries(terrain_tests PRIVATE beeview_terrain)

# Spectra, photoreceptor templates, catches and the colour hexagon (spectral/).
beeview_test(spectral_tests spectral test_spectral.cpp)
target_link_libraries(spectral_tests PRIVATE beeview::spectral)
