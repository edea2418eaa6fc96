# Core: what every layer uses. Input errors, atomic file writes, the JSON
# reader (typed fields, lines, unknown keys), angle constants, the monotone
# cubic (Fritsch & Carlson 1980) and a spatial index of unit vectors. Depends on nlohmann-json only.
add_library(beeview_core STATIC
  src/input_error.cpp
  src/csv.cpp
  src/atomic_file.cpp
  src/json_reader.cpp
  src/monotone_cubic.cpp
  src/direction_index.cpp)
add_library(beeview::core ALIAS beeview_core)
target_include_directories(beeview_core PUBLIC include)
target_link_libraries(beeview_core PUBLIC nlohmann_json::nlohmann_json)
