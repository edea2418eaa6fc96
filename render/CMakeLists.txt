# Renderer: scenes (tinyobjloader, OpenImageIO textures), cameras, the
# acceptance-function sampler, Embree ray casting (TBB threads), images.
# OIIO costs ~0.2 s of start-up per process: only targets that need it link it.
add_library(beeview_render STATIC
  src/directions.cpp
  src/image.cpp
  src/buffer.cpp
  src/texture.cpp
  src/kernels_avx2.cpp
  src/kernels_avx512.cpp
  src/scene.cpp
  src/camera.cpp
  src/sampler.cpp
  src/compound_eye.cpp
  src/renderer.cpp
  src/demo_scene.cpp
  src/skydome.cpp
  src/effects.cpp
  src/accuracy.cpp)
target_include_directories(beeview_render PUBLIC include)
target_link_libraries(beeview_render PUBLIC beeview_eyemodel Eigen3::Eigen embree
  PRIVATE OpenImageIO::OpenImageIO tinyobjloader::tinyobjloader_double TBB::tbb nlohmann_json::nlohmann_json)
target_compile_definitions(beeview_render PRIVATE TINYOBJLOADER_USE_DOUBLE)
# Only the shading kernels are built for AVX2 / AVX-512; each runs only where the CPU has it.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  # The renderer's lane loops use sqrt: without errno they vectorise.
  set_source_files_properties(src/renderer.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
  set_source_files_properties(src/kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-fno-math-errno")
  # (GCC 12 headers trip -Wuninitialized on _mm512_undefined_*: a known false positive.)
  set_source_files_properties(src/kernels_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-fno-math-errno;-Wno-uninitialized;$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
endif()
