// Terrain scenes from rasters: a digital elevation model (DEM) and an
// optional orthophoto draped on it, read with GDAL in any CRS GDAL/PROJ know
// (docs/field-sites.md).
//
// The scene frame is local east-north-up at the DEM's centre, in beeview's
// axes: x east, y up, z south (metres), so the georeference comes from the
// files and no sidecar is needed. Each DEM post (pixel centre) is placed
// exactly: its map coordinates and height go through PROJ to WGS 84 and
// GeographicLib's LocalCartesian, on a lattice of at most 50 m spacing, and
// bilinearly in between (the map is smooth at that scale: by estimate the
// error is of order spacing^2 / Earth radius, about 1e-5 m).
// Heights are taken in the DEM's vertical CRS when the file declares one
// (converted to ellipsoidal by PROJ), else as ellipsoidal heights.
//
// Nodata posts (and NaN) are holes: a cell is drawn only where its four
// posts have heights. The terrain is traced as Embree grid patches (no index
// buffer) where a patch has no holes, and as triangles elsewhere. The
// orthophoto keeps its own pixel grid and CRS: each patch maps it with a
// planar uv fitted to the exact per-post coordinates (to 1/16 texel; a
// patch that does not fit is split, then drawn as triangles). Outside the
// orthophoto the terrain is grey. Rotated geotransforms are supported.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "beeview/geo/georeference.h"
#include "beeview/render/scene.h"

namespace beeview::terrain {

// What a raster file says about itself (GDAL metadata; nothing decoded).
struct RasterSummary {
  std::string path;
  int width = 0, height = 0, bands = 0;  // pixels, bands
  std::string data_type;                 // GDAL's name of band 1's type, e.g. "Float32", "Byte"
  std::string crs_name, crs_code;        // "ETRS89 / UTM zone 32N", "EPSG:25832" ("" without a code)
  std::string vertical_crs;              // the vertical CRS's name, "" if the file declares none
  std::string crs_wkt;                   // the whole CRS (WKT2), for transforms without reopening the file
  // Map coordinates of pixel corner (col, row): X = g0 + col g1 + row g2,
  // Y = g3 + col g4 + row g5 (GDAL's geotransform).
  std::array<double, 6> geotransform{};
  bool rotated = false;                   // g2 or g4 non-zero
  double pixel_size_x = 0, pixel_size_y = 0;  // CRS units per pixel (> 0)
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;  // extent in CRS units
  std::optional<double> nodata;           // band 1's nodata value, if any
};

struct TerrainOptions {
  std::string dem;                   // any raster GDAL reads, band 1 = heights (metres)
  std::optional<std::string> ortho;  // 8-bit RGB (3+ bands; a 4th is ignored) or grey
  int patch_posts = 257;             // posts per side of a grid patch, [9, 4097]
};

struct TerrainInfo {
  RasterSummary dem;
  std::optional<RasterSummary> ortho;
  geo::LatLonHeight origin{};  // the scene frame's origin (ENU there)
  std::string heights;         // how the heights were read, for the user
  // After load_terrain (zero from inspect_terrain):
  std::size_t valid_posts = 0, nodata_posts = 0;
  std::size_t grid_patches = 0, mesh_patches = 0, mesh_triangles = 0;
  double min_height_m = 0, max_height_m = 0;  // valid heights as in the file
  double ortho_coverage = 0;                  // fraction of valid posts inside the orthophoto
};

struct Terrain {
  render::Scene scene;
  geo::GeoReference georef;
  TerrainInfo info;
};

// Opens the files and checks what needs no decoding: each can be read, has a
// CRS and a geotransform; the orthophoto's bands are 8-bit and it overlaps
// the DEM. Reads the few posts around the centre for the origin's height.
// Throws InputError naming the file and field. Cheap: call before any work.
TerrainInfo inspect_terrain(const TerrainOptions& options);
// The scene's georeference (origin at the DEM centre, x east, y up, z south).
geo::GeoReference terrain_georeference(const TerrainInfo& info);
// Reads and builds the terrain. `progress` (optional) hears each stage.
// Throws InputError naming the file (an all-nodata DEM, unreadable data).
Terrain load_terrain(const TerrainOptions& options, const std::function<void(const std::string&)>& progress = {});

// Whether a geodetic point lies over the DEM's extent (its pixel area), as
// inspect_terrain described it. Cheap: for checks before the load.
bool over_dem(const TerrainInfo& info, const geo::LatLonHeight& p);

// Metadata of one raster (RasterSummary); throws InputError naming the file.
RasterSummary read_raster_summary(const std::string& path);

}  // namespace beeview::terrain
