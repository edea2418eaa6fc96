# Benchmarks (Google Benchmark): speed is measured here, never in unit tests.
add_executable(eye_bench eye_bench.cpp)
target_link_libraries(eye_bench PRIVATE beeview_eyemodel benchmark::benchmark)
