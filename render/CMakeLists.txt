# Renderer: ray directions, images (OpenImageIO), later Embree ray casting.
# OIIO costs ~0.2 s of start-up per process: only targets that need images link it.
add_library(beeview_render STATIC src/directions.cpp src/image.cpp)
target_include_directories(beeview_render PUBLIC include)
target_link_libraries(beeview_render PUBLIC beeview_eyemodel Eigen3::Eigen
  PRIVATE OpenImageIO::OpenImageIO)
