# Terrain: scenes from rasters (a DEM and an orthophoto) in any CRS, with
# GDAL/OGR and PROJ; CRS transforms for --at-crs. The only library that
# links GDAL.
find_package(GDAL CONFIG REQUIRED)  # GDAL::GDAL (Debian's libgdal-dev)
add_library(beeview_terrain STATIC src/crs.cpp src/terrain.cpp src/demo_site.cpp)
add_library(beeview::terrain ALIAS beeview_terrain)
target_include_directories(beeview_terrain PUBLIC include)
target_link_libraries(beeview_terrain PUBLIC beeview_core beeview_geo beeview_render PRIVATE GDAL::GDAL TBB::tbb)
