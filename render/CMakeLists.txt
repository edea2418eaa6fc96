# Renderer: scenes (tinyobjloader, OpenImageIO textures), cameras, the
# acceptance-function sampler, Embree ray casting (TBB threads), images.
# OIIO costs ~0.2 s of start-up per process: only targets that need it link it.
add_library(beeview_render STATIC
  src/directions.cpp
  src/image.cpp
  src/texture.cpp
  src/scene.cpp
  src/camera.cpp
  src/sampler.cpp
  src/compound_eye.cpp
  src/renderer.cpp
  src/demo_scene.cpp)
target_include_directories(beeview_render PUBLIC include)
target_link_libraries(beeview_render PUBLIC beeview_eyemodel Eigen3::Eigen embree
  PRIVATE OpenImageIO::OpenImageIO tinyobjloader::tinyobjloader_double TBB::tbb)
target_compile_definitions(beeview_render PRIVATE TINYOBJLOADER_USE_DOUBLE)
