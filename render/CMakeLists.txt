# Renderer: scenes (OBJ: tinyobjloader, PLY: Assimp, glTF: tinygltf; textures), cameras, the acceptance-function
# sampler, Embree ray casting (TBB threads), images. PNG and JPEG go through
# libpng and libjpeg-turbo; every other image format through OpenImageIO, in a
# plugin loaded on first use (src/png_file.h says why: 0.33 s per process).
find_package(PNG REQUIRED)   # PNG::PNG
find_package(JPEG REQUIRED)  # JPEG::JPEG

add_library(beeview_oiio MODULE oiio_plugin/oiio_plugin.cpp)
target_include_directories(beeview_oiio PRIVATE src)
target_link_libraries(beeview_oiio PRIVATE OpenImageIO::OpenImageIO)
set_target_properties(beeview_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/beeview
  CXX_VISIBILITY_PRESET hidden)
install(TARGETS beeview_oiio LIBRARY DESTINATION lib/beeview)

add_library(beeview_render STATIC
  src/cone_offsets.cpp
  src/directions.cpp
  src/image.cpp
  src/image_io.cpp
  src/image_plugin.cpp
  src/png_file.cpp
  src/jpeg_file.cpp
  src/buffer.cpp
  src/texture.cpp
  src/kernels_avx2.cpp
  src/kernels_avx512.cpp
  src/scene.cpp
  src/scene_kernels.cpp
  src/obj_loader.cpp
  src/gltf_loader.cpp
  src/ply_loader.cpp
  src/uv_plane_fit.cpp
  src/camera.cpp
  src/sampler.cpp
  src/quality.cpp
  src/compound_eye.cpp
  src/renderer.cpp
  src/render_kernels_generic.cpp
  src/render_kernels_avx512.cpp
  src/demo_scene.cpp
  src/skydome.cpp
  src/effects.cpp
  src/accuracy.cpp)
target_include_directories(beeview_render PUBLIC include)
target_link_libraries(beeview_render PUBLIC beeview_eyemodel Eigen3::Eigen embree
  PRIVATE PNG::PNG JPEG::JPEG ${CMAKE_DL_LIBS} tinyobjloader::tinyobjloader_double TinyGLTF::TinyGLTF assimp::assimp TBB::tbb nlohmann_json::nlohmann_json)
# Every program with the renderer can load the plugin: it is built with it.
add_dependencies(beeview_render beeview_oiio)
set_source_files_properties(src/image_plugin.cpp PROPERTIES
  COMPILE_DEFINITIONS "BEEVIEW_OIIO_PLUGIN_BUILD_PATH=\"$<TARGET_FILE:beeview_oiio>\"")
target_compile_definitions(beeview_render PRIVATE TINYOBJLOADER_USE_DOUBLE)
# Only the shading kernels are built for AVX2 / AVX-512; each runs only where the CPU has it.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  # The render kernels' lane loops use sqrt: without errno they vectorise.
  # (render_kernels_avx512.cpp switches to AVX-512 itself, after its includes.)
  set_source_files_properties(src/render_kernels_generic.cpp src/render_kernels_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-fno-math-errno")
  set_source_files_properties(src/kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-fno-math-errno")
  # (GCC 12 headers trip -Wuninitialized on _mm512_undefined_*: a known false positive.)
  set_source_files_properties(src/kernels_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-fno-math-errno;-Wno-uninitialized;$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
endif()
