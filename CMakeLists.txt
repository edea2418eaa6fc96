cmake_minimum_required(VERSION 3.16)
project(beeview VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17 CACHE STRING "C++ standard (17 or 20)")
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra)

option(BEEVIEW_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
if(BEEVIEW_WARNINGS_AS_ERRORS)
  add_compile_options(-Werror)
endif()

# Sanitizers for the whole build, e.g. -DBEEVIEW_SANITIZE=address,undefined
# (scripts/test-sanitizers.sh): every error aborts the test that hit it.
set(BEEVIEW_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list (empty: none)")
if(BEEVIEW_SANITIZE)
  # Line tables only, for the reports' stack traces (full -g doubles the build time).
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_compile_options(-gline-tables-only)
  else()
    add_compile_options(-g1)
  endif()
  add_compile_options(-fsanitize=${BEEVIEW_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${BEEVIEW_SANITIZE})
endif()

# libFuzzer harnesses (tests/fuzz, scripts/fuzz.sh): clang only. The libraries
# get libFuzzer's coverage instrumentation (harmless in the other programs:
# the sanitizer runtime answers its callbacks), so one sanitizer build serves
# both the test suite and the fuzzers (scripts/test-sanitizers.sh).
option(BEEVIEW_FUZZ "Also build the libFuzzer harnesses (clang; with BEEVIEW_SANITIZE)" OFF)
if(BEEVIEW_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "BEEVIEW_FUZZ needs clang (e.g. CXX=clang++-14)")
  endif()
  if(NOT BEEVIEW_SANITIZE)
    message(FATAL_ERROR "BEEVIEW_FUZZ needs BEEVIEW_SANITIZE (e.g. address,undefined)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Benchmarks: off under the sanitizers, where their times mean nothing.
if(BEEVIEW_SANITIZE)
  set(BEEVIEW_BENCH_DEFAULT OFF)
else()
  set(BEEVIEW_BENCH_DEFAULT ON)
endif()
option(BEEVIEW_BENCH "Build the Google Benchmark programs (bench/)" ${BEEVIEW_BENCH_DEFAULT})

# The Python package (python/, pybind11): its module links the static
# libraries, so they are built position-independent. Off under sanitizers
# and fuzzing (an instrumented module cannot load into Debian's python3).
if(BEEVIEW_SANITIZE)
  set(BEEVIEW_PYTHON_DEFAULT OFF)
else()
  set(BEEVIEW_PYTHON_DEFAULT ON)
endif()
option(BEEVIEW_PYTHON_PACKAGE "Build the beeview Python package (pybind11, numpy)" ${BEEVIEW_PYTHON_DEFAULT})
if(BEEVIEW_PYTHON_PACKAGE)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(BeeviewDependencies)
include(BeeviewEmbed)

# Debian's interpreter (has numpy/matplotlib); a pyenv python3 without them may
# come first on PATH. Used for plots and Python tests.
if(NOT DEFINED BEEVIEW_PYTHON)
  if(EXISTS /usr/bin/python3)
    set(BEEVIEW_PYTHON /usr/bin/python3 CACHE FILEPATH "Python 3 with matplotlib")
  else()
    find_program(BEEVIEW_PYTHON python3)
  endif()
endif()

enable_testing()

add_subdirectory(core)
add_subdirectory(eyemodel)
add_subdirectory(geo)
add_subdirectory(spectral)
add_subdirectory(render)
add_subdirectory(terrain)
add_subdirectory(session)
add_subdirectory(apps)
if(BEEVIEW_BENCH)
  add_subdirectory(bench)
endif()
add_subdirectory(tests)
if(BEEVIEW_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(BEEVIEW_PYTHON_PACKAGE)
  add_subdirectory(python)
endif()
