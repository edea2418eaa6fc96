# libFuzzer harnesses, one per parser beeview owns (README.md here). Built only
# with -DBEEVIEW_FUZZ=ON and clang (scripts/fuzz.sh), with ASan + UBSan.
set(BEEVIEW_FUZZERS border_csv ommatidia_csv species_json eye_file georeference track_csv
    effects_json skydome_json obj_mtl)
foreach(name IN LISTS BEEVIEW_FUZZERS)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_border_csv PRIVATE beeview_eyemodel)
target_link_libraries(fuzz_ommatidia_csv PRIVATE beeview_eyemodel)
target_link_libraries(fuzz_species_json PRIVATE beeview_eyemodel)
target_link_libraries(fuzz_eye_file PRIVATE beeview_eyemodel)
target_link_libraries(fuzz_georeference PRIVATE beeview_geo)
target_link_libraries(fuzz_track_csv PRIVATE beeview_geo)
add_library(beeview_fuzz_image STATIC fuzz_image.cpp)
target_link_libraries(beeview_fuzz_image PUBLIC beeview_render)
target_link_libraries(fuzz_effects_json PRIVATE beeview_render)
target_link_libraries(fuzz_skydome_json PRIVATE beeview_fuzz_image)
target_link_libraries(fuzz_obj_mtl PRIVATE beeview_fuzz_image)
