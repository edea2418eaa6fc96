# The Python package `beeview` (pybind11 + numpy) over the C++ libraries.
# Built with Debian's interpreter (BEEVIEW_PYTHON, /usr/bin/python3: a pyenv
# python3 first on PATH has no numpy). The package is assembled in
# <build>/python/beeview, so `PYTHONPATH=<build>/python` imports it from the
# build tree; `cmake --install` puts it where that interpreter finds it.
set(Python3_EXECUTABLE ${BEEVIEW_PYTHON})
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)

set(BEEVIEW_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/beeview)
pybind11_add_module(beeview_python MODULE NO_EXTRAS
  src/module.cpp
  src/numpy_util.cpp
  src/py_renderer.cpp
  src/py_eye.cpp
  src/py_geo.cpp
  src/py_season.cpp)
set_target_properties(beeview_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${BEEVIEW_PYTHON_PACKAGE_DIR})
target_compile_definitions(beeview_python PRIVATE BEEVIEW_VERSION="${PROJECT_VERSION}")
target_link_libraries(beeview_python PRIVATE beeview_session beeview_render beeview_geo beeview_eyemodel
  TBB::tbb)
target_precompile_headers(beeview_python PRIVATE <pybind11/pybind11.h> <pybind11/numpy.h>)

# The pure-Python part of the package, copied next to the module (a change
# re-runs the copy at the next build).
set(BEEVIEW_PY_SOURCES __init__.py eye.py geo.py season.py)
foreach(f ${BEEVIEW_PY_SOURCES})
  configure_file(beeview/${f} ${BEEVIEW_PYTHON_PACKAGE_DIR}/${f} COPYONLY)
endforeach()

# Install: into Debian's dist-packages of the prefix (/usr/local ->
# /usr/local/lib/python3.11/dist-packages, on Debian's sys.path).
set(BEEVIEW_PYTHON_INSTALL_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages
    CACHE PATH "Where cmake --install puts the beeview package (relative to the prefix)")
install(TARGETS beeview_python LIBRARY DESTINATION ${BEEVIEW_PYTHON_INSTALL_DIR}/beeview)
# The renderer's OpenImageIO plugin, next to the module that loads it (render/src/image_plugin.h).
install(TARGETS beeview_oiio LIBRARY DESTINATION ${BEEVIEW_PYTHON_INSTALL_DIR}/beeview)
foreach(f ${BEEVIEW_PY_SOURCES})
  install(FILES beeview/${f} DESTINATION ${BEEVIEW_PYTHON_INSTALL_DIR}/beeview)
endforeach()

# Tests: unittest with the same interpreter; one CTest entry per test class.
set(BEEVIEW_PY_TEST_ENV
  PYTHONPATH=${CMAKE_BINARY_DIR}/python
  BEEVIEW_EXE=$<TARGET_FILE:beeview>
  BEEVIEW_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  BEEVIEW_CACHE_DIR=${CMAKE_BINARY_DIR}/python-test-cache
  PYTHONDONTWRITEBYTECODE=1
  MPLBACKEND=Agg)
foreach(entry
    test_renderer:Construction test_renderer:Camera test_renderer:Settings test_renderer:ApiCoverage
    test_renderer_output:Rendering test_renderer_output:MatchesTheCommandLine
    test_renderer_errors:RendererErrors test_renderer_errors:Threads
    test_eye:Generate test_eye:SpeciesAndBorder test_eye:EyeErrors
    test_geo:GeoReference test_geo:RendererGeo test_geo:GeoErrors test_geo:FieldSite
    test_season:SeasonShards test_season:DaskSeason
    test_example:Example test_options:Attributes test_options:DocsClaims)
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 file)
  list(GET parts 1 cls)
  add_test(NAME Python.${cls}
           COMMAND ${BEEVIEW_PYTHON} -m unittest -v ${file}.${cls}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(Python.${cls} PROPERTIES ENVIRONMENT "${BEEVIEW_PY_TEST_ENV}" TIMEOUT 900)
endforeach()
