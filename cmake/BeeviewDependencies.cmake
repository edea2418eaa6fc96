# All third-party packages come from Debian 12 (see scripts/install-deps.sh).

find_package(Eigen3 3.3 REQUIRED NO_MODULE)       # Eigen3::Eigen
find_package(nlohmann_json 3 REQUIRED)            # nlohmann_json::nlohmann_json
find_package(CLI11 REQUIRED)                      # CLI11::CLI11
find_package(GTest REQUIRED)                      # GTest::gtest_main
find_package(benchmark REQUIRED)                  # benchmark::benchmark
find_package(embree 3 REQUIRED)                   # embree
find_package(TBB REQUIRED)                        # TBB::tbb
find_package(tinyobjloader REQUIRED)              # tinyobjloader::tinyobjloader
find_package(TinyGLTF CONFIG REQUIRED)            # TinyGLTF::TinyGLTF (Debian: a shared library)
find_package(assimp CONFIG REQUIRED)              # assimp::assimp (PLY scenes)
find_package(Ceres REQUIRED)                      # Ceres::ceres

# OpenImageIO: the config needs openimageio-tools installed, and its target
# lists /usr/include/opencv4 (absent without libopencv-dev): drop that path.
find_package(OpenImageIO REQUIRED)
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _oiio_inc EXCLUDE REGEX "opencv4")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc}" INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "")

# GeographicLib: Debian ships a Find module off the default path and no target.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
if(NOT TARGET GeographicLib::GeographicLib)
  add_library(GeographicLib::GeographicLib INTERFACE IMPORTED)
  target_include_directories(GeographicLib::GeographicLib INTERFACE ${GeographicLib_INCLUDE_DIRS})
  target_link_libraries(GeographicLib::GeographicLib INTERFACE ${GeographicLib_LIBRARIES})
endif()
