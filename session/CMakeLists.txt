# Session: what the command line and Python share between the options a user
# gives and the libraries below. View options as plain data, the scene with
# its sidecars, the eye, the sampler and the pose; flights, seasons and the
# demo cache. Throws InputError (OptionError for options); never prints; no CLI11.
beeview_embed_text(SESSION_EMBEDDED beeview::session kDemoTrackCsv ${PROJECT_SOURCE_DIR}/data/tracks/demo_flight.csv)
add_library(beeview_session STATIC
  src/eye_options.cpp
  src/view_options.cpp
  src/view_setup.cpp
  src/gltf_view.cpp
  src/pose.cpp
  src/fingerprint.cpp
  src/demo_cache.cpp
  src/flight_job.cpp
  src/season.cpp
  src/season_job.cpp
  src/receptors.cpp
  ${SESSION_EMBEDDED})
add_library(beeview::session ALIAS beeview_session)
target_include_directories(beeview_session PUBLIC include)
target_link_libraries(beeview_session PUBLIC beeview_core beeview_eyemodel beeview_render beeview_geo beeview_terrain beeview::spectral nlohmann_json::nlohmann_json)
